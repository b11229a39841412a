#!/usr/bin/env bash
# Installs every build, test and run-time dependency of SceneGraphFusion: Debian 12 packages, then
# the two validators the tests run (Khronos glTF-Validator, Ajv), pinned in
# scripts/validators/package-lock.json, from npm into the git-ignored scripts/validators/node_modules.
# Idempotent: what is present is skipped, so a second run does nothing and needs no network.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
    build-essential cmake ninja-build pkg-config ccache clang-format
    clang-14 libclang-rt-14-dev llvm-14   # make sanitize / make fuzz: sanitizers, libFuzzer, symbolizer
    time                   # /usr/bin/time -v: peak memory of make long-run
    libeigen3-dev          # Eigen 3.4
    libopencv-dev          # OpenCV 4.6 (codecs, imgproc)
    libglfw3-dev           # GLFW 3.3 (window context of the viewer)
    libimgui-dev           # Dear ImGui 1.86
    libstb-dev             # stb, linked by Debian's libimgui
    libglm-dev             # GLM
    libosmesa6-dev         # OSMesa offscreen GL (llvmpipe)
    libgl-dev
    python3-glad           # GL loader generator, run offline at build time
    libtinygltf-dev        # tinygltf
    libtorch-dev           # LibTorch 1.13 (CPU)
    libopenblas0-pthread   # fast BLAS for LibTorch (the reference BLAS is ~8x slower)
    libgtest-dev libgmock-dev
    nlohmann-json3-dev
    libcli11-dev
    libfmt-dev
    libgraphviz-dev graphviz
    zlib1g-dev libpng-dev libjpeg-dev
    xvfb xauth
    nodejs                 # runs the validators of the tests (Node 18 or newer)
)
# Node builds such as NodeSource's ship npm inside their nodejs package (which conflicts with
# Debian's npm package): ask for npm only when no npm is on the PATH.
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages present"
else
    echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
    echo "install-deps: packages done"
fi

# npm ls checks the installed tree against package.json offline; npm ci installs the lock file's
# exact versions.
validators=scripts/validators
if npm ls --prefix "$validators" >/dev/null 2>&1; then
    echo "install-deps: validators present ($validators/node_modules)"
else
    echo "install-deps: installing the validators into $validators/node_modules (npm ci)"
    npm ci --prefix "$validators" --no-audit --no-fund --loglevel=error
    echo "install-deps: validators done"
fi
