#pragma once
/// The viewer application: a GLFW window over the engine thread (`sgfusion view`), optionally
/// driven by a script, and the same window drawn headless (`sgfusion snapshot --ui`).

#include <string>

#include "engine/pipeline/scene_snapshot.h"
#include "ui/engine_worker.h"
#include "ui/viewer_frame.h"

namespace sgf::ui {

/// Options of the window.
struct ViewerOptions {
    EngineOptions engine;
    int width = 1280;                     ///< window size, screen coordinates
    int height = 800;                     ///< screen coordinates
    std::string script;                   ///< script file, "" interactive
    std::string export_dir = "out/view";  ///< where the export buttons write
    bool autoplay = true;                 ///< interactive sessions start playing
};

/// Opens the window and runs until it is closed or the script quits; returns the exit status.
/// Throws on a missing display, a bad script or an engine error (the message names the cause).
int RunViewer(const ViewerOptions& options);

/// The whole viewer window (`width` x `height`) over `snap`, drawn offscreen through OSMesa with
/// ImGui on a null platform: fixed delta time, two frames before the capture.
ColorImage RenderUiPicture(const pipeline::SceneSnapshot& snap, ViewerState state, int width,
                           int height);

}  // namespace sgf::ui
