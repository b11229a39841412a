#pragma once
/// Per-stage wall-clock times of one frame, and their statistics over a run.

#include <array>
#include <string>
#include <vector>

namespace sgf::pipeline {

/// Wall-clock time of each stage of one frame, milliseconds.
struct StageTimings {
    double read_ms = 0.0;          ///< read and decode (measured by the caller)
    double preprocess_ms = 0.0;    ///< pyramid, filter, vertex and normal maps
    double segmentation_ms = 0.0;  ///< frame segmentation
    double fusion_ms = 0.0;        ///< association and fusion
    double propagation_ms = 0.0;   ///< label propagation
    double properties_ms = 0.0;    ///< segment properties
    double neighbours_ms = 0.0;    ///< neighbour graph
    double processing_ms = 0.0;    ///< the whole Pipeline::Step (everything but read and decode)
};

/// Stage names as they appear in bench and timing JSON, in pipeline order.
inline constexpr std::array<const char*, 8> kStageNames = {
    "read_decode",       "preprocess", "segmentation",    "association_fusion",
    "label_propagation", "properties", "neighbour_graph", "processing"};

/// Value of stage `k` (index into kStageNames) of `t`.
double StageValue(const StageTimings& t, std::size_t k);

/// Median and 95th percentile of one stage, milliseconds.
struct StageSummary {
    double median_ms = 0.0;
    double p95_ms = 0.0;
};

/// The q-quantile (q in [0,1]) of `values` with linear interpolation between order statistics
/// (numpy's default); 0 when empty.
double Quantile(std::vector<double> values, double q);
/// Medians of the first, middle and last third of `values` (a third gets the elements
/// [i n / 3, (i + 1) n / 3)); 0 for an empty third.
std::array<double, 3> ThirdMedians(const std::vector<double>& values);

/// Per-frame stage times of a run.
class TimingLog {
public:
    void Add(const StageTimings& t) { frames_.push_back(t); }
    std::size_t size() const { return frames_.size(); }
    const std::vector<StageTimings>& frames() const { return frames_; }
    /// Median and p95 of stage `k` (index into kStageNames) over all frames.
    StageSummary Summary(std::size_t k) const;
    /// Median processing time of the first, middle and last third of the frames, milliseconds
    /// (a third gets frames [i n / 3, (i + 1) n / 3)).
    std::array<double, 3> ProcessingThirds() const;
    /// Sum of processing times, milliseconds.
    double TotalProcessingMs() const;
    /// JSON text {"frames": n, "stages": {name: {"median_ms", "p95_ms"}}, "frame_ms_thirds"}.
    std::string ToJson(int indent = 2) const;

private:
    std::vector<StageTimings> frames_;
};

}  // namespace sgf::pipeline
