#include "ui/viewer.h"

#include <GLFW/glfw3.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/pipeline/stage_timings.h"
#include "ui/glfw_context.h"
#include "ui/panels.h"
#include "ui/script.h"

namespace sgf::ui {
namespace {

using Clock = std::chrono::steady_clock;

void ApplyCommands(const UiCommands& c, const ViewerOptions& options, EngineWorker& engine,
                   ViewerState& state, ViewerFrame& frame, const pipeline::SceneSnapshot& snap);

// =============================================================================================
// Script execution: one command at a time between UI frames; a command that waits returns
// false until it is done.
// =============================================================================================

class ScriptRunner {
public:
    ScriptRunner(const ViewerOptions& options, std::vector<ScriptCommand> commands)
        : options_(options), path_(options.script), commands_(std::move(commands)) {}

    bool Done() const { return next_ >= commands_.size(); }
    bool quit() const { return quit_; }

    /// Runs commands until one has to wait for later frames. `captured` is true when this frame
    /// was drawn after a pending screenshot's settle frames.
    void Advance(EngineWorker& engine, ViewerState& state, ViewerFrame& frame,
                 const pipeline::SceneSnapshot& snap) {
        while (!Done() && !quit_) {
            if (!Run(commands_[next_], engine, state, frame, snap)) return;
            ++next_;
            started_ = false;
        }
    }

private:
    [[noreturn]] void Fail(const ScriptCommand& c, const std::string& reason) const {
        throw InputError(path_ + ":" + std::to_string(c.line), std::nullopt, reason);
    }

    bool Run(const ScriptCommand& c, EngineWorker& engine, ViewerState& state, ViewerFrame& frame,
             const pipeline::SceneSnapshot& snap) {
        const auto& a = c.args;
        const bool first = !started_;
        started_ = true;
        if (c.name == "play") {
            engine.Play();
        } else if (c.name == "pause") {
            engine.Pause();
            return WaitIdle(engine, first);
        } else if (c.name == "step" || c.name == "seek") {
            if (first) {
                if (c.name == "step") {
                    engine.Step(std::stoi(a[0]));
                } else {
                    engine.Seek(std::stoi(a[0]));
                }
            }
            return WaitIdle(engine, first);
        } else if (c.name == "wait") {
            return Wait(c, engine, first);
        } else if (c.name == "mode") {
            state.view.mode = *ParseColorMode(a[0]);
        } else if (c.name == "select") {
            Select(c, state, snap);
        } else if (c.name == "threshold") {
            state.view.edge_threshold = std::stof(a[0]);
        } else if (c.name == "same-part") {
            state.view.show_same_part = a[0] == "on";
        } else if (c.name == "back-faces") {
            state.view.cull_back_faces = a[0] == "hide";
        } else if (c.name == "camera") {
            if (a[0] == "reset") {
                state.camera_ready = false;
                state.follow_camera = false;
            } else if (a[0] == "follow") {
                state.follow_camera = true;
            } else if (a[0] == "zoom") {
                state.camera.Zoom(std::stod(a[1]));
            } else {
                state.camera.Orbit(std::stod(a[1]) * M_PI / 180.0, std::stod(a[2]) * M_PI / 180.0);
            }
        } else if (c.name == "screenshot") {
            // Two frames drawn with the current state first, so ImGui's layout has settled.
            if (first) settle_ = 2;
            if (settle_-- > 0) return false;
            const bool view = a.size() == 2 && a[1] == "view";
            io::WritePng(a[0], view ? frame.ReadView(snap, state) : frame.ReadWindow());
        } else if (c.name == "export") {
            // The export buttons; the engine thread writes the glTF and JSON, then reports.
            if (first) {
                UiCommands press;
                press.export_gltf = a[0] == "gltf";
                press.export_json = a[0] == "json";
                press.export_view_png = a[0] == "view";
                press.export_window_png = a[0] == "window";
                state.status.clear();
                ApplyCommands(press, options_, engine, state, frame, snap);
            }
            if (a[0] == "gltf" || a[0] == "json") {
                if (std::string m = engine.TakeMessage(); !m.empty()) state.status = std::move(m);
                if (state.status.empty()) return false;
            }
            if (state.status.rfind("wrote", 0) != 0) Fail(c, "export: " + state.status);
        } else if (c.name == "dump-selection") {
            std::ofstream out(a[0]);
            out << SelectionJson(state, snap) << "\n";
            if (!out) throw OutputError(a[0], "cannot write the selection");
        } else if (c.name == "dump-stats") {
            std::ofstream out(a[0]);
            out << fmt::format(
                "{{\"ui_fps\": {:.2f}, \"engine_fps\": {:.2f}, \"view_ms\": {:.1f}, "
                "\"view_scale\": {:.2f}, "
                "\"cloud_ms\": {:.1f}, \"panels_ms\": {:.1f}, \"swap_ms\": {:.1f}, "
                "\"frame_ms\": {:.1f}, \"frame\": {}, \"playing\": {}, "
                "\"surfels\": {}, \"segments\": {}, \"edges\": {}}}\n",
                state.ui_fps, state.engine_fps, state.view_ms, state.view_scale, state.cloud_ms,
                state.panels_ms, state.swap_ms, state.frame_ms, snap.frame,
                state.playing ? "true" : "false", snap.surfels.size(), snap.segments.size(),
                snap.edges.size());
            if (!out) throw OutputError(a[0], "cannot write the stats");
        } else if (c.name == "quit") {
            quit_ = true;
        }
        return true;
    }

