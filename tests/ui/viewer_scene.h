#pragma once
// The fixed generated scene of the viewer's GL tests: `synth` seed 3, scene 0, 60 frames at
// 320x240, run through the pipeline and the shipped network at its last frame. Generated once
// per build of the test program into the test temporary folder (a folder named after the
// program's modification time, so no other build's scene is reused).

#include <memory>
#include <string>

#include "engine/pipeline/scene_snapshot.h"

namespace sgf::testing {

/// The scene folder (generated on first use; needs the current GL context for the capture).
const std::string& ViewerTestScenePath();

/// The snapshot at the last frame with predictions and the graph layout, stage times zeroed
/// (pictures must not depend on the clock).
std::shared_ptr<const pipeline::SceneSnapshot> ViewerTestSnapshot();

}  // namespace sgf::testing
