#!/usr/bin/env bash
# Checks the module layering of ARCHITECTURE.md on the source tree (run by CTest):
# heavy and platform headers stay in the modules that own them.
set -u
cd "$(dirname "$0")/.."
status=0
fail() { echo "layering: $*"; status=1; }

check() {  # check DESCRIPTION REGEX ALLOWED_PATH_REGEX DIRS...
    local what=$1 pattern=$2 allowed=$3; shift 3
    local hits
    hits=$(grep -rlE "#include *[<\"]($pattern)" "$@" 2>/dev/null | grep -vE "$allowed" || true)
    [ -n "$hits" ] && fail "$what outside its module: $(echo $hits)"
}

check "ImGui/GLFW"  'imgui|GLFW/'          '^ui/'                 engine
check "LibTorch"    'torch/|ATen/'         '^engine/gnn/.*\.cpp$' engine app ui
check "GL"          'GL/|glad/|epoxy/'     '^engine/render/'      engine
check "OpenCV"      'opencv2/'             '^engine/(io|recon)/.*\.cpp$' engine ui
check "tinygltf"    'tiny_gltf'            '^engine/export/.*\.cpp$' engine app ui
check "Graphviz"    'graphviz/|gvc\.h'     '^engine/export/.*\.cpp$|^ui/' engine app

# Headers of a module never include a module above it in ARCHITECTURE.md's table.
order=(core io render synth recon graph gnn eval export pipeline)
for i in "${!order[@]}"; do
    mod=${order[$i]}
    [ -d "engine/$mod" ] || continue
    for j in "${!order[@]}"; do
        [ "$j" -le "$i" ] && continue
        up=${order[$j]}
        hits=$(grep -rlE "#include *\"engine/$up/" "engine/$mod" 2>/dev/null || true)
        [ -n "$hits" ] && fail "engine/$mod includes engine/$up (dependencies point down): $(echo $hits)"
    done
    hits=$(grep -rlE '#include *"(ui|app)/' "engine/$mod" 2>/dev/null || true)
    [ -n "$hits" ] && fail "engine/$mod includes ui/ or app/: $(echo $hits)"
done

[ $status -eq 0 ] && echo "layering: ok"
exit $status