    bool WaitIdle(EngineWorker& engine, bool first) {
        // The engine may not have picked the command up yet on the first frame.
        if (first) return false;
        if (!engine.Error().empty()) throw std::runtime_error("engine: " + engine.Error());
        return engine.Idle();
    }

    bool Wait(const ScriptCommand& c, EngineWorker& engine, bool first) {
        const std::string& w = c.args[0];
        if (w == "idle") return WaitIdle(engine, first);
        if (w.size() > 2 && w.substr(w.size() - 2) == "ms") {
            if (first) until_ = Clock::now() + std::chrono::milliseconds(std::stoll(w));
            return Clock::now() >= until_;
        }
        if (first) frames_until_ = engine.FramesProcessed() + std::stoll(w);
        return engine.FramesProcessed() >= frames_until_ || (!first && engine.Idle());
    }

    void Select(const ScriptCommand& c, ViewerState& state, const pipeline::SceneSnapshot& snap) {
        const auto& a = c.args;
        state.selected_edge.reset();
        if (a[0] == "none") {
            state.view.selected = SegmentId();
        } else if (a[0] == "largest") {
            state.view.selected = snap.LargestSegment();
            if (state.view.selected.value() == 0) Fail(c, "select largest: no segments yet");
        } else if (a[0] == "node") {
            const SegmentId id(std::stoll(a[1]));
            if (snap.Segment(id) == nullptr) Fail(c, "select node: no node " + a[1] + " now");
            state.view.selected = id;
        } else {
            const SegmentId from(std::stoll(a[1])), to(std::stoll(a[2]));
            if (snap.Edge(from, to) == nullptr)
                Fail(c, "select edge: no edge " + a[1] + " " + a[2]);
            state.view.selected = from;
            state.selected_edge = std::pair{from, to};
        }
    }

