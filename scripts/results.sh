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

# These sets were made by generator version 3, whose room types --room-order seed reproduces
# (docs/DATASET.md, "Room types"); the balanced default would give other rooms.
"$SGF" synth --out "$DATA/train" --scenes 60 --seed 100 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/train2" --scenes 90 --seed 200 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/train3" --scenes 100 --seed 300 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/train4" --scenes 200 --seed 400 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/train6a" --scenes 75 --seed 600 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/train6b" --scenes 75 --seed 700 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/tune" --scenes 30 --seed 5000 --frames 300 --room-order seed
"$SGF" synth --out "$DATA/test" --scenes 30 --seed 3000 --frames 300 --room-order seed

# The training sets as folders of links: 150 scenes (the first two sets), 250 (scene_0000-0059
# from seed 100, scene_0100-0189 from seed 200, scene_0200-0299 from seed 300) and 450 (those
# and seed 400's scenes 50-199 as scene_0300-0449, 0-49 as scene_0450-0499). Validation is the
# same seed-based share of each.
link_scenes() {  # link_scenes SRC DST OFFSET COUNT [FIRST]
    mkdir -p "$2"
    for ((i = ${5:-0}; i < ${5:-0} + $4; i++)); do
        ln -sfn "$(realpath "$1")/$(printf scene_%04d "$i")" "$2/$(printf scene_%04d $((i + $3)))"
    done
}
link_scenes "$DATA/train" "$DATA/train150" 0 60
link_scenes "$DATA/train2" "$DATA/train150" 100 90
link_scenes "$DATA/train" "$DATA/train250" 0 60
link_scenes "$DATA/train2" "$DATA/train250" 100 90
link_scenes "$DATA/train3" "$DATA/train250" 200 100
link_scenes "$DATA/train" "$DATA/train450" 0 60
link_scenes "$DATA/train2" "$DATA/train450" 100 90
link_scenes "$DATA/train3" "$DATA/train450" 200 100
link_scenes "$DATA/train4" "$DATA/train450" 250 150 50
link_scenes "$DATA/train4" "$DATA/train450" 450 50
# Stage 6: 510 scenes, all for training (seed 100 as scene_0000-0059, seed 300 as 0060-0159,
# seed 400 as 0160-0359, seeds 600 and 700 as 0360-0434 and 0435-0509); it validates on the
# 30 scenes of seed 5000.
link_scenes "$DATA/train" "$DATA/train510" 0 60
link_scenes "$DATA/train3" "$DATA/train510" 60 100
link_scenes "$DATA/train4" "$DATA/train510" 160 200
link_scenes "$DATA/train6a" "$DATA/train510" 360 75
link_scenes "$DATA/train6b" "$DATA/train510" 435 75

# The shipped model (compact, fat attention), in six stages (docs/NETWORK.md).
if [ ! -f assets/models/sgfusion.pt ]; then
    M=$MODELS/shipped
    "$SGF" train --data "$DATA/train" --out "$M-1" --epochs 25 --seed 1
    "$SGF" train --data "$DATA/train" --init "$M-1" --out "$M-2" --epochs 20 --seed 2
    "$SGF" train --data "$DATA/train150" --init "$M-2" --out "$M-3" --epochs 12 --seed 3
    "$SGF" train --data "$DATA/train250" --init "$M-3" --out "$M-4" --epochs 14 --seed 4
    "$SGF" train --data "$DATA/train450" --init "$M-4" --out "$M-5" --epochs 10 --seed 5
    "$SGF" train --data "$DATA/train510" --val "$DATA/tune" --init "$M-5" \
        --out assets/models/sgfusion --epochs 8 --seed 8
fi
"$SGF" eval --data "$DATA/test" --model assets/models/sgfusion --json "$MODELS/eval-fat.json"
"$SGF" eval --data "$DATA/test" --model assets/models/sgfusion --edge-keep 0.5 \
    --json "$MODELS/eval-fat-half.json"
# What a perfect network would reach on the same segments (the oracle; "full" again beside it).
"$SGF" eval --data "$DATA/test" --model assets/models/sgfusion --modes full,oracle \
    --json "$MODELS/eval-oracle.json"
# Stage 6 against stage 5 on its validation scenes (how stage 6 was chosen) and their oracle.
"$SGF" eval --data "$DATA/tune" --model assets/models/sgfusion --modes full,oracle \
    --json "$MODELS/eval-tune.json"
[ ! -f "$MODELS/shipped-5.pt" ] || "$SGF" eval --data "$DATA/tune" --model "$MODELS/shipped-5" \
    --modes full --json "$MODELS/eval-tune-stage5.json"
# Instances by average linkage (the default) against the paper's union-find components, on both
# splits, every mode ("Instances by average linkage").
for set in test tune; do
    for rule in average components; do
        "$SGF" eval --data "$DATA/$set" --model assets/models/sgfusion --instances "$rule" \
            --modes full,incremental,incremental_no_fusion,incremental_no_same_part,oracle \
            --json "$MODELS/eval-$set-instances-$rule.json"
    done
done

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
