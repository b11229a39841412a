// `sgfusion snapshot PATH --out PNG`: the viewer's picture, rendered offscreen through OSMesa.
// At this stage it shows the first frames back-projected and fused naively (concatenated).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <unordered_map>

#include "app/command.h"
#include "engine/core/point_cloud.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/render/orbit_camera.h"
#include "engine/render/renderer.h"

namespace sgf::app {
namespace {

struct SnapshotArgs {
    std::string path;
    std::string out;
    io::SourceOptions source;
    int frames = 10;     // frames fused
    int frame_step = 1;  // take every n-th of the selected frames
    int pixel_step = 2;  // back-project every n-th pixel
    int width = 960;
    int height = 720;
    std::string view = "camera";
    std::string mode = "points";  // points: naive back-projection; rgb / segments / semantic: map
    std::string model;            // semantic: the model (default: the shipped one)
    long long frame = -1;         // map modes: process up to this frame index (-1: all)
    double pullback_m = 0.6;      // camera view: step back from the first frame's pose
    double hfov_deg = 80.0;
};

render::SurfelCloud ToSurfels(const OrientedPointCloud& cloud) {
    render::SurfelCloud s;
    s.positions = cloud.positions;
    s.normals = cloud.normals;
    s.colors = cloud.colors;
    s.radii_m = cloud.radii_m;
    return s;
}

render::RenderView MakeView(const SnapshotArgs& args, const Pose& first_pose,
                            const OrientedPointCloud& cloud) {
    render::RenderView view;
    if (args.view == "orbit") {
        render::OrbitCamera orbit;
        // Datasets have no common world up; the first camera's -y is up as it was held.
        orbit.up = -(first_pose.linear() * Eigen::Vector3d::UnitY());
        Eigen::Vector3f lo, hi;
        cloud.Bounds(&lo, &hi);
        orbit.vertical_fov_rad = 2.0 * std::atan(std::tan(0.5 * args.hfov_deg * M_PI / 180.0) *
                                                 args.height / args.width);
        orbit.Frame(lo.cast<double>(), hi.cast<double>());
        // Look from the side the first camera saw, raised by 30 degrees.
        const Eigen::Vector3d back = -(first_pose.linear() * Eigen::Vector3d::UnitZ());
        const Eigen::Vector3d u = orbit.up.normalized();
        const Eigen::Vector3d a = u.unitOrthogonal(), b = u.cross(a);
        orbit.yaw_rad = std::atan2(back.dot(b), back.dot(a));
        orbit.pitch_rad = 30.0 * M_PI / 180.0;
        orbit.distance_m *= 0.8;
        return orbit.View(args.width, args.height);
    }
    const double f = 0.5 * args.width / std::tan(0.5 * args.hfov_deg * M_PI / 180.0);
    view.intrinsics = {
        args.width, args.height, f, f, 0.5 * (args.width - 1), 0.5 * (args.height - 1)};
    view.T_camera_to_world = first_pose;
    view.T_camera_to_world.translation() -=
        args.pullback_m * (first_pose.linear() * Eigen::Vector3d::UnitZ());
    view.near_m = 0.05f;
    view.far_m = 50.0f;
    return view;
}

// A well-spread colour per segment id (golden-ratio hues), grey for unlabelled.
Rgb8 SegmentColor(std::int64_t id) {
    if (id <= 0) return {90, 90, 90};
    const double h = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 6.0;
    const double s = 0.55 + 0.35 * std::fmod(static_cast<double>(id) * 0.371, 1.0);
    const double v = 0.95;
    const int sector = static_cast<int>(h);
    const double f = h - sector, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
    auto c = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
    return {c(rgb[sector][0]), c(rgb[sector][1]), c(rgb[sector][2])};
}

// The pipeline's surfel map (stable surfels) after the frames up to `args.frame`.
OrientedPointCloud MapCloud(io::FrameSource& source, const SnapshotArgs& args, Pose* first_pose) {
    pipeline::Pipeline pipe;
    for (std::size_t i = 0; i < source.Size(); ++i) {
        const RgbdFrame frame = source.Read(i);
        if (args.frame >= 0 && frame.index.value() > args.frame) break;
        if (i == 0) *first_pose = frame.T_camera_to_world;
        pipe.Step(frame);
    }
    const recon::SurfelMap& map = pipe.map();
    // semantic: the network's class per predicted segment (one prediction on the final map).
    std::unordered_map<std::int64_t, int> segment_class;
    if (args.mode == "semantic") {
        const pipeline::GraphPredictions p =
            pipeline::PredictGraph(map, pipe.graph(), LoadInferenceModel(args.model));
        for (const auto& [seg, probs] : p.node_probs) {
            segment_class[seg.value()] =
                static_cast<int>(std::max_element(probs.begin(), probs.end()) - probs.begin());
        }
    }
    const auto color_of = [&](std::size_t i) -> Rgb8 {
        const std::int64_t seg = pipe.inseg().ResolveSegment(map.label(i)).value();
        if (args.mode == "segments") return SegmentColor(seg);
        if (args.mode == "semantic") {
            const auto it = segment_class.find(seg);
            return it == segment_class.end() ? Rgb8{110, 110, 110} : io::ClassColor(it->second);
        }
        return map.colors()[i];
    };
    OrientedPointCloud cloud;
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        cloud.positions.push_back(map.positions()[i]);
        cloud.normals.push_back(map.normals()[i]);
        cloud.radii_m.push_back(map.radii_m()[i]);
        cloud.colors.push_back(color_of(i));
    }
    return cloud;
}

int RunSnapshot(const SnapshotArgs& args) {
    const auto start = std::chrono::steady_clock::now();
    if (args.view != "camera" && args.view != "orbit") {
        throw std::invalid_argument("--view must be 'camera' or 'orbit', not '" + args.view + "'");
    }
    auto source = io::OpenFrameSource(args.path, args.source);

    OrientedPointCloud cloud;
    Pose first_pose = Pose::Identity();
    int used = 0;
    if (args.mode != "points") {
        cloud = MapCloud(*source, args, &first_pose);
        used = static_cast<int>(source->Size());
    }
    for (std::size_t i = 0; args.mode == "points" && i < source->Size() && used < args.frames;
         i += static_cast<std::size_t>(args.frame_step)) {
        const RgbdFrame frame = source->Read(i);
        if (used == 0) first_pose = frame.T_camera_to_world;
        cloud.Append(BackprojectFrame(frame, {.pixel_step = args.pixel_step}));
        ++used;
    }
    if (cloud.size() == 0) {
        throw InputError(args.path, std::nullopt, "no valid depth in the first frames");
    }

    std::string error;
    auto context = render::CreateOsMesaContext({}, &error);
    if (!context) throw std::runtime_error(error);
    render::Renderer renderer(*context);
    renderer.BeginFrame(MakeView(args, first_pose, cloud), {24, 26, 32});
    renderer.Draw(ToSurfels(cloud), {.ambient = 0.55f});
    io::WritePng(args.out, renderer.ReadColor());

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << fmt::format("wrote {} ({}x{}, {} surfels from {} frames, {:.1f} s)\n", args.out,
                             args.width, args.height, cloud.size(), used, seconds);
    return 0;
}

}  // namespace

void RegisterSnapshotCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<SnapshotArgs>();
    CLI::App* cmd =
        app.add_subcommand("snapshot",
                           "Render a sequence offscreen (OSMesa) to a PNG: the first frames, "
                           "back-projected as surfels");
    cmd->add_option("PATH", args->path, "sequence folder or .sens file")->required();
    cmd->add_option("--out", args->out, "output PNG file")->required();
    cmd->add_option("--frames", args->frames, "number of frames fused")->check(CLI::PositiveNumber);
    cmd->add_option("--frame-step", args->frame_step, "use every n-th selected frame")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--pixel-step", args->pixel_step, "back-project every n-th pixel")
        ->check(CLI::Range(1, 16));
    cmd->add_option("--width", args->width, "image width, pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--height", args->height, "image height, pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--view", args->view,
                    "camera (behind the first frame) or orbit (framing the cloud)")
        ->check(CLI::IsMember({"camera", "orbit"}));
    cmd->add_option("--mode", args->mode,
                    "points (first frames back-projected), rgb, segments or semantic (the "
                    "pipeline's surfel map; semantic: predicted class colours, grey = not "
                    "predicted)")
        ->check(CLI::IsMember({"points", "rgb", "segments", "semantic"}));
    cmd->add_option("--model", args->model, "semantic mode: model (default: the shipped one)");
    cmd->add_option("--frame", args->frame, "map modes: stop after this frame number (-1: all)");
    cmd->add_option("--pullback", args->pullback_m, "camera view: metres behind the first frame");
    cmd->add_option("--hfov", args->hfov_deg, "horizontal field of view, degrees")
        ->check(CLI::Range(10.0, 150.0));
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run] { run = [args] { return RunSnapshot(*args); }; });
}

}  // namespace sgf::app
