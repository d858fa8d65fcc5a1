#!/usr/bin/env bash
# Hostile files and outputs (issue 16, items 2, 3, 4, 10, 12c): every write checked (a full
# disk, a closed stdout; a closed pipe is quiet), -o refuses special files and symlinks,
# whole-file readers refuse FIFOs and devices before reading, a signal leaves no temporary,
# simulate writes its set as a set, and "+-1" is not a number.
source "$(dirname "$0")/lib.sh" "$@"

# expect_quiet_ok NAME CMD...: exit 0 and nothing on stderr.
expect_quiet_ok() {
  local name=$1
  shift
  checks=$((checks + 1))
  local err rc
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  if [ "$rc" -ne 0 ]; then fail "$name: exit $rc: $err"
  elif [ -n "$err" ]; then fail "$name: wrote to stderr: $err"
  else echo "ok: $name"; fi
}

# check NAME CONDITION...: the condition (a command) must hold.
check() {
  local name=$1
  shift
  checks=$((checks + 1))
  if "$@"; then echo "ok: $name"; else fail "$name"; fi
}

"$CLI" simulate --profile ac --seed 1 --lattice 4x4x3 --samples 5 --tracks 1 --track-points 5 -o sim >/dev/null || exit 1
"$CLI" fit sim/snapshot.csv -o cal.json --r2 2000 >/dev/null || exit 1
printf 'x,y,z\n1,2,3\n' > in.csv
{ echo x,y,z; for i in $(seq 1 20000); do echo "$((i % 50)),2,3"; done; } > many.csv
"$CLI" bake cal.json --format covise --step 40 -o table.asc 2>/dev/null || exit 1

# ---- item 2: every write to stdout is checked ----
full() { "$@" > /dev/full; }
closed() { "$@" >&-; }
expect_error "correct > /dev/full" "write error on standard output: No space left on device" full "$CLI" correct cal.json in.csv
expect_error "correct (many rows) > /dev/full" "No space left on device" full "$CLI" correct cal.json many.csv
expect_error "correct, stdout closed" "write error on standard output: Bad file descriptor" closed "$CLI" correct cal.json in.csv
expect_error "fit > /dev/full" "No space left on device" full "$CLI" fit sim/snapshot.csv -o cal2.json --r2 2000
expect_error "fit --json > /dev/full" "No space left on device" full "$CLI" fit sim/snapshot.csv -o cal2.json --r2 2000 --json
expect_error "evaluate > /dev/full" "No space left on device" full "$CLI" evaluate cal.json sim/tracks.csv
expect_error "evaluate --json > /dev/full" "No space left on device" full "$CLI" evaluate cal.json sim/tracks.csv --json
expect_error "compare > /dev/full" "No space left on device" full "$CLI" compare sim/snapshot.csv sim/snapshot.csv
expect_error "compare --json > /dev/full" "No space left on device" full "$CLI" compare sim/snapshot.csv sim/snapshot.csv --json
expect_error "trustmap --json > /dev/full" "No space left on device" full "$CLI" trustmap cal.json sim/snapshot.csv -o map.csv --json
expect_error "simulate > /dev/full" "No space left on device" full "$CLI" simulate --profile dc --seed 2 --lattice 3x3x3 --samples 2 -o sim2
expect_error "import > /dev/full" "No space left on device" full "$CLI" import table.asc -o imported.csv
expect_error "--help > /dev/full" "No space left on device" full "$CLI" correct --help
expect_error "version > /dev/full" "No space left on device" full "$CLI" --version
expect_error "simulate, stdout closed" "Bad file descriptor" closed "$CLI" simulate --profile dc --seed 2 --lattice 3x3x3 --samples 2 -o sim2
# The closed stdout must not be reused for an output file: the messages stay out of it.
closed "$CLI" correct cal.json in.csv -o closed_out.csv 2>/dev/null
check "correct -o with stdout closed: the output holds only the data" \
  bash -c '[ "$(head -1 closed_out.csv)" = "x,y,z" ] && [ "$(wc -l < closed_out.csv)" -eq 2 ]'
