#include "engine/synth/dataset_writer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/render/orbit_camera.h"
#include "engine/synth/generate.h"
#include "engine/synth/gt_files.h"
#include "engine/synth/jpeg_encoder.h"
#include "engine/synth/path_planner.h"
#include "engine/synth/random.h"

namespace sgf::synth {
namespace {

namespace fs = std::filesystem;

// Where the ceiling would be: a light neutral grey, with no depth and no id.
constexpr Rgb8 kBackground = {182, 180, 176};

void MakeDirs(const fs::path& path) {
    std::error_code ec;
    fs::create_directories(path, ec);
    if (ec) throw OutputError(path.string(), "cannot create folder: " + ec.message());
}

std::string MatrixText(const Eigen::Matrix4d& m) {
    std::string text;
    char buf[64];
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            std::snprintf(buf, sizeof(buf), c ? " %.9f" : "%.9f", m(r, c) == 0.0 ? 0.0 : m(r, c));
            text += buf;
        }
        text += "\n";
    }
    return text;
}

Eigen::Matrix4d IntrinsicMatrix(const CameraIntrinsics& k) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = k.K();
    return m;
}

Image<std::uint16_t> InstanceImage(const IdImage& ids) {
    Image<std::uint16_t> out(ids.width(), ids.height());
    for (std::size_t i = 0; i < ids.size(); ++i) {
        out.data()[i] = static_cast<std::uint16_t>(std::min<std::uint32_t>(ids.data()[i], 65535));
    }
    return out;
}

fs::path FramePath(const fs::path& dir, int frame, const char* ext) {
    return dir / (std::to_string(frame) + ext);
}

render::RenderView FrameView(const CameraIntrinsics& k, const Pose& pose) {
    render::RenderView view;
    view.intrinsics = k;
    view.T_camera_to_world = pose;
    view.near_m = 0.05f;
    view.far_m = 50.0f;
    return view;
}

struct WalkScore {
    int poor = 0;       // objects below kPoorCoverage
    int at_risk = 0;    // objects below CaptureParams::walk_score_coverage
    double mean = 0.0;  // mean object coverage
    bool BetterThan(const WalkScore& o) const {
        if (poor != o.poor) return poor < o.poor;
        if (at_risk != o.at_risk) return at_risk < o.at_risk;
        return mean > o.mean;
    }
};

// Coverage of `poses` from every `stride`-th frame, counted on a copy of `coverage`, which
// `scored` (when given) receives. Objects below `at_risk_below` (at least kPoorCoverage) are
// at risk: the scored frames, fewer and smaller, may see them better than the written ones.
WalkScore ScoreWalk(const std::vector<Pose>& poses, int stride, const CameraIntrinsics& k,
                    const render::Mesh& mesh, render::Renderer& renderer, CoverageCounter coverage,
                    float range, double at_risk_below, std::optional<CoverageCounter>* scored) {
    for (std::size_t f = 0; f < poses.size(); f += static_cast<std::size_t>(stride)) {
        renderer.BeginFrame(FrameView(k, poses[f]), kBackground);
        renderer.Draw(mesh, {.shaded = false});
        coverage.AddFrame(k, poses[f], renderer.ReadDepth(), renderer.ReadIds(), range);
    }
    const std::vector<ObjectCoverage> report = coverage.Report();
    WalkScore score;
    score.mean = MeanCoverage(report);
    for (const ObjectCoverage& c : report) {
        score.poor += c.Fraction() < kPoorCoverage ? 1 : 0;
        score.at_risk += c.Fraction() < at_risk_below ? 1 : 0;
    }
    if (scored != nullptr) scored->emplace(std::move(coverage));
    return score;
}

