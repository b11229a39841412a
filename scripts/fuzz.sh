#!/usr/bin/env bash
# `make fuzz`: builds the libFuzzer harnesses of tests/fuzz (clang, ASan + UBSan, build-fuzz) and
# runs each for FUZZ_SECONDS (default 5) from its seed corpus tests/fuzz/corpus/NAME. New inputs
# go to build-fuzz/corpus/NAME (the repository's corpus is only read); a crash, an uncaught
# exception other than InputError, a sanitizer report or a slow input fails the target and leaves
# the input in build-fuzz/artifacts/. FUZZ_SEED (default 1) fixes libFuzzer's random seed so
# that CI explores the same inputs from run to run (a failure is reproducible, not luck);
# FUZZ_SEED=0 lets libFuzzer pick one, for exploring.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
SECONDS_EACH=${FUZZ_SECONDS:-5}
SEED=${FUZZ_SEED:-1}
export CC=clang-14 CXX=clang++-14
start=$(date +%s)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Release -DSGF_WERROR=OFF -DSGF_FUZZ=ON \
    -DSGF_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz -j "$JOBS" --target sgf_fuzzers
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p build-fuzz/artifacts build-fuzz/tmp
for seeds in tests/fuzz/corpus/*/; do
    name=$(basename "$seeds")
    work=build-fuzz/corpus/$name
    mkdir -p "$work"
    echo "fuzz: $name for ${SECONDS_EACH} s"
    log=build-fuzz/$name.log
    status=0
    TMPDIR="$PWD/build-fuzz/tmp" "build-fuzz/tests/fuzz/${name}_fuzz" -max_total_time="$SECONDS_EACH" \
        -seed="$SEED" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="build-fuzz/artifacts/${name}-" "$work" "$seeds" >"$log" 2>&1 || status=$?
    grep -E '^stat::(number_of_executed_units|new_units_added)' "$log" | tr '\n' ' ' || true
    echo
    if [ "$status" -ne 0 ]; then
        tail -n 60 "$log" >&2
        echo "fuzz: $name FAILED (exit $status; input in build-fuzz/artifacts/, log $log)" >&2
        exit 1
    fi
done
rm -rf build-fuzz/tmp
echo "fuzz: all harnesses clean; total $(( $(date +%s) - start )) s"
