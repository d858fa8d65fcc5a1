#!/usr/bin/env bash
# Retakes every screenshot in docs/USER_GUIDE.md from the real application: runs each
# "`fieldcal ... --screenshot docs/images/NAME.png`" command written under a picture in
# the guide, under Xvfb, with a throw-away settings directory (so no saved session
# changes what opens). usage: scripts/make_screenshots.sh [path/to/fieldcal]
set -euo pipefail
cd "$(dirname "$0")/.."
GUI=${1:-build-gui/app/gui/fieldcal}
[ -x "$GUI" ] || { echo "no GUI binary at $GUI (build with -DFIELDCAL_BUILD_GUI=ON)" >&2; exit 1; }
settings=$(mktemp -d)
trap 'rm -rf "$settings"' EXIT
grep -o '^`fieldcal [^`]*--screenshot docs/images/[a-z0-9-]*\.png[^`]*`$' docs/USER_GUIDE.md | tr -d '`' |
while read -r line; do
  echo "$line"
  # shellcheck disable=SC2086  # the guide's command is split into words on purpose
  set -- ${line#fieldcal }
  XDG_CONFIG_HOME="$settings" xvfb-run -a -s "-screen 0 1600x1300x24" "$GUI" "$@"
done
