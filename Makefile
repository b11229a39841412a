# The two commands of the README: `make demo` and `make test`. Both install what is missing.
BUILD_DIR  ?= build
BUILD_TYPE ?= Release
JOBS       ?= $(shell nproc)
SHARED     ?= ../shared
SAMPLE     := $(SHARED)/data/7scenes-redkitchen-50
SGFUSION   := $(BUILD_DIR)/app/sgfusion
# ccache (when present) keys objects by paths relative to the checkout, so a fresh clone in
# another folder reuses what an earlier build compiled.
export CCACHE_BASEDIR  := $(CURDIR)
export CCACHE_NOHASHDIR := 1

.PHONY: all deps configure build demo test sanitize fuzz long-run viewer-fps screenshots format format-check clean

all: build

deps:
	bash scripts/install-deps.sh

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The built-in default scene: generated once with a fixed seed (later runs skip it).
DEMO_SCENE := out/demo/synth/scene_0000

# The main job on the built-in default scene, and on the real 7-Scenes sample in ../shared; it
# ends with the demo scene's result set (run writes the export set after graph.json) and two
# pictures of it drawn from the result folder.
demo: build
	mkdir -p out/demo
	$(SGFUSION) synth --out out/demo/synth --scenes 1 --seed 1
	$(SGFUSION) info $(DEMO_SCENE)
	$(SGFUSION) snapshot $(SAMPLE) --out out/demo/snapshot.png
	$(SGFUSION) run $(DEMO_SCENE) --out out/demo/run
	$(SGFUSION) snapshot out/demo/run --out out/demo/segments.png --mode segments
	$(SGFUSION) snapshot out/demo/run --out out/demo/semantic.png --mode semantic
	@echo "demo: the demo scene's labelled glTF, scene graph and graph picture:"
	@echo "  $(CURDIR)/out/demo/run/scene.glb"
	@echo "  $(CURDIR)/out/demo/run/graph.json"
	@echo "  $(CURDIR)/out/demo/run/graph.svg"

# Every test through CTest; a virtual X server lets the window tests run headless.
test: build
	cd $(BUILD_DIR) && xvfb-run -a -s "-screen 0 1280x1024x24" ctest --output-on-failure -j $(JOBS)

# Unit tests of core, io, recon, graph, export under ASan + UBSan, then `run` and `export --list
# --jobs 2` under TSan on generated scenes (clang, build-asan and build-tsan; scripts/sanitize.sh
# says what is left out and why).
sanitize: build
	JOBS=$(JOBS) SGFUSION=$(SGFUSION) bash scripts/sanitize.sh

# Every libFuzzer harness of tests/fuzz for FUZZ_SECONDS each (5; about 80 s in all, build aside).
fuzz: deps
	JOBS=$(JOBS) bash scripts/fuzz.sh

# A 5000-frame multi-room sequence end to end: per-frame time, map size and memory
# (out/long-run/summary.txt; figures in docs/BENCHMARKS.md). Not part of CI (estimated 10 minutes
# on a quiet 2-core machine).
long-run: build
	SGFUSION=$(SGFUSION) bash scripts/long-run.sh

# The viewer's UI frame rate while the demo scene plays, in a real window under Xvfb
# (out/viewer-fps/summary.txt; figures in docs/BENCHMARKS.md). Not part of CI (30 s).
viewer-fps: build
	SGFUSION=$(SGFUSION) bash scripts/viewer-fps.sh

# The README's pictures, made by the project's own commands.
screenshots: build
	$(SGFUSION) snapshot $(SAMPLE) --out screenshots/demo-snapshot.png
	$(SGFUSION) snapshot $(SAMPLE) --out screenshots/kitchen-segments.png --mode segments
	$(SGFUSION) snapshot $(SAMPLE) --out screenshots/kitchen-semantic.png --mode semantic
	$(SGFUSION) synth --out out/demo/synth --scenes 1 --seed 1
	$(SGFUSION) snapshot $(DEMO_SCENE) --out screenshots/demo-semantic.png --mode semantic --view orbit
	$(SGFUSION) snapshot $(DEMO_SCENE) --out screenshots/viewer-window.png --ui --size 1280x800 --frame 600 --mode semantic --select largest
	$(SGFUSION) snapshot $(DEMO_SCENE) --out screenshots/viewer-panoptic.png --mode panoptic --view orbit --size 960x600 --frame 600
	$(SGFUSION) run $(DEMO_SCENE) --out out/screenshots/demo-run
	$(SGFUSION) export out/screenshots/demo-run --out out/screenshots/demo-graph --graph-max-edges 50
	cp out/screenshots/demo-graph/graph.png screenshots/demo-graph.png
	$(SGFUSION) synth --out out/screenshots/synth --scenes 4 --seed 6 --frames 300
	$(SGFUSION) synth --contact-sheet out/screenshots/synth --out screenshots/synth-contact-sheet.png --per-scene 3

format:
	git ls-files '*.cpp' '*.h' | xargs clang-format -i

format-check:
	git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror

clean:
	rm -rf $(BUILD_DIR) build-asan build-tsan build-fuzz out