    const ViewerOptions& options_;
    std::string path_;
    std::vector<ScriptCommand> commands_;
    std::size_t next_ = 0;
    bool started_ = false;
    bool quit_ = false;
    int settle_ = 0;
    Clock::time_point until_;
    long long frames_until_ = 0;
};

std::string FramePng(const ViewerOptions& options, const char* what, int frame) {
    std::filesystem::create_directories(options.export_dir);
    return (std::filesystem::path(options.export_dir) / fmt::format("{}-{:06d}.png", what, frame))
        .string();
}

void ApplyCommands(const UiCommands& c, const ViewerOptions& options, EngineWorker& engine,
                   ViewerState& state, ViewerFrame& frame, const pipeline::SceneSnapshot& snap) {
    if (c.play) engine.Play();
    if (c.pause) engine.Pause();
    if (c.step > 0) engine.Step(c.step);
    if (c.seek >= 0) engine.Seek(c.seek);
    if (c.speed_fps >= 0) engine.SetSpeed(c.speed_fps);
    if (c.export_gltf || c.export_json) engine.RequestExport(options.export_dir, c.export_gltf);
    try {
        if (c.export_view_png) {
            const std::string path = FramePng(options, "view", snap.frame);
            io::WritePng(path, frame.ReadView(snap, state));
            state.status = "wrote " + path;
        }
        if (c.export_window_png) {
            const std::string path = FramePng(options, "window", snap.frame);
            io::WritePng(path, frame.ReadWindow());
            state.status = "wrote " + path;
        }
    } catch (const std::exception& e) {
        state.status = e.what();
    }
}

}  // namespace

int RunViewer(const ViewerOptions& options) {
    std::optional<ScriptRunner> script;
    if (!options.script.empty()) script.emplace(options, ParseScript(options.script));
    std::string error;
    auto window = GlfwContext::Create({.width = options.width,
                                       .height = options.height,
                                       .title = "SceneGraphFusion viewer",
                                       .visible = true,
                                       .vsync = true},
                                      &error);
    if (!window) throw std::runtime_error(error);
    EngineWorker engine(options.engine);
    ViewerFrame frame(*window, window->window());
    ViewerState state;
    state.speed_fps = static_cast<float>(options.engine.frames_per_second);
    if (!script && options.autoplay) engine.Play();
    std::deque<Clock::time_point> frame_times;
    while (!window->ShouldClose()) {
        glfwPollEvents();
        frame_times.push_back(Clock::now());
        while (frame_times.front() < frame_times.back() - std::chrono::seconds(1)) {
            frame_times.pop_front();
        }
        state.ui_fps = static_cast<double>(frame_times.size() - 1);
        if (frame_times.size() > 2) {
            std::vector<double> gaps;
            for (std::size_t i = 1; i < frame_times.size(); ++i) {
                gaps.push_back(
                    std::chrono::duration<double, std::milli>(frame_times[i] - frame_times[i - 1])
                        .count());
            }
            state.frame_ms = pipeline::Quantile(std::move(gaps), 0.5);
        }
        const std::shared_ptr<const pipeline::SceneSnapshot> snap = engine.Latest();
        if (const std::string e = engine.Error(); !e.empty()) {
            throw std::runtime_error("engine: " + e);
        }
        state.playing = engine.playing();
        state.engine_fps = engine.EngineFps();
        if (std::string m = engine.TakeMessage(); !m.empty()) state.status = std::move(m);
        UiCommands commands;
        const int w = window->FramebufferWidth(), h = window->FramebufferHeight();
        if (w > 0 && h > 0) frame.Draw(*snap, state, &commands, w, h);
        ApplyCommands(commands, options, engine, state, frame, *snap);
        if (script) {
            script->Advance(engine, state, frame, *snap);
            if (script->quit() || script->Done()) break;
        }
        const Clock::time_point swap_start = Clock::now();
        window->SwapBuffers();
        state.swap_ms =
            std::chrono::duration<double, std::milli>(Clock::now() - swap_start).count();
    }
    return 0;
}

ColorImage RenderUiPicture(const pipeline::SceneSnapshot& snap, ViewerState state, int width,
                           int height) {
    std::string error;
    auto context = render::CreateOsMesaContext({width, height}, &error);
    if (!context) throw std::runtime_error("no offscreen GL context: " + error);
    ViewerFrame frame(*context, nullptr);
    state.has_engine = false;
    for (int i = 0; i < 2; ++i) {
        UiCommands ignored;
        frame.Draw(snap, state, &ignored, width, height, 1.0f / 60.0f);
    }
    return frame.ReadWindow();
}

}  // namespace sgf::ui
