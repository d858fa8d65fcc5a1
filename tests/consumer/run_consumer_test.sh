#!/usr/bin/env bash
# Installs the build into a scratch prefix, builds a C host program (the C API) and a C++
# host program (every installed C++ header) against it twice each (find_package(fieldcal)
# and pkg-config fieldcal.pc), and checks that all of them correct exactly (bit for bit)
# as `fieldcal-cli correct` does, the C++ host's trust columns as `correct --quality`.
set -eu
BUILD=$1
SRC=$2
WORK=$3
CLI=$4
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK"
cmake --install "$BUILD" --prefix "$WORK/prefix" > install.log
test -f prefix/include/fieldcal/fieldcal.h
test -f prefix/lib/pkgconfig/fieldcal.pc || test -f prefix/lib/*/pkgconfig/fieldcal.pc
LIBDIR=$(dirname "$(find prefix -name 'libfieldcal.so' | head -1)")

# A small snapshot and some readings.
{
  echo "true_x,true_y,true_z,meas_x,meas_y,meas_z"
  for i in 0 1 2 3; do for j in 0 1 2; do for k in 0 1 2; do
    echo "$((i*40)),$((j*40)),$((k*40)),$((i*40+j)),$((j*41-k)),$((k*40+i*2))"
  done; done; done
} > snap.csv
"$CLI" fit snap.csv -o cal.json > /dev/null
{ echo "x,y,z"; for s in 1 2 3 4 5 6 7 8 9; do echo "$((s*13)).25,$((s*7)).5,$((s*11)).125"; done; } > in.csv
"$CLI" correct cal.json in.csv | tail -n +2 > cli.out
"$CLI" correct cal.json in.csv --quality | tail -n +2 > cli_quality.out
tail -n +2 in.csv > points.txt

# 1. find_package(fieldcal)
cmake -S "$SRC" -B cmake-build -DCMAKE_PREFIX_PATH="$WORK/prefix" > cmake.log
cmake --build cmake-build > build.log
LD_LIBRARY_PATH="$LIBDIR" ./cmake-build/correct_points cal.json < points.txt > cmake.out
LD_LIBRARY_PATH="$LIBDIR" ./cmake-build/correct_points_cpp cal.json < points.txt > cmake_cpp.out

# 2. pkg-config
export PKG_CONFIG_PATH="$LIBDIR/pkgconfig"
sed -i "s|^prefix=.*|prefix=$WORK/prefix|" "$LIBDIR/pkgconfig/fieldcal.pc"
cc -o pc_correct "$SRC/correct_points.c" $(pkg-config --cflags --libs fieldcal)
LD_LIBRARY_PATH="$LIBDIR" ./pc_correct cal.json < points.txt > pc.out
c++ -std=c++17 -o pc_correct_cpp "$SRC/correct_points_cpp.cpp" $(pkg-config --cflags --libs fieldcal)
LD_LIBRARY_PATH="$LIBDIR" ./pc_correct_cpp cal.json < points.txt > pc_cpp.out

python3 - <<'PY'
def load(name):
    return [[float(v) for v in line.split(",")] for line in open(name) if line.strip()]
cli, a, b = load("cli.out"), load("cmake.out"), load("pc.out")
assert len(cli) == 9 and cli == a == b, (cli, a, b)
print("C host via find_package and via pkg-config: %d readings, bit-identical to fieldcal-cli" % len(cli))
quality, c, d = load("cli_quality.out"), load("cmake_cpp.out"), load("pc_cpp.out")
assert len(quality) == 9 and [r[:3] for r in quality] == cli, (quality, cli)
assert quality == c == d, (quality, c, d)
print("C++ host via find_package and via pkg-config: %d readings and their trust columns, "
      "bit-identical to fieldcal-cli correct --quality" % len(quality))
PY
