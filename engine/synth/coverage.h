#pragma once
/// How much of each object's visible surface a trajectory observed. Points are sampled on each
/// object's triangles (area-weighted); samples that no camera can see are left out: those whose
/// normal points into a closed primitive of another part or object, out of the room, or away
/// from every camera height
/// (undersides below the lowest camera, tops above the highest), and (MarkReachable) those that
/// no position a hand-held camera could take sees, unless the trajectory saw them anyway. A
/// sample is observed when it projects into a frame, in range, where the rendered depth matches
/// its depth and the id buffer shows its object.

#include <cstdint>
#include <vector>

#include "engine/core/camera.h"
#include "engine/core/image.h"
#include "engine/render/renderer.h"
#include "engine/synth/scene.h"

namespace sgf::synth {

/// Sampling and matching tolerances.
struct CoverageParams {
    float samples_per_m2 = 300.0f;      ///< surface samples per square metre
    int min_samples = 30;               ///< per object (small objects), count
    int max_samples = 3000;             ///< per object (walls, floor), count
    float contact_offset_m = 0.05f;     ///< probe distance along the normal for contacts, metres
    float depth_tolerance_m = 0.01f;    ///< depth match: |z - rendered| < tol + rel * z, metres
    float depth_tolerance_rel = 0.01f;  ///< fraction of z
    float min_camera_height_m = 1.0f;   ///< camera height range of the trajectory, metres
    float max_camera_height_m = 1.8f;
    /// true: a sample is hidden when its probe point lies in a closed primitive (Solid) of any
    /// object but its own primitive, so faces covered by another part of the same object (a
    /// bed frame's top under the mattress) count as unseeable. false: the coarse rule of
    /// generator version 1, another object's whole box; the view picker keeps it, so
    /// trajectories are those of version 1.
    bool primitive_contacts = true;
    /// Reachable views (generator version 3, CoverageCounter::MarkReachable): camera positions
    /// on a grid over the floor plan, this far apart, metres ...
    float reach_grid_m = 0.6f;
    /// ... at least this far from every wall and outside every object's box grown by it, metres
    float reach_clearance_m = 0.25f;
    /// ... at this many heights from min_camera_height_m to max_camera_height_m, looking along
    /// the four horizontal axes and straight down (90 degree square views of this many pixels).
    int reach_heights = 2;
    int reach_view_px = 160;
};

/// A point on an object's surface that some camera of the trajectory could see.
struct SurfaceSample {
    Eigen::Vector3f position;    ///< world, metres
    Eigen::Vector3f normal;      ///< outward unit normal
    std::uint32_t object_index;  ///< into Scene::objects
};

/// Area-weighted samples of every object's visible surface (see the file comment), and in
/// `per_object` (when given) their count per object.
std::vector<SurfaceSample> SampleVisibleSurface(const Scene& scene, const CoverageParams& params,
                                                std::uint64_t seed,
                                                std::vector<int>* per_object = nullptr);

/// Coverage of one object.
struct ObjectCoverage {
    std::uint32_t id = 0;
    int class_id = 0;
    int samples = 0;   ///< samples on its visible surface
    int observed = 0;  ///< of those, seen in at least one frame
    /// observed / samples, or 1 when the object has no visible surface.
    double Fraction() const { return samples > 0 ? static_cast<double>(observed) / samples : 1.0; }
};

/// Camera positions a hand-held scan of `scene` could take (see CoverageParams::reach_grid_m),
/// world metres, row by row.
std::vector<Eigen::Vector3d> ReachableViewpoints(const Scene& scene, const CoverageParams& params);

/// Accumulates observations frame by frame.
class CoverageCounter {
public:
    CoverageCounter(const Scene& scene, const CoverageParams& params, std::uint64_t seed);
    /// Renders `mesh` (the scene with per-vertex object ids) from every ReachableViewpoints
    /// position in five directions and keeps in the visible surface only the samples one of
    /// those views sees within `max_range_m` (plus, in Report, any the trajectory observes):
    /// a box's back 8 cm from a wall is left out like one flush against it. Returns the number of
    /// views rendered. Call before or after the frames; without it every sample counts.
    int MarkReachable(render::Renderer& renderer, const render::Mesh& mesh, float max_range_m);
    /// Marks the samples seen in one rendered frame: `depth_m` (metres, 0 = nothing) and `ids`
    /// of the view `T_camera_to_world` with `intrinsics`; farther than `max_range_m` is unseen.
    void AddFrame(const CameraIntrinsics& intrinsics, const Pose& T_camera_to_world,
                  const DepthImage& depth_m, const IdImage& ids, float max_range_m);
    /// One entry per scene object, in scene order.
    std::vector<ObjectCoverage> Report() const;
    /// The samples of object `object_index` on its visible surface that no frame has observed
    /// yet (what a walk focused on the object should look at).
    std::vector<SurfaceSample> Unobserved(std::uint32_t object_index) const;
    /// How many samples of object `object_index` that no frame has observed yet one more frame
    /// (as AddFrame takes it) would observe; the counter is left as it is.
    int CountNewlyObserved(std::uint32_t object_index, const CameraIntrinsics& intrinsics,
                           const Pose& T_camera_to_world, const DepthImage& depth_m,
                           const IdImage& ids, float max_range_m) const;

private:
    const Scene& scene_;
    CoverageParams params_;
    std::vector<SurfaceSample> samples_;
    std::vector<char> observed_;       // per sample: seen in a frame of the trajectory
    std::vector<char> reachable_;      // per sample: seen from a reachable view (all 1 without)
    std::vector<std::size_t> unseen_;  // samples not yet observed; shrinks as samples are seen
    std::vector<ObjectCoverage> report_;
};

/// Mean of ObjectCoverage::Fraction over `coverage` (0 when empty).
double MeanCoverage(const std::vector<ObjectCoverage>& coverage);

/// Objects whose coverage fraction is below this are reported as poorly covered (the issue's
/// "most of every object's visible surface"): by `synth` and `synth --stats`.
inline constexpr double kPoorCoverage = 0.5;

}  // namespace sgf::synth
