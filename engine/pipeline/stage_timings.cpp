#include "engine/pipeline/stage_timings.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace sgf::pipeline {

double StageValue(const StageTimings& t, std::size_t k) {
    switch (k) {
        case 0:
            return t.read_ms;
        case 1:
            return t.preprocess_ms;
        case 2:
            return t.segmentation_ms;
        case 3:
            return t.fusion_ms;
        case 4:
            return t.propagation_ms;
        case 5:
            return t.properties_ms;
        case 6:
            return t.neighbours_ms;
        case 7:
            return t.processing_ms;
        default:
            break;
    }
    SGF_ASSERT_MSG(false, "stage index out of range");
    return 0.0;
}

double Quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

StageSummary TimingLog::Summary(std::size_t k) const {
    std::vector<double> v;
    v.reserve(frames_.size());
    for (const StageTimings& t : frames_) v.push_back(StageValue(t, k));
    return {Quantile(v, 0.5), Quantile(v, 0.95)};
}

std::array<double, 3> ThirdMedians(const std::vector<double>& values) {
    std::array<double, 3> out{};
    const std::size_t n = values.size();
    for (std::size_t i = 0; i < 3; ++i) {
        out[i] = Quantile(
            std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(i * n / 3),
                                values.begin() + static_cast<std::ptrdiff_t>((i + 1) * n / 3)),
            0.5);
    }
    return out;
}

std::array<double, 3> TimingLog::ProcessingThirds() const {
    std::vector<double> ms;
    for (const StageTimings& t : frames_) ms.push_back(t.processing_ms);
    return ThirdMedians(ms);
}

double TimingLog::TotalProcessingMs() const {
    double sum = 0.0;
    for (const StageTimings& t : frames_) sum += t.processing_ms;
    return sum;
}

std::string TimingLog::ToJson(int indent) const {
    nlohmann::json stages = nlohmann::json::object();
    for (std::size_t k = 0; k < kStageNames.size(); ++k) {
        const StageSummary s = Summary(k);
        stages[kStageNames[k]] = {{"median_ms", s.median_ms}, {"p95_ms", s.p95_ms}};
    }
    const auto thirds = ProcessingThirds();
    const nlohmann::json j = {{"frames", frames_.size()},
                              {"stages", stages},
                              {"frame_ms_thirds", {thirds[0], thirds[1], thirds[2]}}};
    return j.dump(indent);
}

}  // namespace sgf::pipeline
