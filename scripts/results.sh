#!/usr/bin/env bash
# Reproduces docs/RESULTS.md on this machine: generates the training, validation-by-seed and
# held-out test sets, trains the shipped model and the ablations, evaluates each on the test
# split. Long (hours on 2 cores); every step skips what is already there (scenes, graph caches).
# Usage: scripts/results.sh [DATA_DIR] (default data/), from the repository root after make.
set -euo pipefail
SGF=${SGF:-build/app/sgfusion}
DATA=${1:-data}
MODELS=$DATA/models
mkdir -p "$MODELS"

"$SGF" synth --out "$DATA/train" --scenes 60 --seed 100 --frames 300
"$SGF" synth --out "$DATA/test" --scenes 30 --seed 3000 --frames 300

# The shipped model (compact, fat attention).
if [ ! -f assets/models/sgfusion.pt ]; then
    "$SGF" train --data "$DATA/train" --out assets/models/sgfusion --epochs 25 --seed 1
    "$SGF" train --data "$DATA/train" --init assets/models/sgfusion --out assets/models/sgfusion \
        --epochs 20 --seed 2
fi
"$SGF" eval --data "$DATA/test" --model assets/models/sgfusion --json "$MODELS/eval-fat.json"
"$SGF" eval --data "$DATA/test" --model assets/models/sgfusion --edge-keep 0.5 \
    --json "$MODELS/eval-fat-half.json"

# Attention ablation (same data, seed and epochs), all edges and 50% of edges.
EPOCHS=${EPOCHS:-12}
for att in none sdpa gat fat; do
    [ -f "$MODELS/abl-$att.pt" ] ||
        "$SGF" train --data "$DATA/train" --out "$MODELS/abl-$att" --attention "$att" \
            --epochs "$EPOCHS" --seed 1
    "$SGF" eval --data "$DATA/test" --model "$MODELS/abl-$att" --json "$MODELS/eval-abl-$att.json"
    "$SGF" eval --data "$DATA/test" --model "$MODELS/abl-$att" --edge-keep 0.5 \
        --json "$MODELS/eval-abl-$att-half.json"
done
# Without the predicate loss (classes only).
[ -f "$MODELS/abl-fat-nopred.pt" ] ||
    "$SGF" train --data "$DATA/train" --out "$MODELS/abl-fat-nopred" --no-predicate-loss \
        --epochs "$EPOCHS" --seed 1
"$SGF" eval --data "$DATA/test" --model "$MODELS/abl-fat-nopred" \
    --json "$MODELS/eval-abl-fat-nopred.json"
