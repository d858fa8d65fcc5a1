#!/usr/bin/env bash
# Builds the Debian packages with cpack, checks their names, contents and dependencies,
# unpacks them into a scratch root (dpkg-deb -x: no root rights, no dpkg database), and
# builds a C host (pkg-config fieldcal, and find_package -> fieldcal::c) and a C++ host
# (pkg-config fieldcal-cxx, and fieldcal::core) against that root as a user would. Every
# host must correct bit for bit as the packaged fieldcal-cli does.
#   deb_install.sh BUILD_DIR CONSUMER_SOURCES WORK_DIR
set -euo pipefail
BUILD=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK/debs" "$WORK/root"
cd "$WORK"

echo "== cpack -G DEB"
(cd "$BUILD" && cpack -G DEB -B "$WORK/debs" > "$WORK/cpack.log" 2>&1) || { cat cpack.log; exit 1; }
version=$(grep -m1 '^CMAKE_PROJECT_VERSION:' "$BUILD/CMakeCache.txt" | cut -d= -f2)
ls debs/*.deb
for pkg in libfieldcal libfieldcal-dev fieldcal-cli fieldcal; do
  f=$(ls debs/${pkg}_"$version"_*.deb 2>/dev/null | head -1)
  [ -n "$f" ] || { echo "no package $pkg ($version) among: $(ls debs)"; exit 1; }
  echo "-- $pkg: $(dpkg-deb -f "$f" Depends)"
  # Every file under /usr, nothing from the build tree.
  if dpkg-deb -c "$f" | awk '{print $6}' | grep -v '^\./usr/' | grep -v '^\./$'; then
    echo "$pkg installs outside /usr"; exit 1
  fi
  dpkg-deb -x "$f" root
done
deb() { ls debs/${1}_"$version"_*.deb; }

echo "== contents"
# (Listings go to files first: `dpkg-deb -c | grep -q` would end dpkg-deb with SIGPIPE.)
for pkg in libfieldcal libfieldcal-dev fieldcal-cli fieldcal; do dpkg-deb -c "$(deb $pkg)" > "$pkg.list"; done
has() { grep -Eq "$2" "$1.list" || { echo "package $1 lacks $2"; exit 1; }; }
has libfieldcal 'libfieldcal\.so\.1'
if grep -E 'include/|\.pc$|libfieldcal\.so$' libfieldcal.list; then
  echo "the runtime package holds development files"; exit 1
fi
has libfieldcal-dev 'include/fieldcal/fieldcal\.h'
has libfieldcal-dev 'pkgconfig/fieldcal\.pc'
has libfieldcal-dev 'pkgconfig/fieldcal-cxx\.pc'
has libfieldcal-dev 'cmake/fieldcal/fieldcalConfig\.cmake'
has fieldcal-cli 'bin/fieldcal-cli$'
has fieldcal 'bin/fieldcal$'
has fieldcal 'share/applications/fieldcal\.desktop'
has fieldcal 'share/fieldcal/samples/'

echo "== dependencies"
# The dev package needs the same version of the library; the tools need what they link
# (OpenIGTLink for serve, Qt and VTK for the app, a LAPACK for the library's fits).
depends() { dpkg-deb -f "$(deb "$1")" Depends; }
needs() { grep -Eq "$2" <<< "$(depends "$1")" || { echo "package $1 does not depend on $2"; exit 1; }; }
needs libfieldcal-dev "libfieldcal \\(= $version\\)"
needs libfieldcal 'lib(openblas|lapack|blas)'
needs fieldcal-cli 'libopenigtlink'
needs fieldcal 'libqt5widgets5'
needs fieldcal 'libvtk9'
# Each dependency clause is satisfied on this machine (installed, version ok) or by one
# of the four packages: so `apt install ./*.deb` has nothing it cannot resolve.
for f in debs/*.deb; do dpkg-deb -f "$f" Depends; done | tr ',' '\n' | sed 's/^ *//' | sort -u \
  > clauses.txt
