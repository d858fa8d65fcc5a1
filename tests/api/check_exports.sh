#!/usr/bin/env bash
# libfieldcal.so exports the supported API and nothing else: the C functions, the C++
# classes and functions of the installed headers (with their typeinfo and vtables), all
# under the version node FIELDCAL_1; no simulator, selection or standard-library symbol.
set -eu
LIB=$1
symbols=$(nm -D --defined-only "$LIB" | c++filt | awk '{ $1 = ""; $2 = ""; sub(/^  /, ""); print }')
bad=$(printf '%s\n' "$symbols" | grep -v -E '^(FIELDCAL_1$|fieldcal_[a-z_]+@@FIELDCAL_1$|(typeinfo for |typeinfo name for |vtable for )?fieldcal::)' || true)
if [ -n "$bad" ]; then
  echo "libfieldcal.so exports symbols outside the supported API:"
  printf '%s\n' "$bad"
  exit 1
fi
for want in fieldcal_open fieldcal_correct fieldcal_correct_pose fieldcal_quality fieldcal_close \
            'fieldcal::readCalibrationFile' 'fieldcal::Corrector::correct' 'fieldcal::TrustEstimator::assess' \
            'typeinfo for fieldcal::InputError'; do
  printf '%s\n' "$symbols" | grep -q -F "$want" || { echo "libfieldcal.so does not export $want"; exit 1; }
done
for internal in 'fieldcal::sim::' 'fieldcal::FitProblem' 'fieldcal::recommendFit' 'fieldcal::selectModel'; do
  if printf '%s\n' "$symbols" | grep -q -F "$internal"; then echo "libfieldcal.so exports the internal $internal"; exit 1; fi
done
echo "libfieldcal.so: $(printf '%s\n' "$symbols" | wc -l) exported symbols, all in the supported API"
