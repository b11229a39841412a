#!/usr/bin/env bash
# `make viewer-fps`: the viewer's frame rate while the pipeline plays, as a person would see it.
# Runs `sgfusion view [PATH]` (default: the built-in demo scene) in a real window under Xvfb
# with a script that presses play and dumps the stats every SECONDS_PER_SAMPLE seconds until the
# sequence ends, then prints one row per sample and a summary (scripts/viewer_fps_summary.py).
# UI fps counts the window frames drawn over the last second.
set -euo pipefail
cd "$(dirname "$0")/.."
SGFUSION=${SGFUSION:-build/app/sgfusion}
out=${VIEWER_FPS_OUT:-out/viewer-fps}
samples=${VIEWER_FPS_SAMPLES:-14}
every_ms=${VIEWER_FPS_EVERY_MS:-2000}
size=${VIEWER_FPS_SIZE:-1280x800}
rm -rf "$out"
mkdir -p "$out"
{
    echo "play"
    for i in $(seq 1 "$samples"); do
        echo "wait ${every_ms}ms"
        printf 'dump-stats %s/stats-%02d.json\n' "$out" "$i"
    done
    echo "quit"
} > "$out/session.txt"
run=()
[ -n "${DISPLAY:-}" ] || run=(xvfb-run -a -s "-screen 0 1920x1200x24")
"${run[@]}" "$SGFUSION" view "$@" --script "$out/session.txt" --size "$size" 2>&1 | tail -n 5 || true
python3 scripts/viewer_fps_summary.py "$out" | tee "$out/summary.txt"
