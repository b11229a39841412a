// `sgfusion snapshot PATH --out PNG`: the viewer's picture, rendered offscreen through OSMesa.
// Map modes (rgb, segment, semantic, instance, panoptic, confidence, entropy, updated) run the
// pipeline to a frame and draw it with the viewer's own 3D view code (ui::DrawSceneView), or
// with --ui the whole viewer window (ImGui on a null platform); `points` back-projects the first
// frames naively. `--every K --out DIR` writes every K-th frame into DIR. PATH may also be a
// result folder of `sgfusion run`: its saved last state is drawn, without running anything.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/command.h"
#include "engine/core/error.h"
#include "engine/core/point_cloud.h"
#include "engine/export/result_scene.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/pipeline/scene_snapshot.h"
#include "engine/render/orbit_camera.h"
#include "engine/render/renderer.h"
#include "ui/engine_worker.h"
#include "ui/scene_view.h"
#include "ui/viewer.h"

namespace sgf::app {
namespace {

namespace fs = std::filesystem;

struct SnapshotArgs {
    std::string path;
    std::string out;
    io::SourceOptions source;
    PipelineOptions pipeline;
    int frames = 10;     // points: frames fused
    int frame_step = 1;  // points: take every n-th of the selected frames
    int pixel_step = 2;  // points: back-project every n-th pixel
    int width = 960;
    int height = 720;
    std::string size;  // WxH, overrides width and height
    std::string view = "camera";
    std::string mode = "points";
    std::string model;     // the model (default: the shipped one)
    long long frame = -1;  // map modes: process up to this frame number (-1: all)
    int every = 0;         // batch: every K-th frame into the folder --out
    bool ui = false;       // the whole viewer window
    bool no_overlays = false;
    std::string select;  // segment to highlight: an id or "largest"
    double pullback_m = 0.6;
    double hfov_deg = 80.0;
    bool back_faces = false;  // orbit view: draw surfels facing away too
    bool mode_given = false;  // --mode on the command line (a result folder has its own default)
    bool view_given = false;  // --view on the command line
};

using SnapshotSink = std::function<void(const pipeline::SceneSnapshot&)>;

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

// The online pipeline (`run --sync`: the network inline, fused predictions) after the frames up
// to `args.frame` (all without it), as a snapshot: what the viewer shows at rest on that frame.
std::shared_ptr<pipeline::SceneSnapshot> MapSnapshot(io::FrameSource& source,
                                                     const SnapshotArgs& args,
                                                     const gnn::Model* model,
                                                     const SnapshotSink& sink = nullptr) {
    pipeline::OnlineParams online;
    online.sync = true;
    online.history = true;
    pipeline::PipelineRunner runner(MakePipelineParams(args.pipeline), model, online);
    const pipeline::Pipeline& pipe = runner.pipeline();
    pipeline::SnapshotContext ctx;
    ctx.total_frames = source.Size();
    std::optional<RgbdFrame> last;
    pipeline::StageTimings timings;
    const auto snapshot = [&] {
        ctx.frame = static_cast<int>(ctx.trajectory.size()) - 1;
        ctx.last_frame = last ? &*last : nullptr;
        ctx.timings = timings;
        std::optional<pipeline::GraphPredictions> p;
        if (model != nullptr && ctx.frame >= 0) {
            p = runner.Predictions();
            if (!runner.updates().empty()) {
                ctx.gnn_ms = runner.updates().back().stats.total_ms;
                ctx.predicted_frame = runner.updates().back().merged_at - 1;
            }
        }
        auto snap = pipeline::MakeSceneSnapshot(pipe, p ? &*p : nullptr, ctx);
        if (args.ui && !snap->model_id.empty()) ui::AddGraphLayout(*snap);
        return snap;
    };
    bool to_the_end = true;
    for (std::size_t i = 0; i < source.Size(); ++i) {
        RgbdFrame frame = source.Read(i);
        if (args.frame >= 0 && frame.index.value() > args.frame) {
            to_the_end = false;
            break;
        }
        timings = runner.Step(frame).timings;
        ctx.trajectory.push_back(frame.T_camera_to_world);
        last = std::move(frame);
        if (sink && i % static_cast<std::size_t>(args.every) == 0) sink(*snapshot());
    }
    // The whole sequence: the map as `run` ends it (its last fragments dropped).
    if (to_the_end) runner.FinishSequence();
    return snapshot();
}

int RunPoints(const SnapshotArgs& args, io::FrameSource& source) {
    OrientedPointCloud cloud;
    Pose first_pose = Pose::Identity();
    int used = 0;
    for (std::size_t i = 0; i < source.Size() && used < args.frames;
         i += static_cast<std::size_t>(args.frame_step)) {
        const RgbdFrame frame = source.Read(i);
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
    std::cout << fmt::format("wrote {} ({}x{}, {} surfels from {} frames)\n", args.out, args.width,
                             args.height, cloud.size(), used);
    return 0;
}

/// Draws one snapshot as the viewer would and returns the picture.
class SnapshotPainter {
public:
    explicit SnapshotPainter(const SnapshotArgs& args) : args_(args) {
        if (!args.ui) {
            std::string error;
            context_ = render::CreateOsMesaContext({}, &error);
            if (!context_) throw std::runtime_error(error);
            renderer_ = std::make_unique<render::Renderer>(*context_);
        }
    }

    ColorImage Paint(const pipeline::SceneSnapshot& snap) {
        ui::ViewerState state;
        state.view.mode = *ui::ParseColorMode(args_.mode);
        state.view.show_graph = state.view.show_camera = !args_.no_overlays;
        // From the orbit, outside the room, the near walls would hide it.
        state.view.cull_back_faces = args_.view == "orbit" && !args_.back_faces;
        if (args_.select == "largest") {
            state.view.selected = snap.LargestSegment();
        } else if (!args_.select.empty()) {
            state.view.selected = SegmentId(std::stoll(args_.select));
            if (snap.Segment(state.view.selected) == nullptr) {
                throw UsageError("--select: no segment " + args_.select + " at this frame");
            }
        }
        if (args_.ui) return ui::RenderUiPicture(snap, state, args_.width, args_.height);
        render::RenderView view;
        if (args_.view == "camera") {
            OrientedPointCloud none;
            const Pose first = snap.trajectory.empty() ? Pose::Identity() : snap.trajectory.front();
            view = MakeView(args_, first, none);
        } else {
            // The viewer's first view, framed on the whole map as drawn.
            const double vfov = 2.0 * std::atan(std::tan(0.5 * args_.hfov_deg * M_PI / 180.0) *
                                                args_.height / args_.width);
            render::OrbitCamera orbit = ui::DefaultOrbit(snap, vfov);
            orbit.Fit(snap.surfels.positions, static_cast<double>(args_.width) / args_.height);
            view = orbit.View(args_.width, args_.height);
        }
        ui::DrawSceneView(*renderer_, view, snap, state.view);
        return renderer_->ReadColor();
    }

private:
    const SnapshotArgs& args_;
    std::unique_ptr<render::GlContext> context_;
    std::unique_ptr<render::Renderer> renderer_;
};

/// A result folder of `sgfusion run` (graph.json and segments.ply), not a sequence.
bool IsResultDir(const std::string& path) {
    std::error_code ec;
    return fs::is_directory(path, ec) && fs::is_regular_file(fs::path(path) / "graph.json", ec) &&
           fs::is_regular_file(fs::path(path) / "segments.ply", ec);
}

/// The predictions a result folder saved, in the pipeline's form (null when it has none, or
/// `drop` asks for none). Its labels must be the built-in ones, which the viewer's colours use.
std::optional<pipeline::GraphPredictions> SavedPredictions(const exporter::ResultScene& r,
                                                           const std::string& graph_file,
                                                           bool drop) {
    if (drop || !r.HasPredictions()) return std::nullopt;
    const bool same_labels = std::equal(r.class_names.begin(), r.class_names.end(),
                                        io::kClassNames.begin(), io::kClassNames.end()) &&
                             std::equal(r.predicate_names.begin(), r.predicate_names.end(),
                                        io::kPredicateNames.begin(), io::kPredicateNames.end());
    if (!same_labels) {
        throw InputError(graph_file, std::nullopt,
                         "labels differ from the built-in label set, which the viewer draws");
    }
    pipeline::GraphPredictions p;
    p.model_id = r.model;
    p.predicate_threshold = r.predicate_threshold;
    for (const exporter::SegmentRecord& seg : r.segments) {
        const SegmentId id(seg.id);
        if (seg.label_source == "completion" && seg.class_id >= 0) {
            p.completed[id] = {seg.class_id, SegmentId(seg.instance), SegmentId(seg.completed_from),
                               seg.completed_share};
            continue;
        }
        if (seg.class_probs.empty()) continue;
        std::copy(seg.class_probs.begin(), seg.class_probs.end(), p.node_probs[id].begin());
        p.node_weight[id] = seg.fusion_weight;
        p.instance[id] = SegmentId(seg.instance);
    }
    for (const exporter::EdgeRecord& e : r.edges) {
        if (e.predicate_probs.empty()) continue;
        const std::pair key{SegmentId(e.from), SegmentId(e.to)};
        std::copy(e.predicate_probs.begin(), e.predicate_probs.end(), p.edge_probs[key].begin());
        p.edge_weight[key] = e.fusion_weight;
    }
    return p;
}

/// The saved last state of a result folder as a snapshot.
std::shared_ptr<pipeline::SceneSnapshot> SavedSnapshot(const SnapshotArgs& args) {
    const exporter::ResultScene r = exporter::ReadResultDir(args.path);
    pipeline::SavedScene saved;
    saved.frames = r.frames;
    for (const Eigen::Matrix4d& m : r.trajectory) saved.trajectory.emplace_back(m);
    saved.surfels.positions = r.surfels.positions_m;
    saved.surfels.normals = r.surfels.normals;
    saved.surfels.colors = r.surfels.colors;
    saved.surfels.radii_m = r.surfels.radii_m;
    saved.surfels.segments.reserve(r.surfels.size());
    for (int label : r.surfels.labels) saved.surfels.segments.emplace_back(label);
    for (const exporter::SegmentRecord& seg : r.segments) {
        graph::SegmentProperties p;
        p.id = SegmentId(seg.id);
        p.surfel_count = seg.surfels;
        p.centroid_m = seg.centroid_m;
        p.std_m = seg.std_m;
        p.bbox = {seg.bbox_min_m, seg.bbox_max_m};
        p.max_length_m = p.bbox.Size().maxCoeff();
        p.volume_m3 = p.bbox.Size().prod();
        saved.nodes.push_back(p);
    }
    for (const exporter::EdgeRecord& e : r.edges) {
        saved.edges.emplace_back(SegmentId(e.from), SegmentId(e.to));
    }
    const auto predictions =
        SavedPredictions(r, (fs::path(args.path) / "graph.json").string(), args.pipeline.no_gnn);
    auto snap =
        pipeline::MakeSceneSnapshot(std::move(saved), predictions ? &*predictions : nullptr);
    if (args.ui && !snap->model_id.empty()) ui::AddGraphLayout(*snap);
    return snap;
}

/// `snapshot RESULT_DIR`: draws what the run saved. Without --mode, semantic when the run has
/// predictions, else segment; without --view, the orbit view.
int RunSavedSnapshot(SnapshotArgs args, std::chrono::steady_clock::time_point start) {
    if (args.every > 0 || args.frame >= 0) {
        throw UsageError("--every and --frame need a sequence, not a result folder");
    }
    if (args.mode_given && (args.mode == "points" || args.mode == "updated")) {
        throw UsageError("--mode " + args.mode +
                         " needs a sequence; a result folder keeps the map, not the frames");
    }
    const auto snap = SavedSnapshot(args);
    if (!args.mode_given) args.mode = snap->model_id.empty() ? "segment" : "semantic";
    if (snap->trajectory.empty() && args.view_given && args.view == "camera") {
        throw UsageError("--view camera needs the run's trajectory, which " + args.path +
                         "/graph.json does not have; use --view orbit");
    }
    if (!args.view_given) args.view = "orbit";
    SnapshotPainter painter(args);
    io::WritePng(args.out, painter.Paint(*snap));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << fmt::format(
        "wrote {} (1 picture, {}x{}, {} mode, {} surfels, {} segments saved after {} frames, "
        "{:.1f} s)\n",
        args.out, args.width, args.height, args.mode, snap->surfels.size(), snap->segments.size(),
        snap->frames_processed, seconds);
    return 0;
}

int RunSnapshot(SnapshotArgs args) {
    const auto start = std::chrono::steady_clock::now();
    if (!args.size.empty()) {
        char x = 0;
        std::istringstream in(args.size);
        if (!(in >> args.width >> x >> args.height) || x != 'x' || args.width < 16 ||
            args.height < 16 || args.width > 8192 || args.height > 8192) {
            throw UsageError("--size must be WxH (16..8192 each), not '" + args.size + "'");
        }
    }
    if (IsResultDir(args.path)) return RunSavedSnapshot(std::move(args), start);
    if (args.mode == "points" && (args.ui || args.every > 0 || !args.select.empty())) {
        throw UsageError("--ui, --every and --select need a map mode (--mode rgb, segment, ...)");
    }
    auto source = io::OpenFrameSource(args.path, args.source);
    if (args.mode == "points") return RunPoints(args, *source);
    // A picture of the map shows all of it, as the viewer first does; a batch keeps one view
    // for all its pictures (the orbit is framed on each picture's map).
    if (!args.view_given && args.every == 0) args.view = "orbit";

    std::optional<gnn::Model> model;
    if (!args.pipeline.no_gnn) model.emplace(LoadInferenceModel(args.model));
    SnapshotPainter painter(args);
    int written = 0;
    std::shared_ptr<pipeline::SceneSnapshot> snap;
    if (args.every > 0) {
        pipeline::PrepareOutputDir(args.out);
        snap = MapSnapshot(
            *source, args, model ? &*model : nullptr, [&](const pipeline::SceneSnapshot& s) {
                io::WritePng(
                    (fs::path(args.out) / fmt::format("frame_{:06d}.png", s.frame_index)).string(),
                    painter.Paint(s));
                ++written;
            });
    } else {
        snap = MapSnapshot(*source, args, model ? &*model : nullptr);
        if (snap->frame < 0) throw InputError(args.path, std::nullopt, "no frames up to --frame");
        io::WritePng(args.out, painter.Paint(*snap));
        written = 1;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << fmt::format(
        "wrote {} ({} picture{}, {}x{}, {} surfels, {} segments after {} frames, "
        "{:.1f} s)\n",
        args.out, written, written == 1 ? "" : "s", args.width, args.height, snap->surfels.size(),
        snap->segments.size(), snap->frame + 1, seconds);
    return 0;
}

}  // namespace

void RegisterSnapshotCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<SnapshotArgs>();
    CLI::App* cmd = app.add_subcommand(
        "snapshot", "Render the viewer's picture of a sequence offscreen (OSMesa) to a PNG");
    cmd->add_option("PATH", args->path,
                    "sequence folder or .sens file, or a result folder of `sgfusion run` (its "
                    "saved map is drawn; default mode semantic, or segment without predictions)")
        ->required();
    cmd->add_option("--out", args->out, "output PNG file (with --every: a folder)")->required();
    cmd->add_option("--mode", args->mode,
                    "points (first frames back-projected, the default) or a viewer colour mode: "
                    "rgb, segment, semantic, instance, panoptic, confidence, entropy, updated")
        ->check(CLI::IsMember({"points", "rgb", "segment", "segments", "semantic", "instance",
                               "panoptic", "confidence", "entropy", "updated"}));
    cmd->add_option("--frame", args->frame, "map modes: stop after this frame number (-1: all)");
    cmd->add_flag("--ui", args->ui, "the whole viewer window, panels included");
    cmd->add_option("--size", args->size, "image size WxH (instead of --width and --height)");
    cmd->add_option("--every", args->every, "batch: every K-th frame into the folder --out")
        ->check(PositiveCheck());
    cmd->add_option("--select", args->select, "map modes: highlight segment ID (or 'largest')");
    cmd->add_flag("--no-overlays", args->no_overlays, "map modes: no graph, frustum, trajectory");
    CLI::Option* no_gnn = AddPipelineOptions(*cmd, args->pipeline, "map modes: no predictions");
    cmd->add_option("--model", args->model, "model (default: the shipped one)")->excludes(no_gnn);
    cmd->add_option("--frames", args->frames, "points: number of frames fused")
        ->check(PositiveCheck());
    cmd->add_option("--frame-step", args->frame_step, "points: use every n-th selected frame")
        ->check(PositiveCheck());
    cmd->add_option("--pixel-step", args->pixel_step, "points: back-project every n-th pixel")
        ->check(CLI::Range(1, 16));
    cmd->add_option("--width", args->width, "image width, pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--height", args->height, "image height, pixels")->check(CLI::Range(16, 8192));
    cmd->add_option("--view", args->view,
                    "camera (behind the first frame; the default of --mode points and of "
                    "--every) or orbit (the viewer's first view: the whole map, from behind the "
                    "first camera; the default of one picture of the map)")
        ->check(CLI::IsMember({"camera", "orbit"}));
    cmd->add_option("--pullback", args->pullback_m, "camera view: metres behind the first frame");
    cmd->add_flag("--back-faces", args->back_faces,
                  "orbit view: draw surfels facing away from it too (by default they are left "
                  "out, so that walls seen from outside do not hide the room)");
    cmd->add_option("--hfov", args->hfov_deg, "horizontal field of view, degrees")
        ->check(CLI::Range(10.0, 150.0));
    AddSourceOptions(*cmd, args->source);
    cmd->callback([args, &run, cmd] {
        args->mode_given = cmd->count("--mode") > 0;
        args->view_given = cmd->count("--view") > 0;
        run = [args] { return RunSnapshot(*args); };
    });
}

}  // namespace sgf::app
