#!/usr/bin/env bash
# `make long-run`: a long multi-room sequence end to end. The generator makes one room per scene,
# so ROOMS scenes of FRAMES/ROOMS frames each are chained into one ScanNet-layout sequence, room k
# shifted by k * 20 m along x (rooms side by side; the camera walks through them in turn and
# jumps from the last frame of one room to the first of the next, as through a door). `sgfusion
# run` (the online pipeline: the network in its own thread) goes over it with --frame-log;
# /usr/bin/time gives the peak RSS. Summary: scripts/long_run_summary.py, written to
# out/long-run/summary.txt (the figures of docs/BENCHMARKS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES=${LONG_RUN_FRAMES:-5000}
ROOMS=${LONG_RUN_ROOMS:-5}
SGFUSION=${SGFUSION:-build/app/sgfusion}
out=${LONG_RUN_OUT:-out/long-run}
per=$(( FRAMES / ROOMS ))
mkdir -p "$out"

echo "long-run: $ROOMS rooms x $per frames"
t0=$(date +%s)
# --room-order seed: the rooms of docs/BENCHMARKS.md's table (generator version 3).
"$SGFUSION" synth --out "$out/rooms-$per" --scenes "$ROOMS" --seed 21 --frames "$per" --room-order seed
t1=$(date +%s)
python3 scripts/long_run_chain.py "$out/rooms-$per" "$ROOMS" "$per" 20.0 "$out/apartment"
"$SGFUSION" info "$out/apartment"
/usr/bin/time -v -o "$out/time.txt" "$SGFUSION" run "$out/apartment" --out "$out/run" \
    --frame-log "$out/frames.csv"
t2=$(date +%s)
python3 scripts/long_run_summary.py "$out/frames.csv" "$out/time.txt" "$per" | tee "$out/summary.txt"
echo "long-run: synth $(( t1 - t0 )) s, run $(( t2 - t1 )) s; rows per frame in $out/frames.csv"
