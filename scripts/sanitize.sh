#!/usr/bin/env bash
# `make sanitize`: unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, then the
# threaded code of `sgfusion` under ThreadSanitizer on a small generated sequence. clang builds in
# their own folders (build-asan, build-tsan), only the targets needed.
#
# Left out, and why: the ASan/UBSan tests are those of core, io, recon, graph and export
# (sgf_sanitize_tests, tests/CMakeLists.txt); gnn, eval and pipeline link LibTorch (not
# instrumented, and its one translation unit is the slowest to build), and the command-line tests
# need all of sgfusion. The parsers run under ASan + UBSan in `make fuzz` as well. Under TSan
# `run` goes once without and once with the network in its GNN thread (LibTorch pinned to one
# intra-op thread, so its own pool is idle; LibTorch is not instrumented, the hand-over between
# our threads is), and OpenCV runs on one thread. Leak detection is off in the unit tests (Graphviz and
# fontconfig keep allocations until exit); the fuzzers keep it on.
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-$(nproc)}
SGFUSION=${SGFUSION:-build/app/sgfusion}   # the Release build makes the test sequence
export CC=clang-14 CXX=clang++-14
start=$(date +%s)

configure() {  # configure DIR SANITIZERS [extra cmake args]
    local dir=$1 san=$2
    shift 2
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSGF_WERROR=OFF \
        -DSGF_SANITIZE="$san" "$@" >/dev/null
}

# --- ASan + UBSan: the unit tests of the modules below LibTorch ----------------------------------
configure build-asan "address,undefined"
cmake --build build-asan -j "$JOBS" --target sgf_sanitize_tests
rm -rf build-asan/tmp && mkdir -p build-asan/tmp
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
TEST_TMPDIR="$PWD/build-asan/tmp/" build-asan/tests/sgf_sanitize_tests --gtest_brief=1
echo "sanitize: ASan+UBSan unit tests clean ($(( $(date +%s) - start )) s so far)"

# --- TSan: the threaded command lines on a generated sequence -----------------------------------
configure build-tsan thread -DSGF_BUILD_TESTS=OFF
cmake --build build-tsan -j "$JOBS" --target sgfusion
work=build-tsan/work
rm -rf "$work" && mkdir -p "$work"
# The sequence comes from the Release build: generating it under TSan would only add Mesa's
# uninstrumented llvmpipe threads.
"$SGFUSION" synth --out "$work/synth" --scenes 2 --seed 1 --frames 60 >/dev/null
printf '%s\n' "$work/synth/scene_0000" "$work/synth/scene_0001" >"$work/scans.txt"
# Suppressed: reports inside uninstrumented Debian libraries only (GDAL, fontconfig, glib, pango;
# see the file for each).
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan-suppressions.txt"
export OPENCV_FOR_THREADS_NUM=1 OMP_NUM_THREADS=1
build-tsan/app/sgfusion run "$work/synth/scene_0000" --out "$work/run" --no-gnn
# The online pipeline with the shipped network in its own thread (PipelineRunner: mailbox,
# merges of results computed on older graphs). LibTorch itself is not instrumented; our side of
# the hand-over is.
build-tsan/app/sgfusion run "$work/synth/scene_0000" --out "$work/run-gnn"
build-tsan/app/sgfusion export --list "$work/scans.txt" --out "$work/batch" --jobs 2 --no-gnn
echo "sanitize: TSan run (with and without the GNN thread) and export --jobs 2 clean; total $(( $(date +%s) - start )) s"
