# Helpers shared by the CLI test scripts. Usage: source lib.sh CLI SRC WORK
set -u
CLI=$1
SRC=$2
WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1
failures=0
checks=0

# Whether CLI is built with a sanitizer (scripts/sanitize.sh): ASan reserves terabytes of
# address space and holds freed memory in quarantine, so `ulimit -v` runs and peak-memory
# bounds do not apply there; the scripts skip those checks and say so.
sanitized() { ldd "$CLI" 2>/dev/null | grep -Eq 'lib(asan|tsan|ubsan)'; }

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect_error NAME EXPECTED_SUBSTRING CMD...: the command must exit non-zero (not by a
# signal: a crash is a failure) and print the substring on stderr.
expect_error() {
  local name=$1 want=$2
  shift 2
  checks=$((checks + 1))
  local err rc
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -eq 0 ]; then
    fail "$name: exit 0, expected an error"
  elif [ "$rc" -ge 128 ]; then
    fail "$name: killed by signal $((rc - 128)) (crash): $err"
  elif [[ "$err" != *"$want"* ]]; then
    fail "$name: message does not contain '$want': $err"
  else
    echo "ok: $name -> $err"
  fi
}

expect_ok() {
  local name=$1
  shift
  checks=$((checks + 1))
  if "$@"; then echo "ok: $name"; else fail "$name: exit $?"; fi
}

finish() {
  echo "$((checks - failures)) passed, $failures failed"
  [ "$failures" -eq 0 ]
}
