#include "engine/pipeline/pipeline.h"

#include <chrono>

namespace sgf::pipeline {

Pipeline::Pipeline(PipelineParams params)
    : params_(std::move(params)), inseg_(params_.recon), graph_(params_.graph) {}

StepResult Pipeline::Step(const RgbdFrame& frame) {
    const auto start = std::chrono::steady_clock::now();
    StepResult r;
    r.recon = inseg_.ProcessFrame(frame);
    r.graph = graph_.ApplyFrame(inseg_.map(), inseg_.events(), r.recon.frame_counter);
    r.timings.preprocess_ms = r.recon.timings.preprocess_ms;
    r.timings.segmentation_ms = r.recon.timings.segmentation_ms;
    r.timings.fusion_ms = r.recon.timings.fusion_ms;
    r.timings.propagation_ms = r.recon.timings.propagation_ms;
    r.timings.properties_ms = r.graph.properties_ms;
    r.timings.neighbours_ms = r.graph.neighbours_ms;
    r.timings.processing_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
}

graph::GraphUpdate Pipeline::FinishSequence() {
    inseg_.FinishSequence();
    if (inseg_.events().empty()) return {};
    return graph_.ApplyFrame(inseg_.map(), inseg_.events(), inseg_.frame_count() - 1);
}

}  // namespace sgf::pipeline
