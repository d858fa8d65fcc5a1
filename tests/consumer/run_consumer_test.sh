#!/usr/bin/env bash
# Installs the build into a scratch prefix (cmake --install --prefix), builds a C host
# program (the C API) and a C++ host program (every installed C++ header) against it twice
# each (find_package(fieldcal) and the relocatable pkg-config files, used as installed),
# the C host once more in a project where Eigen cannot be found, and checks that all of them correct exactly (bit for bit)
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
LIBDIR=$(cd "$(dirname "$(find prefix -name 'libfieldcal.so' | head -1)")" && pwd)

# A small snapshot, its calibration and some readings, with the CLI's corrections.
source "$SRC/host_inputs.sh"

# 1. find_package(fieldcal)
cmake -S "$SRC" -B cmake-build -DCMAKE_PREFIX_PATH="$WORK/prefix" > cmake.log
cmake --build cmake-build > build.log
LD_LIBRARY_PATH="$LIBDIR" ./cmake-build/correct_points cal.json < points.txt > cmake.out
LD_LIBRARY_PATH="$LIBDIR" ./cmake-build/correct_points_cpp cal.json < points.txt > cmake_cpp.out

# 1b. A C-only project on a machine without Eigen (find_package of Eigen disabled): the
# package is still found, fieldcal::c links, and fieldcal::core is not made.
mkdir -p c-only
cat > c-only/CMakeLists.txt <<CMAKE
cmake_minimum_required(VERSION 3.16)
project(c_only C)
find_package(fieldcal REQUIRED)
if(TARGET fieldcal::core)
  message(FATAL_ERROR "fieldcal::core was made without Eigen")
endif()
add_executable(correct_points "$SRC/correct_points.c")
target_link_libraries(correct_points PRIVATE fieldcal::c)
CMAKE
cmake -S c-only -B c-only/build -DCMAKE_PREFIX_PATH="$WORK/prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=TRUE > c-only.log
cmake --build c-only/build > c-only-build.log
LD_LIBRARY_PATH="$LIBDIR" ./c-only/build/correct_points cal.json < points.txt > c_only.out

# 2. pkg-config
# The .pc files are used as installed: their prefix comes from where they lie (${pcfiledir}).
export PKG_CONFIG_PATH="$LIBDIR/pkgconfig"
if grep -q "^prefix=/" "$LIBDIR/pkgconfig/fieldcal.pc"; then
  echo "fieldcal.pc has an absolute prefix: not relocatable"; exit 1
fi
# (The include flag, not any "eigen" in a path: the Eigen-only build lives in build-eigen/.)
case " $(pkg-config --cflags fieldcal)" in *eigen3*) echo "fieldcal.pc's Cflags carry Eigen"; exit 1 ;; esac
echo "pkg-config --cflags --libs fieldcal: $(pkg-config --cflags --libs fieldcal)"
cc -o pc_correct "$SRC/correct_points.c" $(pkg-config --cflags --libs fieldcal)
LD_LIBRARY_PATH="$LIBDIR" ./pc_correct cal.json < points.txt > pc.out
c++ -std=c++17 -o pc_correct_cpp "$SRC/correct_points_cpp.cpp" $(pkg-config --cflags --libs fieldcal-cxx)
LD_LIBRARY_PATH="$LIBDIR" ./pc_correct_cpp cal.json < points.txt > pc_cpp.out

python3 - <<'PY'
def load(name):
    return [[float(v) for v in line.split(",")] for line in open(name) if line.strip()]
cli, a, b, c0 = load("cli.out"), load("cmake.out"), load("pc.out"), load("c_only.out")
assert len(cli) == 9 and cli == a == b == c0, (cli, a, b, c0)
print("C host via find_package (also without Eigen) and via pkg-config: %d readings, "
      "bit-identical to fieldcal-cli" % len(cli))
quality, c, d = load("cli_quality.out"), load("cmake_cpp.out"), load("pc_cpp.out")
assert len(quality) == 9 and [r[:3] for r in quality] == cli, (quality, cli)
assert quality == c == d, (quality, c, d)
print("C++ host via find_package and via pkg-config: %d readings and their trust columns, "
      "bit-identical to fieldcal-cli correct --quality" % len(quality))
PY
