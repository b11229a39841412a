#include "engine/pipeline/pipeline_params.h"

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

// The key lists below name every member; a member missing here would silently not round-trip,
// which pipeline_params_test catches by changing every value.
namespace sgf::recon {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PyramidParams, working_level, downsample_depth_rel,
                                                bilateral_filter, bilateral_sigma_px,
                                                bilateral_sigma_m, normal_radius_px,
                                                normal_depth_rel, normal_window_switch_ratio,
                                                vertex_on_plane, normal_min_samples, depth_min_m,
                                                depth_max_m)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SegmentationParams, normal_dot_min,
                                                normal_dot_min_fine, convex_normal_dot_min,
                                                concavity_tolerance_rel, plane_dist_rel,
                                                depth_jump_rel, eight_connected, min_region_px,
                                                edge_fill_iterations, edge_fill_on_plane)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(FusionParams, index_map_scale, assoc_depth_rel,
                                                assoc_depth_abs_m, assoc_normal_dot_min,
                                                confidence_max, stable_confidence,
                                                unstable_timeout_frames, radius_scale)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PropagationParams, overlap_ratio_min,
                                                overlap_px_min, merge_ratio_min, merge_confidence,
                                                merge_label_share_min, new_segment_px_min,
                                                split_region_px_min, label_confidence_max)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ReconParams, pyramid, segmentation, fusion,
                                                propagation, threshold_reference_px)
}  // namespace sgf::recon

namespace sgf::graph {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(GraphParams, neighbour_inflation_m, index_cell_m,
                                                min_surfels, refeed_change_ratio,
                                                refeed_timeout_frames, sample_points, min_extent_m)
}  // namespace sgf::graph

namespace sgf::pipeline {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PipelineParams, recon, graph)

std::string PipelineParamsToJson(const PipelineParams& params, int indent) {
    return nlohmann::json(params).dump(indent);
}

PipelineParams PipelineParamsFromJson(const std::string& text) {
    try {
        return nlohmann::json::parse(text).get<PipelineParams>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError("params", std::nullopt, e.what());
    }
}

}  // namespace sgf::pipeline
