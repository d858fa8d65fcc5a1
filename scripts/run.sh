#!/usr/bin/env bash
# The main job: set up, build, and open fieldcal on the bundled sample site.
# Without a display it says so and does the same headless under Xvfb, writing a
# screenshot of the full window, then prints the accuracy before/after correction
# from the command-line pipeline.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

SAMPLES=$FIELDCAL_ROOT/resources/samples
CLI=$FIELDCAL_BUILD_DIR/app/cli/fieldcal-cli
GUI=$FIELDCAL_BUILD_DIR/app/gui/fieldcal
OUT=$FIELDCAL_ROOT/out
mkdir -p "$OUT"

echo "==> command-line pipeline on the bundled AC sample site"
"$CLI" fit "$SAMPLES/ac/snapshot.csv" -o "$OUT/ac-calibration.json"
"$CLI" evaluate "$OUT/ac-calibration.json" "$SAMPLES/ac/tracks.csv"
echo
echo "==> repeatability: AC snapshot vs its repeat"
"$CLI" compare "$SAMPLES/ac/snapshot.csv" "$SAMPLES/ac-repeat/snapshot.csv"

if [ -x "$GUI" ]; then
  if [ -n "${DISPLAY:-}" ] && [ -z "${FIELDCAL_HEADLESS:-}" ]; then
    echo "==> opening the fieldcal window on the sample site"
    exec "$GUI" "$SAMPLES/ac/snapshot.csv" "$SAMPLES/ac/tracks.csv"
  fi
  echo "==> no display: running fieldcal headless under Xvfb (offscreen X server)"
  xvfb-run -a -s "-screen 0 1600x1200x24" "$GUI" "$SAMPLES/ac/snapshot.csv" \
    "$SAMPLES/ac/tracks.csv" --screenshot "$OUT/fieldcal-sample.png"
  echo "==> wrote $OUT/fieldcal-sample.png (the full window on the sample site)"
fi
