#!/usr/bin/env bash
# libfieldcal.so exports the supported API and nothing else: the C functions, the C++
# classes and functions of the installed headers (with their typeinfo and vtables), all
# under the version node FIELDCAL_1; no simulator, selection or standard-library symbol.
# With DOC (docs/ARCHITECTURE.md) the count it states ("N dynamic symbols", the version
# node not counted) must be the library's.
set -eu
LIB=$1
DOC=${2:-}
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
count=$(printf '%s\n' "$symbols" | grep -c -v -x 'FIELDCAL_1' || true)
if [ -n "$DOC" ]; then
  stated=$(grep -o -E '[0-9]+ dynamic symbols' "$DOC" | head -1 | grep -o -E '^[0-9]+' || true)
  if [ "$stated" != "$count" ]; then
    echo "$(basename "$DOC") states ${stated:-no count of} dynamic symbols; libfieldcal.so exports $count"
    exit 1
  fi
fi
echo "libfieldcal.so: $count exported symbols (and the version node), all in the supported API"
