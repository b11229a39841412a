// `sgfusion view [PATH]`: the interactive viewer over the live pipeline (no PATH: the built-in
// demo scene, generated once with the demo's fixed seed). `--script FILE` runs a scripted
// session (ui/script.h) in the real window.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/command.h"
#include "engine/core/error.h"
#include "engine/graph/label_completion.h"
#include "engine/render/gl_context.h"
#include "engine/render/renderer.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/scene.h"
#include "ui/viewer.h"

namespace sgf::app {
namespace {

namespace fs = std::filesystem;

struct ViewArgs {
    std::string path;
    std::string script;
    std::string model;
    std::string size = "1280x800";
    std::string export_dir = "out/view";
    io::SourceOptions source;
    PipelineOptions pipeline;
    double speed_fps = 30.0;
    float completion_radius_m = graph::kCompletionRadiusM;
    bool paused = false;
};

// The demo scene of `make demo` (sgfusion synth --out out/demo/synth --scenes 1 --seed 1): used
// where the demo made it, else generated once into the user's cache folder.
std::string DemoScene() {
    const fs::path made_by_demo = fs::path("out/demo/synth") / synth::SceneFolderName(0);
    if (synth::IsFinishedScene(made_by_demo.string())) return made_by_demo.string();
    const char* cache = std::getenv("XDG_CACHE_HOME");
    const char* home = std::getenv("HOME");
    const fs::path base = cache && *cache ? fs::path(cache)
                          : home && *home ? fs::path(home) / ".cache"
                                          : fs::temp_directory_path();
    const fs::path folder = base / "sgfusion" / "demo" / synth::SceneFolderName(0);
    if (synth::IsFinishedScene(folder.string())) return folder.string();
    std::cout << "generating the demo scene (once) into " << folder.string() << "\n";
    std::error_code ec;
    fs::create_directories(folder.parent_path(), ec);
    std::string error;
    auto context = render::CreateOsMesaContext({}, &error);
    if (!context) throw std::runtime_error("no offscreen GL context: " + error);
    render::Renderer renderer(*context);
    const synth::CaptureParams params;
    const std::uint64_t dataset_seed = 1;
    const synth::SceneIdentity identity{synth::SceneFolderName(0), dataset_seed, 0,
                                        synth::SceneSeed(dataset_seed, 0)};
    synth::WriteSceneFolder(
        synth::GenerateScene(synth::DatasetSceneParams(params, identity), identity.scene_seed),
        params, identity, folder.string(), &renderer);
    return folder.string();
}

int RunView(const ViewArgs& args) {
    ui::ViewerOptions options;
    char x = 0;
    std::istringstream size(args.size);
    if (!(size >> options.width >> x >> options.height) || x != 'x' || options.width < 320 ||
        options.height < 240) {
        throw UsageError("--size must be WxH (at least 320x240), not '" + args.size + "'");
    }
    options.script = args.script;
    options.export_dir = args.export_dir;
    options.autoplay = !args.paused;
    options.engine.path = args.path.empty() ? DemoScene() : args.path;
    options.engine.source = args.source;
    options.engine.params = MakePipelineParams(args.pipeline);
    options.engine.frames_per_second = args.speed_fps;
    options.engine.completion_radius_m = args.completion_radius_m;
    if (!args.pipeline.no_gnn) {
        options.engine.model = std::make_shared<const gnn::Model>(LoadInferenceModel(args.model));
    }
    return ui::RunViewer(options);
}

}  // namespace

void RegisterViewCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* cmd = app.add_subcommand(
        "view", "The interactive viewer over the live pipeline (no PATH: the built-in demo scene)");
    cmd->add_option("PATH", args->path, "sequence folder or .sens file (default: the demo scene)");
    cmd->add_option("--script", args->script,
                    "run a scripted session: play, pause, step N, seek N, wait N|Nms|idle, mode M, "
                    "select node ID|largest|none, select edge A B, screenshot FILE [window|view], "
                    "dump-selection FILE, quit");
    CLI::Option* no_gnn = AddPipelineOptions(*cmd, args->pipeline, "no predictions");
    cmd->add_option("--model", args->model, "model (default: the shipped one)")->excludes(no_gnn);
    AddCompletionOption(*cmd, args->completion_radius_m)->excludes(no_gnn);
    cmd->add_option("--size", args->size, "window size WxH");
    cmd->add_option("--speed", args->speed_fps,
                    "playback speed, frames per second (0: as fast as possible)")
        ->check(CLI::Range(0.0, 1000.0));
    cmd->add_flag("--paused", args->paused, "start paused (scripted sessions always do)");
    cmd->add_option("--export-dir", args->export_dir, "folder of the export buttons");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunView(*args); }; });
}

}  // namespace sgf::app
