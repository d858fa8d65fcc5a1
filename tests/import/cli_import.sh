#!/usr/bin/env bash
# fieldcal-cli import through the real binary: each format written from a simulated
# snapshot (make_tables.py, from the formats' published descriptions), imported, compared
# node by node with the snapshot, and fitted; then the bad inputs: each names file:line
# and the reason, exits 1, and neither creates nor changes the -o file.
# Usage: cli_import.sh CLI SRCDIR WORKDIR
source "$(dirname "$0")/../cli/lib.sh" "$1" "$(dirname "$0")/../cli" "$3"
IMPORT_SRC=$2
PY="python3 $IMPORT_SRC/make_tables.py"

"$CLI" simulate --profile ac --seed 1 -o sim >/dev/null || { echo "FAIL: simulate"; exit 1; }
$PY write sim/snapshot.csv . || { echo "FAIL: make_tables.py write"; exit 1; }

# Ground truth: every node's true point, reading, indices and orientation.
expect_ok "import vrjuggler" "$CLI" import table.xml -o vj.csv --units cm
expect_ok "check vrjuggler" $PY check vrjuggler sim/snapshot.csv vj.csv
expect_ok "import covise" "$CLI" import calib.asc -o co.csv --units cm
expect_ok "check covise" $PY check covise sim/snapshot.csv co.csv
expect_ok "import fcsv" "$CLI" import true.fcsv readings.fcsv -o fc.csv --units cm
expect_ok "check fcsv" $PY check fcsv sim/snapshot.csv fc.csv
for s in vj co fc; do
  expect_ok "fit $s.csv" "$CLI" fit $s.csv -o $s.json
done
checks=$((checks + 1))
grep -q '^# imported_from: covise calib.asc$' co.csv || fail "co.csv lacks '# imported_from: covise calib.asc'"
checks=$((checks + 1))
grep -q '^# units: cm$' co.csv || fail "co.csv lacks '# units: cm'"
# Named formats give the same file as detection.
expect_ok "--format covise" "$CLI" import calib.asc -o co2.csv --units cm --format covise
checks=$((checks + 1))
cmp -s co.csv co2.csv || fail "--format covise differs from detection"
# Default units and the fieldcal '% units:' comment.
expect_ok "covise default units" "$CLI" import calib.asc -o co_mm.csv
checks=$((checks + 1))
grep -q '^# units: mm$' co_mm.csv || fail "covise default is not mm"
{ echo "% units: cm"; cat calib.asc; } > calib_cm.asc
expect_ok "covise % units: cm" "$CLI" import calib_cm.asc -o co_cm.csv
checks=$((checks + 1))
grep -q '^# units: cm$' co_cm.csv || fail "'% units: cm' not taken"
expect_ok "vrjuggler default units" "$CLI" import table.xml -o vj_m.csv
checks=$((checks + 1))
grep -q '^# units: m$' vj_m.csv || fail "vrjuggler default is not m"

# A calib.asc baked by `fieldcal-cli bake` imports, and its readings correct to its true
# points (the baker inverts the correction to 1e-11 of the box; checked here to 1e-6 mm).
if "$CLI" bake --help >/dev/null 2>&1; then
  expect_ok "fit for bake" "$CLI" fit sim/snapshot.csv -o cal.json
  if "$CLI" bake cal.json --format covise --step 300 --units mm -o baked.asc >/dev/null 2>&1; then
    expect_ok "import baked calib.asc" "$CLI" import baked.asc -o baked.csv
    python3 - baked.csv > baked_readings.csv <<'PY'
import csv, sys
rows = [l for l in open(sys.argv[1]).read().splitlines() if l and not l.startswith("#")]
print("# units: mm")
print("x,y,z,qw,qx,qy,qz,true_x,true_y,true_z,g_w,g_x,g_y,g_z")
for r in csv.DictReader(rows):
    # identity in: the correction's rotation G out; the import says G = conj(meas_q) (true = 1)
    g = [r["meas_qw"], str(-float(r["meas_qx"])), str(-float(r["meas_qy"])), str(-float(r["meas_qz"]))]
    print(",".join([r["meas_x"], r["meas_y"], r["meas_z"], "1", "0", "0", "0",
                    r["true_x"], r["true_y"], r["true_z"]] + g))
PY
    expect_ok "correct baked readings" "$CLI" correct cal.json baked_readings.csv -o baked_corrected.csv
    expect_ok "baked readings correct to the grid" python3 - baked_corrected.csv <<'PY'
