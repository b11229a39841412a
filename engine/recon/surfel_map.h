#pragma once
/// The global surfel map of InSeg: flat arrays (one per attribute) for speed, plus per-segment
/// surfel counts. Other modules read it; only the InSeg stages change it.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/core/ids.h"
#include "engine/core/image.h"

namespace sgf::recon {

/// One surfel, as a value (for adding surfels and for convenient reads).
struct Surfel {
    Eigen::Vector3f position = Eigen::Vector3f::Zero();  ///< world, metres
    Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();   ///< world, unit length
    Rgb8 color;
    float radius_m = 0.0f;          ///< disc radius, metres
    float confidence = 0.0f;        ///< accumulated observation weight
    bool stable = false;            ///< confidence reached FusionParams::stable_confidence
    std::int32_t first_seen = 0;    ///< frame counter (frames processed) when created
    std::int32_t last_seen = 0;     ///< frame counter when last fused
    SegmentId label;                ///< segment, 0 = unknown
    float label_confidence = 0.0f;  ///< frames the label was confirmed, minus contradictions
};

/// Surfels stored as parallel arrays indexed 0..size()-1. Indices are stable within a frame;
/// removal moves the last surfel into the gap, so do not keep indices across frames.
class SurfelMap {
public:
    std::size_t size() const { return positions_.size(); }
    bool empty() const { return positions_.empty(); }

    // Read access to the attribute arrays (all of length size()).
    const std::vector<Eigen::Vector3f>& positions() const { return positions_; }  ///< world, m
    const std::vector<Eigen::Vector3f>& normals() const { return normals_; }      ///< unit
    const std::vector<Rgb8>& colors() const { return colors_; }
    const std::vector<float>& radii_m() const { return radii_m_; }  ///< metres
    const std::vector<float>& confidences() const { return confidences_; }
    const std::vector<std::uint8_t>& stable_flags() const { return stable_; }  ///< 1 = stable
    const std::vector<std::int32_t>& last_seen() const { return last_seen_; }  ///< frame counter
    const std::vector<std::int32_t>& raw_labels() const { return labels_; }    ///< SegmentId values
    const std::vector<float>& label_confidences() const { return label_confidences_; }
    /// Surfel `i` as a value.
    Surfel Get(std::size_t i) const;
    SegmentId label(std::size_t i) const { return SegmentId(labels_[i]); }
    bool stable(std::size_t i) const { return stable_[i] != 0; }

    /// Surfels whose stable flag is set.
    std::size_t StableCount() const { return stable_count_; }
    /// Segments with at least one surfel.
    std::size_t SegmentCount() const { return live_segments_; }
    /// Surfels labelled `id` (0 for unknown or dead ids).
    int SegmentSurfelCount(SegmentId id) const;
    /// Ids of the segments with at least one surfel, ascending.
    std::vector<SegmentId> SegmentIds() const;
    /// Appends the indices of the surfels of segment `id` to `out` (one pass over the map).
    void CollectSegmentSurfels(SegmentId id, std::vector<std::uint32_t>* out) const;
    /// One counting-sort pass: `indices` holds all surfel indices grouped by label, and the
    /// surfels of label L are indices[offsets[L]] .. indices[offsets[L + 1] - 1].
    void GroupBySegment(std::vector<std::uint32_t>* offsets,
                        std::vector<std::uint32_t>* indices) const;
    /// Highest segment id handed out so far (ids are 1..MaxSegmentId, some dead).
    SegmentId MaxSegmentId() const { return SegmentId(next_label_ - 1); }

    /// A spatial block of the map: the surfels added inside one kChunkSizeM cube, and bounds
    /// that hold every position they have had since (fusion moves them a little; the bounds
    /// only grow). Lets per-frame work skip what the camera cannot see.
    struct Chunk {
        Eigen::AlignedBox3f bounds;
        std::uint32_t surfels = 0;  ///< how many surfels it holds now
    };
    static constexpr float kChunkSizeM = 0.5f;
    /// All chunks (some may be empty).
    const std::vector<Chunk>& chunks() const { return chunks_; }
    /// Per surfel, the index of its chunk.
    const std::vector<std::uint32_t>& chunk_of() const { return chunk_of_; }

    // --- Changes (used by the InSeg stages) ---------------------------------------------------
    /// Appends a surfel and returns its index.
    std::uint32_t Add(const Surfel& surfel);
    /// A fresh segment id (no surfels yet).
    SegmentId NewSegment();
    /// Relabels surfel `i`, keeping the segment counts.
    void SetLabel(std::size_t i, SegmentId label, float label_confidence);
    void SetLabelConfidence(std::size_t i, float c) { label_confidences_[i] = c; }
    /// Fuses a measurement into surfel `i`: confidence-weighted position, normal and colour,
    /// minimum radius, confidence += weight (capped), stable once it reaches `stable_confidence`.
    void Fuse(std::size_t i, const Eigen::Vector3f& position, const Eigen::Vector3f& normal,
              Rgb8 color, float radius_m, float weight, std::int32_t frame, float confidence_max,
              float stable_confidence);
    /// Removes unstable surfels not seen for more than `timeout_frames` before `frame`; returns
    /// how many were removed.
    std::size_t RemoveStale(std::int32_t frame, int timeout_frames);
    /// Relabels every surfel with label L to root[L] (merging segments) in one pass.
    void RemapLabels(const std::vector<std::int32_t>& root);
    /// Segments whose surfel count dropped to 0 since the last call (may have grown again).
    std::vector<std::int32_t> TakeEmptied();

private:
    void CountLabel(std::int32_t label, int delta);
    void RemoveAt(std::size_t i);

    std::vector<Eigen::Vector3f> positions_, normals_;
    std::vector<Rgb8> colors_;
    std::vector<float> radii_m_, confidences_, label_confidences_;
    std::vector<std::uint8_t> stable_;
    std::vector<std::int32_t> first_seen_, last_seen_, labels_;
    std::vector<int> segment_sizes_{0};  ///< surfels per label (index 0: unknown)
    std::vector<std::int32_t> emptied_;
    std::vector<Chunk> chunks_;
    std::unordered_map<std::uint64_t, std::uint32_t> chunk_ids_;  ///< cube key -> chunks_ index
    std::vector<std::uint32_t> chunk_of_;                         ///< per surfel: its chunk
    std::size_t stable_count_ = 0;
    std::size_t live_segments_ = 0;
    std::int32_t next_label_ = 1;
};

}  // namespace sgf::recon
