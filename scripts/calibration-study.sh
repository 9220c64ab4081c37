#!/usr/bin/env bash
# The calibration study of docs/experiments.md: for seeds 0..N-1 (default 8), the
# calibration run, `twin calibrate` on it, then the valley without and with the
# calibration; prints each seed's fit RMS, its range offset against the seeded one and
# the valley's largest 3D error and error ratio before and after.
#   scripts/calibration-study.sh [SEEDS] [OUT]   (after `cargo build --release`)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
twin="$root/target/release/twin"
seeds="${1:-8}"
out="${2:-$root/out/calibration-study}"
if [[ ! -x "$twin" ]]; then
    echo "calibration-study: build first: cargo build --release" >&2
    exit 1
fi
cd "$root"
for ((seed = 0; seed < seeds; seed++)); do
    dir="$out/$seed"
    "$twin" run scenarios/calibration.toml --seed "$seed" --out "$dir/sweeps" >/dev/null
    "$twin" calibrate "$dir/sweeps" >"$dir/calibrate.txt"
    "$twin" run scenarios/valley.toml --seed "$seed" --out "$dir/before" >/dev/null
    "$twin" run scenarios/valley.toml --seed "$seed" --out "$dir/after" \
        --calibration "$dir/sweeps/calibration.toml" >/dev/null
done
python3 - "$out" "$seeds" <<'PY'
import json, math, re, sys
out, seeds = sys.argv[1], int(sys.argv[2])
print("seed  fit RMS mm      range offset mm (seeded)  valley 3D error mm  largest ratio %")
for seed in range(seeds):
    text = open(f"{out}/{seed}/calibrate.txt").read()
    rms = re.search(r"RMS to the scene's faces ([\d.]+) mm -> ([\d.]+) mm", text)
    offset = re.search(r"range offset mm: (-?[\d.]+)", text)
    lrf = json.load(open(f"{out}/{seed}/sweeps/report.json"))["robot_errors"]["lrf"]
    # The seeded constant offset and the warm-up drift left at the run's start.
    warm = lrf["warmup_offset_at_power_on_m"] * math.exp(
        -lrf["warmup_elapsed_at_start_s"] / lrf["warmup_time_constant_s"])
    seeded_mm = (lrf["unit_offset_m"] + warm) * 1e3
    summary = lambda run: json.load(open(f"{out}/{seed}/{run}/report.json"))["summary"]
    before, after = summary("before"), summary("after")
    print(f"{seed:<5} {rms[1]:>5} -> {rms[2]:<6} {offset[1]:>8} ({seeded_mm:.2f})       "
          f"  {before['max_position_error_mm']:6.1f} -> {after['max_position_error_mm']:<6.1f}"
          f"  {before['max_error_ratio_pct']:5.2f} -> {after['max_error_ratio_pct']:.2f}")
PY