// What a focused walk looks at: the objects of `focus_ids` (Scene::objects indices: those
// some best walk so far left below `at_risk_below`; this call adds those `scored` leaves below),
// least covered by `scored` first, at most kMaxFocusObjects, with the samples `scored` has not
// observed; `ids` gets their ids. For each, the walk passes the place, among FocusPlaces' best
// few, whose view of the object's targets (rendered with `k` from the walk's mid height) shows
// most of them.
WalkFocus FocusOnPoorObjects(const Scene& scene, const TrajectoryParams& trajectory,
                             const CoverageCounter& scored, const CameraIntrinsics& k,
                             const render::Mesh& mesh, render::Renderer& renderer, float range,
                             double at_risk_below, std::vector<std::size_t>* focus_ids,
                             std::vector<std::uint32_t>* ids) {
    constexpr int kPlacesTried = 16;
    const std::vector<ObjectCoverage> report = scored.Report();
    for (std::size_t i = 0; i < report.size(); ++i) {
        if (report[i].Fraction() < at_risk_below &&
            std::find(focus_ids->begin(), focus_ids->end(), i) == focus_ids->end()) {
            focus_ids->push_back(i);
        }
    }
    std::vector<std::size_t> poor = *focus_ids;
    std::stable_sort(poor.begin(), poor.end(), [&](std::size_t a, std::size_t b) {
        return report[a].Fraction() < report[b].Fraction();
    });
    if (poor.size() > static_cast<std::size_t>(kMaxFocusObjects)) poor.resize(kMaxFocusObjects);
    const double eye_height = 0.5 * (trajectory.min_height_m + trajectory.max_height_m);
    // Places a walk can pass: the passages' margin (PlanWalk), the clearance plus three
    // standard deviations of the shake.
    const float clearance = trajectory.clearance_m + 3.0f * trajectory.shake_translation_m;
    WalkFocus focus;
    ids->clear();
    for (std::size_t i : poor) {
        std::vector<SurfaceSample> targets = scored.Unobserved(static_cast<std::uint32_t>(i));
        if (targets.empty()) continue;
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (const SurfaceSample& t : targets) centre += t.position.cast<double>();
        centre /= static_cast<double>(targets.size());
        int best_gain = 0;
        Eigen::Vector2d best_place = Eigen::Vector2d::Zero();
        for (const Eigen::Vector2d& place :
             FocusPlaces(scene, targets, clearance, eye_height, kPlacesTried)) {
            const Eigen::Vector3d eye(place.x(), place.y(), eye_height);
            const Pose pose = render::LookAt(eye, centre, Eigen::Vector3d::UnitZ());
            renderer.BeginFrame(FrameView(k, pose), kBackground);
            renderer.Draw(mesh, {.shaded = false});
            const int gain =
                scored.CountNewlyObserved(static_cast<std::uint32_t>(i), k, pose,
                                          renderer.ReadDepth(), renderer.ReadIds(), range);
            if (gain > best_gain) {
                best_gain = gain;
                best_place = place;
            }
        }
        if (best_gain > 0) focus.places.push_back(best_place);
        focus.targets.push_back(std::move(targets));
        ids->push_back(scene.objects[i].id);
    }
    return focus;
}

