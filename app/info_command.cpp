// `sgfusion info PATH`: what the readers see in a sequence.
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>

#include "app/command.h"
#include "engine/io/text_parse.h"

namespace sgf::app {
namespace {

struct InfoArgs {
    std::string path;
    io::SourceOptions source;
    bool json = false;
};

nlohmann::json IntrinsicsJson(const CameraIntrinsics& k) {
    return {{"width", k.width}, {"height", k.height}, {"fx", k.fx},
            {"fy", k.fy},       {"cx", k.cx},         {"cy", k.cy}};
}

nlohmann::json PoseJson(const Pose& pose) { return io::RowsOf4(pose.matrix()); }

std::string IntrinsicsText(const CameraIntrinsics& k) {
    return fmt::format("{}x{}  fx {:g}  fy {:g}  cx {:g}  cy {:g}", k.width, k.height, k.fx, k.fy,
                       k.cx, k.cy);
}

std::string PoseText(const Pose& pose) {
    std::string text;
    for (int r = 0; r < 3; ++r) {
        text += fmt::format("    [{:9.5f} {:9.5f} {:9.5f} {:9.5f}]\n", pose.matrix()(r, 0),
                            pose.matrix()(r, 1), pose.matrix()(r, 2), pose.matrix()(r, 3));
    }
    return text;
}

int RunInfo(const InfoArgs& args) {
    auto source = io::OpenFrameSource(args.path, args.source);
    const io::SequenceInfo& info = source->Info();
    const RgbdFrame first = source->Read(0);
    const RgbdFrame last = source->Read(source->Size() - 1);

    if (args.json) {
        nlohmann::json j = {
            {"path", info.path},
            {"format", io::FormatName(info.format)},
            {"frames", source->Size()},
            {"raw_frames", info.raw_frame_count},
            {"color_size", {info.color_width, info.color_height}},
            {"depth_size", {info.depth_width, info.depth_height}},
            {"depth_intrinsics", IntrinsicsJson(info.depth_intrinsics)},
            {"color_intrinsics", IntrinsicsJson(info.color_intrinsics)},
            {"depth_scale", info.depth_scale},
            {"gravity",
             {{"mode", io::GravityModeName(source->Gravity().mode)},
              {"turned", source->Gravity().turned},
              {"world_from_input", PoseJson(source->Gravity().world_from_input)},
              {"up_in_input",
               {source->Gravity().estimate.up_in_input.x(),
                source->Gravity().estimate.up_in_input.y(),
                source->Gravity().estimate.up_in_input.z()}},
              {"tilt_deg", source->Gravity().estimate.tilt_deg},
              {"estimated_from_frames", source->Gravity().estimate.frames},
              {"how", source->Gravity().how}}},
            {"first_frame",
             {{"index", first.index.value()},
              {"T_camera_to_world", PoseJson(first.T_camera_to_world)}}},
            {"last_frame",
             {{"index", last.index.value()},
              {"T_camera_to_world", PoseJson(last.T_camera_to_world)}}},
        };
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::cout << fmt::format("path:              {}\n", info.path)
              << fmt::format("format:            {}\n", io::FormatName(info.format))
              << fmt::format("frames:            {} (of {} in the sequence)\n", source->Size(),
                             info.raw_frame_count)
              << fmt::format("colour size:       {}x{}\n", info.color_width, info.color_height)
              << fmt::format("depth size:        {}x{}\n", info.depth_width, info.depth_height)
              << fmt::format("depth intrinsics:  {}\n", IntrinsicsText(info.depth_intrinsics))
              << fmt::format("colour intrinsics: {}\n", IntrinsicsText(info.color_intrinsics))
              << fmt::format("depth scale:       {:g} units per metre\n", info.depth_scale)
              << fmt::format("gravity:           {}\n", source->Gravity().how)
              << fmt::format("first pose (frame {}), T_camera_to_world:\n", first.index.value())
              << PoseText(first.T_camera_to_world)
              << fmt::format("last pose (frame {}), T_camera_to_world:\n", last.index.value())
              << PoseText(last.T_camera_to_world);
    return 0;
}

}  // namespace

void RegisterInfoCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* cmd = app.add_subcommand(
        "info",
        "Detect a sequence's format and print frames, sizes, intrinsics, depth scale "
        "and the first and last pose");
    cmd->add_option("PATH", args->path, "sequence folder or .sens file")->required();
    cmd->add_flag("--json", args->json, "print JSON instead of text");
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunInfo(*args); }; });
}

}  // namespace sgf::app
