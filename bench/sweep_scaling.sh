#!/usr/bin/env bash
# Sweep scaling on a DEM series: 8 settling runs of examples/dem_settle.toml (neighbour skin 0.3 ... 0.6 mm,
# about 4 s each on one core) through `tdk sweep run` at -j 1, -j 2 and `mpirun -np 2 --mpi`, each
# into a fresh folder; prints the wall times, the speed-ups and whether the three results tables
# are the same bytes. Run it on a quiet machine.
#   bench/sweep_scaling.sh [TDK]
set -euo pipefail
tdk=$(readlink -f "${1:-build/release/apps/tdk/tdk}")
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root/examples/dem_settle.toml" "$work/settle.toml"
cat > "$work/plan.toml" <<PLAN
[sweep]
study = "settle.toml"
command = "dem run"
[design]
kind = "ofat"
points = [8]
[[factor]]
name = "skin"
key = "dem.skin_mm"
unit = "mm"
low = 0.3
high = 0.6
[[response]]
name = "phi"
path = "/measures/solid_fraction"
PLAN
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader
timed() { local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null; t1=$(date +%s.%N); python3 -c "print(f'{$t1 - $t0:.2f}')"; }
t1=$(timed "$tdk" sweep run "$work/plan.toml" -j 1 -o "$work/j1" -q)
t2=$(timed "$tdk" sweep run "$work/plan.toml" -j 2 -o "$work/j2" -q)
tm=$(timed mpirun -np 2 --oversubscribe "$tdk" sweep run "$work/plan.toml" --mpi -o "$work/mpi" -q)
for d in j1 j2 mpi; do "$tdk" sweep collect "$work/plan.toml" -o "$work/$d" -q > /dev/null; done
same=no
cmp -s "$work/j1/results.csv" "$work/j2/results.csv" && cmp -s "$work/j1/results.csv" "$work/mpi/results.csv" && same=yes
echo "| mode | wall s | speed-up |"
echo "|---|---|---|"
echo "| -j 1 | $t1 | 1.00 |"
python3 -c "print(f'| -j 2 | $t2 | {$t1 / $t2:.2f} |'); print(f'| mpirun -np 2 --mpi | $tm | {$t1 / $tm:.2f} |')"
echo "results.csv identical in all three: $same"