// The frame loop: render, measure, write. Plans the walk (CaptureParams::walk_candidates) and
// sets the result's poses, chosen_walk, coverage, reach_seconds (the reachable-view pass) and
// choice_seconds (scoring the walks).
void WriteFrames(const Scene& scene, const CaptureParams& params, const SceneIdentity& identity,
                 const fs::path& root, render::Mesh mesh, render::Renderer& renderer,
                 const FrameProgress& progress, SceneWriteResult* result) {
    const CameraIntrinsics k = KinectIntrinsics(params.width, params.height);
    KinectSensor sensor(params.sensor, k, Rng(identity.scene_seed).Fork(12).NextU64());
    CoverageParams coverage_params = params.coverage;
    coverage_params.min_camera_height_m = params.trajectory.min_height_m;
    coverage_params.max_camera_height_m = params.trajectory.max_height_m;
    CoverageCounter coverage(scene, coverage_params, Rng(identity.scene_seed).Fork(13).NextU64());
    const float coverage_range =
        params.sensor.clean ? std::numeric_limits<float>::infinity() : params.sensor.max_range_m;
    mesh.normals.clear();  // lighting is baked; the renderer draws unshaded
    const auto reach_start = std::chrono::steady_clock::now();
    coverage.MarkReachable(renderer, mesh, coverage_range);
    result->reach_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - reach_start).count();

    const Rng walk_rng = Rng(identity.scene_seed).Fork(11);
    std::vector<Pose>& poses = result->poses;
    std::uint64_t best_seed = Rng(walk_rng).NextU64();
    poses = GenerateTrajectory(scene, params.trajectory, best_seed);
    result->chosen_picker_occlusion = params.trajectory.picker_occlusion;
    const auto choice_start = std::chrono::steady_clock::now();
    if (params.walk_candidates > 1) {
        const int stride = WalkScoreStride(params);
        const int score_w = WalkScoreWidth(params);
        const CameraIntrinsics score_k = KinectIntrinsics(
            score_w, std::max(1, static_cast<int>(std::lround(static_cast<double>(params.height) *
                                                              score_w / params.width))));
        std::optional<CoverageCounter> best_scored;
        const double at_risk_below = std::max(kPoorCoverage, params.walk_score_coverage);
        WalkScore best = ScoreWalk(poses, stride, score_k, mesh, renderer, coverage, coverage_range,
                                   at_risk_below, &best_scored);
        auto consider = [&](std::vector<Pose> candidate, int index, std::uint64_t seed,
                            bool occlusion, const std::vector<std::uint32_t>& focus_ids) {
            std::optional<CoverageCounter> scored;
            const WalkScore score = ScoreWalk(candidate, stride, score_k, mesh, renderer, coverage,
                                              coverage_range, at_risk_below, &scored);
            if (!score.BetterThan(best)) return;
            best = score;
            best_scored.reset();
            best_scored.emplace(std::move(*scored));
            best_seed = seed;
            poses = std::move(candidate);
            result->chosen_walk = index;
            result->chosen_picker_occlusion = occlusion;
            result->chosen_focus = focus_ids;
        };
        for (int c = 1; c < params.walk_candidates; ++c) {
            // Every other candidate looks with a picker that knows what furniture hides:
            // better for some rooms, worse for others (docs/DATASET.md, "Choice of walk").
            TrajectoryParams variant = params.trajectory;
            variant.picker_occlusion = WalkUsesOcclusionPicker(params, c);
            const std::uint64_t seed = Rng(walk_rng.Fork(static_cast<std::uint64_t>(c))).NextU64();
            consider(GenerateTrajectory(scene, variant, seed), c, seed, variant.picker_occlusion,
                     {});
        }
        // Then walks focused on what the best one so far leaves below walk_score_coverage, and
        // on what the best ones before it left below, so that a focused walk keeps them.
        std::vector<std::size_t> focus_ids;
        for (int f = 0; f < params.walk_focus_candidates && best.at_risk > 0; ++f) {
            std::vector<std::uint32_t> ids;
            const WalkFocus focus =
                FocusOnPoorObjects(scene, params.trajectory, *best_scored, score_k, mesh, renderer,
                                   coverage_range, at_risk_below, &focus_ids, &ids);
            TrajectoryParams variant = params.trajectory;
            variant.picker_occlusion = result->chosen_picker_occlusion != (f % 2 == 1);
            ++result->focus_walks;
            consider(GenerateTrajectory(scene, variant, best_seed, &focus),
                     params.walk_candidates + f, best_seed, variant.picker_occlusion, ids);
        }
    }
    result->choice_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - choice_start).count();
    // Glass drawn alone, to find where it is the nearest surface (SensorParams::glass_no_depth).
    // Coverage counts what the camera looked at, glass included, as it does for other dropouts.
    render::Mesh glass;
    if (params.sensor.glass_no_depth && !params.sensor.clean) glass = scene.PartsMesh("glass");
    const int frames = static_cast<int>(poses.size());
    for (int f = 0; f < frames; ++f) {
        renderer.BeginFrame(FrameView(k, poses[f]), kBackground);
        renderer.Draw(mesh, {.shaded = false});
        DepthImage depth = renderer.ReadDepth();
        const IdImage ids = renderer.ReadIds();
        const ColorImage color = sensor.MeasureColor(renderer.ReadColor());
        coverage.AddFrame(k, poses[f], depth, ids, coverage_range);
        if (!glass.indices.empty()) {
            renderer.BeginFrame(FrameView(k, poses[f]), kBackground);
            renderer.Draw(glass, {.shaded = false});
            RemoveGlassDepth(renderer.ReadDepth(), &depth);
        }
        io::WriteFileAtomic(FramePath(root / "color", f, ".jpg").string(),
                            EncodeJpeg(color, params.jpeg_quality));
        io::WritePng16(FramePath(root / "depth", f, ".png").string(), sensor.MeasureDepth(depth));
        io::WritePng16(FramePath(root / "gt" / "instance", f, ".png").string(), InstanceImage(ids));
        io::WriteFileAtomic(FramePath(root / "pose", f, ".txt").string(),
                            MatrixText(poses[f].matrix()));
        sensor.Advance(1.0 / params.trajectory.fps);
        if (progress) progress(f + 1, frames);
    }
    result->coverage = coverage.Report();
}

}  // namespace

int WalkScoreWidth(const CaptureParams& params) {
    return params.walk_score_width > 0 ? std::min(params.walk_score_width, params.width)
                                       : params.width;
}