# A reader that goes away (| head -1) is not an error: quiet, status 0 (correct ignores
# SIGPIPE and stops).
pipe_head() { "$CLI" correct cal.json many.csv 2>pipe_err.txt | head -1 >/dev/null; echo "${PIPESTATUS[0]}" > pipe_rc.txt; }
pipe_head
check "correct | head -1: exit 0" bash -c '[ "$(cat pipe_rc.txt)" = 0 ]'
check "correct | head -1: nothing on stderr" bash -c '[ ! -s pipe_err.txt ]'

# ---- item 3: -o refuses anything but a regular file or a new name ----
mkfifo out_fifo
timeout 20 cat out_fifo > fifo_got.txt &
reader=$!
expect_error "correct -o FIFO" "out_fifo: is a FIFO (named pipe), not a regular file; refusing to replace it" \
  "$CLI" correct cal.json in.csv -o out_fifo
check "the FIFO is still a FIFO" test -p out_fifo
echo "from the writer" > out_fifo  # the waiting reader gets this, not an empty replacement
wait "$reader"
check "the FIFO's reader got the writer's data" bash -c '[ "$(cat fifo_got.txt)" = "from the writer" ]'
mknod chardev c 1 3  # a private /dev/null
inode_before=$(stat -c '%F %i %t:%T' chardev)
expect_error "correct -o CHARDEV" "chardev: is a character device, not a regular file" "$CLI" correct cal.json in.csv -o chardev
expect_error "fit -o CHARDEV" "chardev: is a character device" "$CLI" fit sim/snapshot.csv -o chardev --r2 2000
expect_error "trustmap -o CHARDEV" "chardev: is a character device" "$CLI" trustmap cal.json sim/snapshot.csv -o chardev
expect_error "bake -o CHARDEV" "chardev: is a character device" "$CLI" bake cal.json --format covise --step 40 -o chardev
expect_error "import -o FIFO" "out_fifo: is a FIFO" "$CLI" import table.asc -o out_fifo
check "the device is untouched" bash -c "[ \"\$(stat -c '%F %i %t:%T' chardev)\" = '$inode_before' ]"
check "no temporaries left here" bash -c '! ls -a | grep -q "\.tmp-"'
# The system's /dev/null (as root a rename would replace it): only once the private
# device above was refused, so that an unfixed binary cannot damage the machine.
if [ "$(stat -c '%F %i %t:%T' chardev)" = "$inode_before" ] && [ -c chardev ]; then
  devnull_before=$(stat -c '%F %i %t:%T' /dev/null)
  expect_error "correct -o /dev/null" "/dev/null: is a character device" "$CLI" correct cal.json in.csv -o /dev/null
  expect_error "correct -o /dev/stdout" "/dev/stdout: is a symbolic link" "$CLI" correct cal.json in.csv -o /dev/stdout
  check "/dev/null is untouched" bash -c "[ \"\$(stat -c '%F %i %t:%T' /dev/null)\" = '$devnull_before' ]"
  check "no temporary left in /dev" bash -c '! ls -a /dev | grep -q "^\.null\.tmp-"'
fi
echo "the old target" > target.csv
ln -s target.csv link.csv
expect_error "correct -o SYMLINK" "link.csv: is a symbolic link to target.csv; refusing to replace it" \
  "$CLI" correct cal.json in.csv -o link.csv
check "the symlink is still a link" test -L link.csv
check "its target is unchanged" bash -c '[ "$(cat target.csv)" = "the old target" ]'
expect_ok "correct -o a regular file replaces it" "$CLI" correct cal.json in.csv -o target.csv

