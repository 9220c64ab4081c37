#!/usr/bin/env bash
# Screenshots of the recordings in the real rerun viewer, as it opens them (its own layout,
# framing and plots) once it has read them whole, one picture each into OUT_DIR: each
# scenario's `twin run --rrd` recording, the valley's `twin compare --rrd`, the corridor's
# `twin replay --rrd`, and the corridor run through the drivers against `twin serve`
# (`twin run --backend hw --rrd`).
#
# Usage: scripts/recording-screenshots.sh OUT_DIR [SCENARIO.toml...]
#   (default: every scenario under scenarios/; one with nothing to run is skipped, said so)
# SHOT_FORMAT=jpg writes 1600 x 1000 JPEGs (ImageMagick's convert) instead of the viewer's
# PNGs, as docs/recordings/ holds them.
#
# Needs the rerun viewer of the SDK's version with its Python package (`pip install
# rerun-sdk==0.36.3`; RERUN=path/to/rerun when it is not on PATH, the Python beside it or
# RERUN_PYTHON) and Vulkan, on a machine without a GPU Mesa's software one (Debian:
# mesa-vulkan-drivers). The viewer runs headless (scripts/recording_screenshot.py): no
# display, no pointer over the views.
set -euo pipefail
cd "$(dirname "$0")/.."

out=${1:?usage: $0 OUT_DIR [SCENARIO.toml...]}
shift
scenarios=("$@")
if [ ${#scenarios[@]} -eq 0 ]; then
    scenarios=(scenarios/*.toml)
fi
format=${SHOT_FORMAT:-png}
case $format in
    png) ;;
    jpg) command -v convert > /dev/null || { echo "SHOT_FORMAT=jpg needs ImageMagick's convert" >&2; exit 2; } ;;
    *) echo "SHOT_FORMAT is png or jpg, not $format" >&2; exit 2 ;;
esac
rerun=$(command -v "${RERUN:-rerun}") || { echo "no rerun viewer: pip install rerun-sdk==0.36.3, or set RERUN" >&2; exit 2; }
python=${RERUN_PYTHON:-$(dirname "$rerun")/python}
[ -x "$python" ] || python=python3
"$python" -c "import rerun.experimental" 2> /dev/null || { echo "no rerun-sdk for $python: set RERUN_PYTHON" >&2; exit 2; }

mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_RUNTIME_DIR=$work WGPU_BACKEND=vulkan
cargo build --release --locked -p crawler-twin-cli -q
twin=target/release/twin
# Each viewer on a port of its own, so that none can answer for the one before.
viewer_port=${VIEWER_PORT:-9881}

# Takes the screenshot of recording $1 into OUT_DIR/$2.<format>.
shoot() {
    local shot=$work/shot.png target=$out/$2.$format
    rm -f "$shot"
    viewer_port=$((viewer_port + 1))
    "$python" scripts/recording_screenshot.py "$rerun" "$1" "$shot" "$viewer_port" 2> "$work/viewer.err" \
        || { echo "no screenshot of $1:" >&2; tail -n 5 "$work/viewer.err" "$shot.viewer.log" >&2; exit 1; }
    case $format in
        png) mv "$shot" "$target" ;;
        jpg) convert "$shot" -resize 1600x1000 -quality 82 "$target" ;;
    esac
    echo "wrote $target"
}

for scenario in "${scenarios[@]}"; do
    name=$(basename "$scenario" .toml)
    if ! "$twin" run "$scenario" --out "$work/$name" --rrd "$work/$name.rrd" > "$work/run.log" 2>&1; then
        if grep -q "nothing to run" "$work/run.log"; then
            echo "skipped $scenario: nothing to run"
            continue
        fi
        echo "twin run $scenario failed:" >&2; tail -5 "$work/run.log" >&2; exit 1
    fi
    shoot "$work/$name.rrd" "run-$name"
done
"$twin" compare scenarios/valley.toml --out "$work/compare" --rrd "$work/compare.rrd" > /dev/null 2>&1
shoot "$work/compare.rrd" compare-valley

# A replay: the corridor's run folder played back.
[ -f "$work/corridor/scans.jsonl" ] || "$twin" run scenarios/corridor.toml --out "$work/corridor" > /dev/null 2>&1
"$twin" replay "$work/corridor" --rrd "$work/replay.rrd" > /dev/null 2>&1
shoot "$work/replay.rrd" replay-corridor

# Through the drivers: the corridor served by the twin at 4x on loopback ports of its own.
port=${PORT_BASE:-20940}
cat > "$work/devices.toml" << EOF
time_scale = 4.0
[urg]
tcp = "127.0.0.1:$port"
[base]
tcp = "127.0.0.1:$((port + 1))"
counts_per_m = 2000
[arm]
tcp = "127.0.0.1:$((port + 2))"
EOF
"$twin" serve scenarios/corridor.toml --speed 4 --urg-tcp "127.0.0.1:$port" \
    --base-tcp "127.0.0.1:$((port + 1))" --arm-tcp "127.0.0.1:$((port + 2))" > "$work/serve.log" 2>&1 &
server=$!
for _ in $(seq 100); do (: < "/dev/tcp/127.0.0.1/$((port + 2))") 2> /dev/null && break; sleep 0.1; done
"$twin" run scenarios/corridor.toml --backend hw --hw "$work/devices.toml" --out "$work/hw" \
    --rrd "$work/hw.rrd" > "$work/hw.log" 2>&1 || { tail -5 "$work/hw.log" >&2; kill $server; exit 1; }
kill $server 2> /dev/null
shoot "$work/hw.rrd" hardware-corridor
