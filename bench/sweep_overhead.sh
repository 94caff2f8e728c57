#!/usr/bin/env bash
# The sweep's own cost: 200 short `tdk cam run` runs through `tdk sweep run -j 1`, against the same
# 200 commands run one by one from this shell. The difference per run is what the sweep adds
# (spawning, its folders and records); its share of a run of a second or more is that figure over 1 s.
#   bench/sweep_overhead.sh [TDK] [RUNS]
set -euo pipefail
tdk=${1:-build/release/apps/tdk/tdk}
n=${2:-200}
tdk=$(readlink -f "$tdk")
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root/examples/seed001_cam.toml" "$work/cam.toml"
cat > "$work/plan.toml" <<PLAN
[sweep]
study = "cam.toml"
command = "cam run"
accept_exit_3 = true
[design]
kind = "ofat"
points = [$n]
[[factor]]
name = "n"
key = "drive.speed_r_per_min"
unit = "r/min"
low = 5.0
high = 60.0
[[response]]
name = "torque"
path = "/drive/torque_required_N_mm"
unit = "N mm"
PLAN
# The same commands the sweep runs, one by one (values computed beforehand, outside the timing).
mapfile -t values < <(python3 -c "n=$n; print('\n'.join(repr(5.0 + 55.0 * i / (n - 1)) for i in range(n)))")
t0=$(date +%s.%N)
for i in "${!values[@]}"; do
  "$tdk" cam run "$work/cam.toml" --set drive.speed_r_per_min="${values[$i]}" -o "$work/plain/$i" -q --progress none > /dev/null || true
done
t1=$(date +%s.%N)
"$tdk" sweep run "$work/plan.toml" -j 1 -o "$work/sweep" -q > /dev/null || true
t2=$(date +%s.%N)
python3 - "$t0" "$t1" "$t2" "$n" <<'PY'
import sys
t0, t1, t2, n = map(float, sys.argv[1:5])
plain, sweep = t1 - t0, t2 - t1
per = (sweep - plain) / n
print(f"runs: {int(n)}")
print(f"one by one: {plain:.2f} s ({1e3 * plain / n:.1f} ms a run)")
print(f"tdk sweep run -j 1: {sweep:.2f} s ({1e3 * sweep / n:.1f} ms a run)")
print(f"sweep overhead: {1e3 * per:+.2f} ms a run = {100 * per / 1.0:+.3f} % of a 1 s run")
PY
