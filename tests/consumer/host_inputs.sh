# Sourced by the host-program tests (tests/consumer/run_consumer_test.sh,
# tests/package/deb_install.sh): writes, in the current directory, a small snapshot, its
# calibration made by $CLI, nine readings, and what `fieldcal-cli correct` (with and
# without --quality) gives for them, which the host programs must reproduce bit for bit.
#   snap.csv cal.json in.csv points.txt cli.out cli_quality.out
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