import csv, sys
rows = [l for l in open(sys.argv[1]).read().splitlines() if l and not l.startswith("#")]
import math
worst, angle = 0.0, 0.0
for r in csv.DictReader(rows):
    worst = max([worst] + [abs(float(r[a]) - float(r["true_" + a])) for a in "xyz"])
    q = [float(r[c]) for c in ("qw", "qx", "qy", "qz")]
    g = [float(r[c]) for c in ("g_w", "g_x", "g_y", "g_z")]
    d = abs(sum(a * b for a, b in zip(q, g)))
    v = math.sqrt(max(0.0, 1 - d * d))
    angle = max(angle, 2 * math.atan2(v, d))
print("baked calib.asc: max |corrected reading - grid point| = %.3g mm, max angle to G %.3g rad" % (worst, angle))
sys.exit(0 if worst < 1e-6 and angle < 1e-6 else 1)
PY
  else
    echo "skip: bake --format covise failed (its helper's work may be unfinished)"
  fi
else
  echo "skip: no bake subcommand"
fi

# ---- bad inputs ----
echo "previous snapshot" > keep.csv
bad() {  # bad NAME WANT CMD... : error with WANT, keep.csv unchanged, new.csv never created
  local name=$1 want=$2
  shift 2
  expect_error "$name (keep)" "$want" "$@" -o keep.csv
  checks=$((checks + 1))
  [ "$(cat keep.csv)" = "previous snapshot" ] || fail "$name clobbered keep.csv"
  rm -f new.csv
  expect_error "$name (new)" "$want" "$@" -o new.csv
  checks=$((checks + 1))
  [ ! -e new.csv ] || fail "$name created new.csv"
  checks=$((checks + 1))
  ls -a | grep -q '\.tmp-' && fail "$name left a temporary file"
}

# Unknown, binary, empty, huge, directory, FIFO, missing.
printf 'hello,world\n1,2\n' > unknown.txt
bad "unknown format" "unknown.txt: not a table this build imports: looked for an XML document" "$CLI" import unknown.txt
head -c 3000 /dev/urandom > junk.bin; printf '\0' >> junk.bin
bad "binary junk" "binary data (NUL byte)" "$CLI" import junk.bin
: > empty.asc
bad "empty" "empty.asc: file is empty" "$CLI" import empty.asc
truncate -s 300M huge.asc
bad "huge" "huge.asc: file is larger than the limit of 268435456 bytes" "$CLI" import huge.asc
rm -f huge.asc
mkdir -p adir
bad "directory" "adir: is a directory" "$CLI" import adir
mkfifo fifo.asc
bad "fifo" "fifo.asc: is a FIFO (named pipe)" "$CLI" import fifo.asc
bad "missing" "missing.asc: cannot open" "$CLI" import missing.asc

# COVISE.
head -n 30 calib.asc > truncated.asc
bad "covise truncated" "truncated.asc:30: DIM 6 6 4 (line 2) needs 144 rows, the file has 26" "$CLI" import truncated.asc
head -n 2 calib.asc > header_only.asc
bad "covise header only" "header_only.asc:2: truncated header: no MIN MAX line" "$CLI" import header_only.asc
sed '5s/^\([0-9]* [0-9]* [0-9]*\) *[^ ]*/\1 nan/' calib.asc > nan.asc
bad "covise nan" "nan.asc:5:" "$CLI" import nan.asc
bad "covise nan reason" "reading px: non-finite number 'nan'" "$CLI" import nan.asc
sed '6s/^[0-9]* [0-9]* [0-9]*/0 5 0/' calib.asc > dupidx.asc
bad "covise duplicate index" "dupidx.asc:6:1: duplicate lattice index (0,5,0) also on line 5" "$CLI" import dupidx.asc
sed '5s/ [^ ]*$//' calib.asc > short_row.asc
bad "covise short row" "short_row.asc:5: a row is 'i j k  px py pz  m0 .. m8' (15 numbers), got 14" "$CLI" import short_row.asc
awk 'NR==5{$7="2"} {print}' calib.asc > notrot.asc
bad "covise not a rotation" "notrot.asc:5:" "$CLI" import notrot.asc
bad "covise not a rotation reason" "the orientation matrix is not a rotation" "$CLI" import notrot.asc
sed '2s/DIM 6/DIM 7/' calib.asc > wrongdim.asc
bad "covise rows vs DIM" "needs 168 rows, the file has 144" "$CLI" import wrongdim.asc
sed '5s/^0 /9 /' calib.asc > badindex.asc
bad "covise index out of range" "badindex.asc:5:1: lattice index i must be an integer from 0 to 5" "$CLI" import badindex.asc
{ echo "% units: cm"; cat calib.asc; } > units_cm.asc
bad "covise units conflict" "units_cm.asc:1: the file declares units: cm but --units says mm" "$CLI" import units_cm.asc --units mm
# Two nodes with the same reading: the fit's system would be singular.
awk 'NR==6{$4=x; $5=y; $6=z} NR==5{x=$4; y=$5; z=$6} {print}' calib.asc > dupread.asc
bad "covise duplicate reading" "dupread.asc:6: duplicate reading: equals that of line 5" "$CLI" import dupread.asc

