#!/usr/bin/env bash
# Screenshots of the recordings in the real rerun viewer, under a virtual display: each
# scenario's `twin run --rrd` recording and the valley's `twin compare --rrd` one, as the
# viewer opens them (its own layout, framing and plots), one PNG each into OUT_DIR.
#
# Usage: scripts/recording-screenshots.sh OUT_DIR [SCENARIO.toml...]
#   (default: every scenario under scenarios/ that runs as an experiment)
#
# Needs Xvfb and Mesa's software Vulkan (Debian: xvfb mesa-vulkan-drivers) and the rerun
# viewer of the SDK's version (`pip install rerun-sdk==0.36.3`; RERUN=path/to/rerun when it
# is not on PATH). The viewer's OpenGL backend lacks R32Float targets on llvmpipe, so
# Vulkan is asked for.
set -euo pipefail
cd "$(dirname "$0")/.."

out=${1:?usage: $0 OUT_DIR [SCENARIO.toml...]}
shift
scenarios=("$@")
if [ ${#scenarios[@]} -eq 0 ]; then
    scenarios=(scenarios/valley.toml scenarios/stairs.toml scenarios/cave.toml scenarios/corridor.toml)
fi
rerun=${RERUN:-rerun}
command -v "$rerun" > /dev/null || { echo "no rerun viewer: pip install rerun-sdk==0.36.3, or set RERUN" >&2; exit 2; }
command -v Xvfb > /dev/null || { echo "no Xvfb: apt install xvfb mesa-vulkan-drivers" >&2; exit 2; }

mkdir -p "$out"
work=$(mktemp -d)
display=:${DISPLAY_NUMBER:-93}
Xvfb "$display" -screen 0 1600x1000x24 > "$work/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2> /dev/null; rm -rf "$work"' EXIT
export DISPLAY=$display XDG_RUNTIME_DIR=$work WGPU_BACKEND=vulkan
cargo build --release --locked -p crawler-twin-cli -q
twin=target/release/twin

# Takes the screenshot of recording $1 into $2; the viewer exits once it has written it.
shoot() {
    "$rerun" "$1" --window-size 1600x1000 --screenshot-to "$2" > "$work/viewer.log" 2>&1 || true
    [ -s "$2" ] || { echo "no screenshot of $1:" >&2; tail -5 "$work/viewer.log" >&2; exit 1; }
    echo "wrote $2"
}

for scenario in "${scenarios[@]}"; do
    name=$(basename "$scenario" .toml)
    "$twin" run "$scenario" --out "$work/$name" --rrd "$work/$name.rrd" > /dev/null 2>&1
    shoot "$work/$name.rrd" "$out/run-$name.png"
done
"$twin" compare scenarios/valley.toml --out "$work/compare" --rrd "$work/compare.rrd" > /dev/null 2>&1
shoot "$work/compare.rrd" "$out/compare-valley.png"