# ---- item 4: whole-file readers refuse FIFOs and devices before reading ----
mkfifo cal_fifo
expect_error "correct FIFO in.csv" "cal_fifo: is a FIFO (named pipe), not a regular file" timeout 20 "$CLI" correct cal_fifo in.csv
expect_error "fit FIFO" "cal_fifo: is a FIFO" timeout 20 "$CLI" fit cal_fifo -o x.json --r2 2000
expect_error "evaluate cal.json FIFO" "cal_fifo: is a FIFO" timeout 20 "$CLI" evaluate cal.json cal_fifo
expect_error "compare FIFO" "cal_fifo: is a FIFO" timeout 20 "$CLI" compare cal_fifo sim/snapshot.csv
expect_error "correct /dev/zero" "/dev/zero: is a character device, not a regular file" timeout 20 "$CLI" correct /dev/zero in.csv
expect_error "correct /dev/urandom" "/dev/urandom: is a character device" timeout 20 "$CLI" correct /dev/urandom in.csv
expect_error "correct <(pipe) as the calibration" "is a FIFO" timeout 20 "$CLI" correct <(cat cal.json) in.csv
if python3 -c 'import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind("sock")' 2>/dev/null; then
  expect_error "correct SOCKET" "sock: is a socket, not a regular file" timeout 20 "$CLI" correct sock in.csv
fi
# Streaming input may stay a pipe.
check "correct reads its input from a pipe" bash -c "cat in.csv | timeout 20 '$CLI' correct cal.json - | grep -q ','"
check "correct reads its input from <(…)" bash -c "timeout 20 '$CLI' correct cal.json <(cat in.csv) | grep -q ','"

# ---- item 10: a signal leaves no temporary; simulate writes its set as a set ----
interrupted_correct() {  # SIGNAL: correct -o out.csv killed mid-stream
  local sig=$1
  rm -f feed; mkfifo feed
  env --default-signal="$sig" "$CLI" correct cal.json feed -o out_sig.csv 2>/dev/null &
  local pid=$!
  exec 3>feed
  printf 'x,y,z\n1,2,3\n' >&3
  local n=0
  while ! ls -a | grep -q '^\.out_sig\.csv\.tmp-' && [ $n -lt 200 ]; do sleep 0.1; n=$((n + 1)); done
  kill -s "$sig" "$pid"
  wait "$pid"
  local rc=$?
  exec 3>&-
  checks=$((checks + 1))
  if ls -a | grep -q '^\.out_sig\.csv\.tmp-'; then fail "SIG$sig during correct -o: temporary left: $(ls -a | grep tmp-)"
  elif [ -e out_sig.csv ]; then fail "SIG$sig during correct -o: out_sig.csv was written"
  elif [ "$rc" -lt 128 ]; then fail "SIG$sig during correct -o: exit $rc, expected death by the signal"
  else echo "ok: SIG$sig during correct -o leaves no temporary (exit $rc)"; fi
}
interrupted_correct TERM
interrupted_correct INT

"$CLI" simulate --profile ac --seed 1 --lattice 3x3x3 --samples 2 -o site >/dev/null
rm site/tracks.csv; mkdir site/tracks.csv
sum_before=$(md5sum site/snapshot.csv site/README.md)
expect_error "simulate onto a set whose tracks.csv is a directory" "tracks.csv: is a directory" \
  "$CLI" simulate --profile dc --seed 7 --lattice 3x3x3 --samples 2 -o site
check "no file of the set was replaced" bash -c "[ \"\$(md5sum site/snapshot.csv site/README.md)\" = '$sum_before' ]"
check "no temporaries left in the set" bash -c '! ls -a site | grep -q "\.tmp-"'

# ---- item 12c: one sign at most ----
for bad in "+-1" "-+1" "++1" "--1"; do
  printf 'x,y,z\n%s,2,3\n' "$bad" > sign.csv
  expect_error "reading '$bad'" "sign.csv:2:1" "$CLI" correct cal.json sign.csv
done
check "'+1' is still a number" bash -c "printf 'x,y,z\n+1,2,3\n' | '$CLI' correct cal.json - >/dev/null"

finish