while read -r clause; do
  [ -n "$clause" ] || continue
  ok=0
  IFS='|' read -ra alts <<< "$clause"
  for alt in "${alts[@]}"; do
    alt=$(echo "$alt" | sed 's/^ *//; s/ *$//')
    name=${alt%% *}
    name=${name%%:*}
    rel=""; ver=""
    if [[ "$alt" =~ \((\<\<|\<=|=|\>=|\>\>)\ *([^\)]*)\) ]]; then rel=${BASH_REMATCH[1]}; ver=${BASH_REMATCH[2]}; fi
    case "$name" in libfieldcal|libfieldcal-dev|fieldcal-cli|fieldcal)
      have=$version ;;
    *)
      have=$(dpkg-query -W -f='${Version}' "$name" 2>/dev/null || true)
      if [ -z "$have" ]; then  # a virtual package provided by an installed one
        dpkg-query -W -f='${Provides}\n' 2>/dev/null | tr ',' '\n' | sed 's/ (.*//; s/^ *//' \
          | grep -qx "$name" && have=provided
      fi ;;
    esac
    [ -n "$have" ] || continue
    if [ -n "$rel" ] && [ "$have" != provided ]; then
      case "$rel" in '<<') op=lt ;; '<=') op=le ;; '=') op=eq ;; '>=') op=ge ;; '>>') op=gt ;; esac
      dpkg --compare-versions "$have" "$op" "$ver" || continue
    fi
    ok=1; break
  done
  [ $ok = 1 ] || { echo "unsatisfied dependency: $clause"; exit 1; }
done < clauses.txt
echo "$(wc -l < clauses.txt) dependency clauses, all satisfied"

echo "== the unpacked tools run"
ROOT=$WORK/root
if ldd "$ROOT/usr/bin/fieldcal-cli" "$ROOT/usr/bin/fieldcal" | grep 'not found'; then exit 1; fi
CLI=$ROOT/usr/bin/fieldcal-cli
"$CLI" --version
QT_QPA_PLATFORM=offscreen "$ROOT/usr/bin/fieldcal" --help > /dev/null

echo "== hosts built against the unpacked root"
source "$SRC/host_inputs.sh"
LIBDIR=$(dirname "$(find "$ROOT" -name 'libfieldcal.so' | head -1)")
export LD_LIBRARY_PATH=$LIBDIR
# pkg-config, with nothing rewritten: the .pc files find their prefix from where they lie.
export PKG_CONFIG_PATH=$LIBDIR/pkgconfig
cflags=$(pkg-config --cflags fieldcal)
echo "pkg-config --cflags fieldcal: $cflags"
case "$cflags" in *eigen3*) echo "the C API's Cflags carry Eigen"; exit 1 ;; esac
cc -std=c99 -Wall -Werror -o c_host "$SRC/correct_points.c" $(pkg-config --cflags --libs fieldcal)
./c_host cal.json < points.txt > pc_c.out
c++ -std=c++17 -o cxx_host "$SRC/correct_points_cpp.cpp" $(pkg-config --cflags --libs fieldcal-cxx)
./cxx_host cal.json < points.txt > pc_cxx.out
# find_package(fieldcal) from the unpacked root.
cmake -S "$SRC" -B cmake-build -DCMAKE_PREFIX_PATH="$ROOT/usr" > cmake.log
cmake --build cmake-build > build.log
./cmake-build/correct_points cal.json < points.txt > cmake_c.out
./cmake-build/correct_points_cpp cal.json < points.txt > cmake_cxx.out
python3 - <<'PY'
def load(name):
    return [[float(v) for v in line.split(",")] for line in open(name) if line.strip()]
cli = load("cli.out")
assert len(cli) == 9 and cli == load("pc_c.out") == load("cmake_c.out"), "C hosts differ"
q = load("cli_quality.out")
assert q == load("pc_cxx.out") == load("cmake_cxx.out"), "C++ hosts differ"
print("packages: C host (pkg-config, find_package) and C++ host (pkg-config fieldcal-cxx, "
      "fieldcal::core) built against the unpacked root correct %d readings bit for bit as "
      "the packaged fieldcal-cli" % len(cli))
PY
