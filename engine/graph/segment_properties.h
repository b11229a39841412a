#pragma once
/// Geometric properties of one segment of the surfel map (the node features of the scene graph
/// besides its points), and the deterministic point sampler the network reads.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/ids.h"
#include "engine/core/image.h"
#include "engine/recon/surfel_map.h"

namespace sgf::graph {

/// An axis-aligned box, world frame, metres. Empty when min > max on an axis.
struct Box3f {
    Eigen::Vector3f min_m = Eigen::Vector3f::Constant(1.0f);
    Eigen::Vector3f max_m = Eigen::Vector3f::Constant(-1.0f);
    bool Empty() const { return (min_m.array() > max_m.array()).any(); }
    /// Side lengths, metres (zero for an empty box).
    Eigen::Vector3f Size() const {
        if (Empty()) return Eigen::Vector3f::Zero();
        return max_m - min_m;
    }
    friend bool operator==(const Box3f&, const Box3f&) = default;
};

/// Properties of one segment, computed over its stable surfels (the ones exported and sampled).
/// Unstable surfels are provisional: recon removes them silently when they are not confirmed.
struct SegmentProperties {
    SegmentId id;
    int surfel_count = 0;                                  ///< stable surfels
    Eigen::Vector3f centroid_m = Eigen::Vector3f::Zero();  ///< mean position, world, metres
    Eigen::Vector3f std_m = Eigen::Vector3f::Zero();       ///< per-axis population std, metres
    Box3f bbox;                                            ///< axis-aligned, world, metres
    float max_length_m = 0.0f;                             ///< largest bbox side, metres
    float volume_m3 = 0.0f;                                ///< bbox volume, cubic metres
    int last_changed_frame = 0;  ///< frame counter (frames processed) of the last recompute

    /// Equal geometry (ignores last_changed_frame).
    bool SameGeometry(const SegmentProperties& o) const {
        return id == o.id && surfel_count == o.surfel_count && centroid_m == o.centroid_m &&
               std_m == o.std_m && bbox == o.bbox && max_length_m == o.max_length_m &&
               volume_m3 == o.volume_m3;
    }
};

/// Running sums of one segment's surfel positions (double precision).
struct PropertyAccumulator {
    std::int64_t count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
    Eigen::Vector3f min_m = Eigen::Vector3f::Constant(1.0f);
    Eigen::Vector3f max_m = Eigen::Vector3f::Constant(-1.0f);
    /// Adds one position, metres.
    void Add(const Eigen::Vector3f& p);
    /// The properties of the accumulated positions (`id` and `frame` are copied in).
    SegmentProperties Finish(SegmentId id, int frame) const;
};

/// Properties of segment `id` from scratch: one pass over the map, stable surfels only.
SegmentProperties ComputeSegmentProperties(const recon::SurfelMap& map, SegmentId id, int frame);

/// Recomputes the properties of `ids` in one pass over the map; out[k] belongs to ids[k].
/// Segments without stable surfels get surfel_count 0.
std::vector<SegmentProperties> ComputeSegmentProperties(const recon::SurfelMap& map,
                                                        const std::vector<SegmentId>& ids,
                                                        int frame);

/// Points sampled from one segment, for the network.
struct SegmentSample {
    std::vector<Eigen::Vector3f> positions;  ///< world, metres
    std::vector<Eigen::Vector3f> normals;    ///< unit
    std::vector<Rgb8> colors;
};

/// Samples `n` stable surfels of segment `id`: without replacement when it has at least `n`,
/// otherwise every stable surfel once and the rest drawn with replacement. The result depends
/// only on the map, `id`, `n` and `seed` (portable generator, no std distributions). Empty when
/// the segment has no stable surfel.
SegmentSample SampleStableSurfels(const recon::SurfelMap& map, SegmentId id, int n,
                                  std::uint64_t seed);

}  // namespace sgf::graph