CameraIntrinsics KinectIntrinsics(int width, int height) {
    SGF_ASSERT(width > 0 && height > 0);
    const double f = 525.0 * width / 640.0;
    return {width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
}

std::uint64_t SceneSeed(std::uint64_t dataset_seed, int index) {
    return Rng(dataset_seed).Fork(static_cast<std::uint64_t>(index) + 1).NextU64();
}

const char* RoomOrderName(RoomOrder order) {
    return order == RoomOrder::kBalanced ? "balanced" : "seed";
}

RoomType BalancedRoomType(std::uint64_t dataset_seed, int index) {
    SGF_ASSERT(index >= 0);
    constexpr int kBlock = static_cast<int>(kRoomCycle.size());
    const int first = index - index % kBlock;
    std::array<int, kNumRoomTypes> left{};  // places left in the block, per type
    for (RoomType t : kRoomCycle) ++left[static_cast<std::size_t>(t)];
    // Salted apart from SceneSeed's forks (index + 1), which never reach 2^63.
    Rng draw = Rng(dataset_seed).Fork((std::uint64_t{1} << 63) + static_cast<std::uint64_t>(first));
    for (int k = first;; ++k) {
        RoomType type = RoomTypeForSeed(SceneSeed(dataset_seed, k));
        if (left[static_cast<std::size_t>(type)] == 0) {
            int pick = draw.UniformInt(0, kBlock - 1 - (k - first));
            for (int t = 0; t < kNumRoomTypes; ++t) {
                pick -= left[static_cast<std::size_t>(t)];
                if (pick < 0) {
                    type = static_cast<RoomType>(t);
                    break;
                }
            }
        }
        if (k == index) return type;
        --left[static_cast<std::size_t>(type)];
    }
}

SceneParams DatasetSceneParams(const CaptureParams& params, const SceneIdentity& identity) {
    SceneParams scene = params.scene;
    if (scene.room_type < 0 && params.room_order == RoomOrder::kBalanced) {
        scene.room_type = static_cast<int>(BalancedRoomType(identity.dataset_seed, identity.index));
    }
    return scene;
}

std::string SceneFolderName(int index) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "scene_%04d", index);
    return buf;
}

bool IsFinishedScene(const std::string& folder) {
    std::error_code ec;
    return fs::is_regular_file(fs::path(folder) / "scene.json", ec);
}

SceneWriteResult WriteSceneFolder(const Scene& scene, const CaptureParams& params,
                                  const SceneIdentity& identity, const std::string& folder,
                                  render::Renderer* renderer, const FrameProgress& progress) {
    const int frames = params.trajectory.frames;
    SGF_ASSERT_MSG(frames == 0 || renderer, "frames need a renderer");
    const fs::path final_path(folder);
    const fs::path parent = final_path.has_parent_path() ? final_path.parent_path() : ".";
    std::string tmp_name = ".";  // appended piecewise: GCC 12 flags "." + s (-Wrestrict)
    tmp_name += final_path.filename().string();
    tmp_name += ".partial";
    const fs::path tmp = parent / tmp_name;
    std::error_code ec;
    fs::remove_all(tmp, ec);
    if (ec) throw OutputError(tmp.string(), "cannot remove stale folder: " + ec.message());
    MakeDirs(tmp / "gt");
    if (frames > 0) {
        for (const char* sub : {"color", "depth", "pose", "intrinsic", "gt/instance"}) {
            MakeDirs(tmp / sub);
        }
    }

    const CameraIntrinsics k = KinectIntrinsics(params.width, params.height);
    if (frames > 0) {
        const std::string K = MatrixText(IntrinsicMatrix(k));
        io::WriteFileAtomic((tmp / "intrinsic" / "intrinsic_depth.txt").string(), K);
        io::WriteFileAtomic((tmp / "intrinsic" / "intrinsic_color.txt").string(), K);
    }
    render::Mesh lit = BakeLighting(scene, params.lighting);
    io::WriteFileAtomic((tmp / "gt" / "mesh.ply").string(), EncodeLabelledPly(scene, lit));
    io::WriteFileAtomic((tmp / "gt" / "objects.json").string(), ObjectsJson(scene, identity.scan));
    io::WriteFileAtomic((tmp / "gt" / "relationships.json").string(),
                        RelationshipsJson(scene, identity.scan));

    SceneWriteResult result;
    if (frames > 0) {
        const auto start = std::chrono::steady_clock::now();
        WriteFrames(scene, params, identity, tmp, std::move(lit), *renderer, progress, &result);
        result.walk_length_m = WalkLength(result.poses);
        result.frames = static_cast<int>(result.poses.size());
        result.frame_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
            result.reach_seconds - result.choice_seconds;
    }
    io::WriteFileAtomic((tmp / "scene.json").string(),
                        SceneJson(scene, params, identity, k, result));
    fs::rename(tmp, final_path, ec);
    if (ec) throw OutputError(final_path.string(), "cannot rename finished scene: " + ec.message());
    return result;
}

}  // namespace sgf::synth