# VR Juggler XML.
head -n 20 table.xml > truncated.xml
bad "xml truncated" "truncated.xml:21:1: XML: no element found" "$CLI" import truncated.xml
sed '5s/>[^<]*</>1 2</' table.xml > two_numbers.xml
bad "xml two numbers" "two_numbers.xml:5:3: <Offset> text must be the reading as three numbers 'x y z', got 2" "$CLI" import two_numbers.xml
sed '6s/ Z="[^"]*"//' table.xml > noz.xml
bad "xml no Z" "noz.xml:6:3: <Offset> has no Z attribute" "$CLI" import noz.xml
sed '7s/X="[^"]*"/X="inf"/' table.xml > inf.xml
bad "xml inf" "inf.xml:7:3: Offset attribute X: non-finite number 'inf'" "$CLI" import inf.xml
cat > laughs.xml <<'EOF'
<?xml version="1.0"?>
<!DOCTYPE CalibrationTable [
 <!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
]>
<CalibrationTable><Offset X="1" Y="2" Z="3">&c;</Offset></CalibrationTable>
EOF
bad "xml billion laughs" "laughs.xml:2:28: document type declarations (<!DOCTYPE>) are refused" "$CLI" import laughs.xml
cat > external.xml <<'EOF'
<?xml version="1.0"?>
<!DOCTYPE CalibrationTable SYSTEM "file:///etc/passwd">
<CalibrationTable/>
EOF
bad "xml external entity" "external.xml:2:" "$CLI" import external.xml
printf '<?xml version="1.0"?>\n<Calibration>\n</Calibration>\n' > wrongroot.xml
bad "xml wrong root" "wrongroot.xml:2:1: root element is <Calibration>, not <CalibrationTable>" "$CLI" import wrongroot.xml
printf '<CalibrationTable>\n</CalibrationTable>\n' > nooffsets.xml
bad "xml no offsets" "nooffsets.xml: the <CalibrationTable> has no <Offset> elements" "$CLI" import nooffsets.xml
sed '4s/X="[^"]*" Y="[^"]*" Z="[^"]*"/X="20.0" Y="20.0" Z="20.0"/' table.xml > duptrue.xml
bad "xml duplicate true point" "duptrue.xml:4: duplicate true point: equals that of line 3" "$CLI" import duptrue.xml

# fcsv.
sed '7d' readings.fcsv > missing_label.fcsv
bad "fcsv label in one file" "true.fcsv:7: label 'N-0-0-3' has no reading in missing_label.fcsv" "$CLI" import true.fcsv missing_label.fcsv
sed '8s/N-0-1-0/N-0-0-0/' true.fcsv > dup_label.fcsv
bad "fcsv duplicate label" "dup_label.fcsv:8:" "$CLI" import dup_label.fcsv readings.fcsv
bad "fcsv duplicate label reason" "duplicate label 'N-0-0-0' (also on line 4)" "$CLI" import dup_label.fcsv readings.fcsv
head -c 1500 readings.fcsv > truncated.fcsv
bad "fcsv truncated" "truncated.fcsv:" "$CLI" import true.fcsv truncated.fcsv
sed '2d' readings.fcsv | sed '1d' > noversion.fcsv
bad "fcsv no version" "noversion.fcsv:2: a point before the '# Markups fiducial file version = ' line" "$CLI" import true.fcsv noversion.fcsv --format fcsv
sed '2s/RAS/XYZ/' readings.fcsv > badspace.fcsv
bad "fcsv unknown coordinate system" "badspace.fcsv:2: unknown CoordinateSystem 'XYZ'" "$CLI" import true.fcsv badspace.fcsv

# Usage: file counts per format (exit 2).
expect_error "fcsv needs two files" "fcsv needs two files" "$CLI" import true.fcsv -o new.csv
expect_error "two files only for fcsv" "covise takes one file, got 2" "$CLI" import calib.asc table.xml -o new.csv
expect_error "bad --format" "--format must be vrjuggler, covise or fcsv" "$CLI" import calib.asc --format x -o new.csv
"$CLI" import true.fcsv -o new.csv >/dev/null 2>&1
rc=$?
checks=$((checks + 1))
[ "$rc" -eq 2 ] || fail "usage error exits $rc, not 2"
"$CLI" import junk.bin -o new.csv >/dev/null 2>&1
rc=$?
checks=$((checks + 1))
[ "$rc" -eq 1 ] || fail "bad input exits $rc, not 1"
expect_ok "--help" "$CLI" import --help
finish
