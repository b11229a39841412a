// `sgfusion synth`: procedural RGB-D sequences with ground truth (docs/DATASET.md).
//   synth --out DIR --scenes N --seed S [--frames F] [--room TYPE | --room-order balanced|seed]
//         [--width W --height H] [--clean] [--sensor FILE]
//   synth --stats DIR
//   synth --contact-sheet DIR --out PNG [--per-scene K] [--max-scenes M]
#include <fmt/format.h>
#include <malloc.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/render/gl_context.h"
#include "engine/render/renderer.h"
#include "engine/synth/contact_sheet.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/gt_files.h"
#include "engine/synth/scene.h"
#include "engine/synth/stats.h"

namespace sgf::app {
namespace {

namespace fs = std::filesystem;

struct SynthArgs {
    std::string out;
    std::string stats_dir;
    std::string sheet_dir;
    int scenes = 1;
    std::uint64_t seed = 1;
    int frames = 900;  // 30 s at 30 Hz: a quick hand-held scan (mean coverage ~0.8)
    std::string room;
    std::string room_order = "balanced";
    int width = 640;
    int height = 480;
    bool clean = false;
    std::string sensor_file;
    int per_scene = 3;
    int max_scenes = 4;
    int walk_candidates = 8;  // generator version 8 (version 7: 1)
    int walk_focus = 4;
};

int RunStats(const SynthArgs& args) {
    std::cout << synth::FormatStats(synth::CollectStats(args.stats_dir));
    return 0;
}

int RunContactSheet(const SynthArgs& args) {
    synth::ContactSheetParams params;
    params.per_scene = args.per_scene;
    params.max_scenes = args.max_scenes;
    const ColorImage sheet = synth::MakeContactSheet(args.sheet_dir, params);
    io::WritePng(args.out, sheet);
    std::cout << fmt::format("wrote {} ({}x{})\n", args.out, sheet.width(), sheet.height());
    return 0;
}

synth::CaptureParams MakeParams(const SynthArgs& args) {
    synth::CaptureParams params;
    params.width = args.width;
    params.height = args.height;
    params.trajectory.frames = args.frames;
    params.walk_candidates = args.walk_candidates;
    params.walk_focus_candidates = args.walk_focus;
    if (!args.sensor_file.empty()) {
        params.sensor =
            synth::SensorParamsFromJson(io::ReadTextFile(args.sensor_file), args.sensor_file);
    }
    params.sensor.clean = params.sensor.clean || args.clean;
    if (!args.room.empty()) {
        synth::RoomType type;
        SGF_ASSERT(synth::ParseRoomType(args.room, &type));  // checked by CLI11
        params.scene.room_type = static_cast<int>(type);
    }
    params.room_order =
        args.room_order == "seed" ? synth::RoomOrder::kSeed : synth::RoomOrder::kBalanced;
    return params;
}

int RunGenerate(const SynthArgs& args) {
    const auto start = std::chrono::steady_clock::now();
    // Every frame allocates a few megabytes of images; glibc would mmap and unmap each one,
    // and the page faults cost a fifth of the frame time. Keep them on the heap instead.
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    const synth::CaptureParams params = MakeParams(args);  // reads --sensor before any output
    std::error_code ec;
    fs::create_directories(args.out, ec);
    if (ec || !fs::is_directory(args.out, ec)) {
        throw OutputError(
            args.out, "cannot create output folder" + (ec ? ": " + ec.message() : std::string()));
    }
    std::unique_ptr<render::GlContext> context;
    std::unique_ptr<render::Renderer> renderer;
    if (args.frames > 0) {
        std::string error;
        context = render::CreateOsMesaContext({}, &error);
        if (!context) throw std::runtime_error("no offscreen GL context: " + error);
        renderer = std::make_unique<render::Renderer>(*context);
    }
    FrameProgress progress;
    int written = 0, skipped = 0;
    long long frames = 0;
    double frame_seconds = 0.0, reach_seconds = 0.0, choice_seconds = 0.0, coverage_sum = 0.0;
    int objects = 0, below_half = 0;
    std::vector<std::pair<double, std::string>> walks;  // metres, scene
    for (int i = 0; i < args.scenes; ++i) {
        const std::string name = synth::SceneFolderName(i);
        const std::string folder = (fs::path(args.out) / name).string();
        if (synth::IsFinishedScene(folder)) {
            ++skipped;
            continue;
        }
        progress.ShowText(fmt::format("scene {}/{}: generating", i + 1, args.scenes));
        const synth::SceneIdentity identity{name, args.seed, i, synth::SceneSeed(args.seed, i)};
        const synth::Scene scene =
            synth::GenerateScene(synth::DatasetSceneParams(params, identity), identity.scene_seed);
        const synth::SceneWriteResult result = synth::WriteSceneFolder(
            scene, params, identity, folder, renderer.get(), [&](int done, int total) {
                if (done % 10 == 0 || done == total) {
                    progress.ShowText(
                        fmt::format("scene {}/{}: frame {}/{}", i + 1, args.scenes, done, total));
                }
            });
        ++written;
        frames += result.frames;
        frame_seconds += result.frame_seconds;
        reach_seconds += result.reach_seconds;
        choice_seconds += result.choice_seconds;
        coverage_sum += synth::MeanCoverage(result.coverage);
        if (result.frames > 0) walks.emplace_back(result.walk_length_m, name);
        for (const synth::ObjectCoverage& c : result.coverage) {
            ++objects;
            below_half += c.Fraction() < synth::kPoorCoverage;
        }
    }
    progress.Clear();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << fmt::format(
        "wrote {} scene(s) to {} ({} already there, skipped): {} frames, "
        "{:.1f} s\n",
        written, args.out, skipped, frames, seconds);
    if (frames > 0) {
        std::cout << fmt::format(
            "{:.1f} frames/s ({}x{}, render to files), mean coverage {:.3f} "
            "(reachable views {:.1f} s per scene, choice of walk {:.1f} s per scene)\n",
            frames / frame_seconds, args.width, args.height, coverage_sum / written,
            reach_seconds / written, choice_seconds / written);
        std::cout << fmt::format(
            "objects below half coverage: {} of {} (synth --stats {} lists the lowest)\n",
            below_half, objects, args.out);
    }
    if (!walks.empty()) {
        // A walk that stalls leaves most of its room unseen (docs/DATASET.md, "The walk of
        // generator version 7"): the shortest walk is worth a look.
        std::sort(walks.begin(), walks.end());
        std::cout << fmt::format("camera walks: shortest {:.1f} m ({}), median {:.1f} m\n",
                                 walks.front().first, walks.front().second,
                                 walks[walks.size() / 2].first);
    }
    return 0;
}

int RunSynth(const SynthArgs& args) {
    if (!args.stats_dir.empty()) return RunStats(args);
    if (!args.sheet_dir.empty()) return RunContactSheet(args);
    return RunGenerate(args);
}

}  // namespace

void RegisterSynthCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<SynthArgs>();
    CLI::App* cmd = app.add_subcommand(
        "synth", "Generate synthetic RGB-D scenes with ground truth (docs/DATASET.md)");
    cmd->add_option("--out", args->out, "output folder (generation) or PNG (--contact-sheet)");
    cmd->add_option("--scenes", args->scenes, "number of scenes")->check(CLI::Range(1, 100000));
    cmd->add_option("--seed", args->seed, "dataset seed (scene i gets a seed derived from it)");
    cmd->add_option("--frames", args->frames, "frames per scene at 30 Hz; 0 writes gt/ only")
        ->check(CLI::Range(0, 100000));
    std::vector<std::string> rooms;
    for (int t = 0; t < synth::kNumRoomTypes; ++t) {
        rooms.push_back(synth::RoomTypeName(static_cast<synth::RoomType>(t)));
    }
    auto* room = cmd->add_option("--room", args->room,
                                 "room type of every scene (default: see --room-order)")
                     ->check(CLI::IsMember(rooms));
    auto* room_order =
        cmd->add_option("--room-order", args->room_order,
                        "balanced: every six scenes hold two bathrooms and one room of each other "
                        "type; seed: each scene's seed chooses (generator version 3)")
            ->check(CLI::IsMember({"balanced", "seed"}));
    cmd->add_option("--width", args->width, "image width, pixels")->check(CLI::Range(16, 4096));
    cmd->add_option("--height", args->height, "image height, pixels")->check(CLI::Range(16, 4096));
    cmd->add_flag("--clean", args->clean, "no sensor noise or missing depth");
    cmd->add_option("--walk-candidates", args->walk_candidates,
                    "walks planned per scene; the one that covers its objects best is written "
                    "(default 8; 1: the single walk of generator version 7)")
        ->check(CLI::Range(1, 64));
    cmd->add_option("--walk-focus", args->walk_focus,
                    "with --walk-candidates > 1, walks focused on the objects the best one leaves "
                    "below 0.6 coverage, at most (default 4)")
        ->check(CLI::Range(0, 16));
    cmd->add_option("--sensor", args->sensor_file,
                    "sensor model parameters as JSON (keys as in scene.json's sensor_params, "
                    "docs/DATASET.md; missing keys keep their defaults)");
    auto* stats = cmd->add_option("--stats", args->stats_dir,
                                  "print class and predicate counts of a dataset folder");
    auto* sheet = cmd->add_option("--contact-sheet", args->sheet_dir,
                                  "make a contact sheet PNG (--out) of a dataset folder");
    cmd->add_option("--per-scene", args->per_scene, "contact sheet: frames per scene")
        ->check(CLI::Range(1, 16));
    cmd->add_option("--max-scenes", args->max_scenes, "contact sheet: scenes (rows)")
        ->check(CLI::Range(1, 64));
    stats->excludes(sheet);
    room->excludes(room_order);
    cmd->callback([args, cmd, &run] {
        if (args->stats_dir.empty() && args->out.empty()) {
            throw CLI::RequiredError(args->sheet_dir.empty() ? "--out (or --stats)" : "--out PNG");
        }
        if (!args->stats_dir.empty() && cmd->count("--out") > 0) {
            throw CLI::ValidationError("--stats", "takes no --out");
        }
        run = [args] { return RunSynth(*args); };
    });
}

}  // namespace sgf::app
