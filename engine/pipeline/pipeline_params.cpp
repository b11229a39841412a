#include "engine/pipeline/pipeline_params.h"

#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/image_io.h"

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
                                                edge_fill_iterations, edge_fill_on_plane,
                                                color_step_max, color_part_px_min,
                                                color_part_mean_min)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(FusionParams, index_map_scale, assoc_depth_rel,
                                                assoc_depth_abs_m, assoc_normal_dot_min,
                                                confidence_max, stable_confidence,
                                                unstable_timeout_frames, radius_scale,
                                                cover_radius_ratio)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PropagationParams, overlap_ratio_min,
                                                overlap_px_min, merge_ratio_min, merge_confidence,
                                                merge_label_share_min, new_segment_px_min,
                                                split_region_px_min, label_confidence_max,
                                                fragment_surfels_max, fragment_age_frames,
                                                fragment_check_frames, fragments_at_end,
                                                young_segment_frames)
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

namespace {

/// The first key of `given` that `known` (the defaults' JSON) does not have, as a dotted path;
/// empty when there is none. A typo would otherwise silently keep the default.
std::string UnknownKey(const nlohmann::json& given, const nlohmann::json& known,
                       const std::string& prefix) {
    if (!given.is_object() || !known.is_object()) return {};
    for (const auto& [key, value] : given.items()) {
        const std::string path = prefix.empty() ? key : prefix + "." + key;
        const auto it = known.find(key);
        if (it == known.end()) return path;
        const std::string inner = UnknownKey(value, *it, path);
        if (!inner.empty()) return inner;
    }
    return {};
}

/// Range checks that stop at the first violation with a message naming the parameter.
class RangeCheck {
public:
    explicit RangeCheck(std::string source) : source_(std::move(source)) {}
    template <typename T>
    void AtLeast(const char* key, T v, T min) {
        if (!(v >= min)) Fail(key, "must be at least " + Str(min), v);
    }
    template <typename T>
    void Above(const char* key, T v, T min) {
        if (!(v > min)) Fail(key, "must be greater than " + Str(min), v);
    }
    template <typename T>
    void Within(const char* key, T v, T lo, T hi) {
        if (!(v >= lo && v <= hi)) Fail(key, "must be in [" + Str(lo) + ", " + Str(hi) + "]", v);
    }
    template <typename T>
    void AboveUpTo(const char* key, T v, T lo, T hi) {
        if (!(v > lo && v <= hi)) Fail(key, "must be in (" + Str(lo) + ", " + Str(hi) + "]", v);
    }

private:
    template <typename T>
    static std::string Str(T v) {
        std::ostringstream out;
        out << v;
        return out.str();
    }
    template <typename T>
    [[noreturn]] void Fail(const char* key, const std::string& rule, T v) const {
        throw InputError(source_, std::nullopt, std::string(key) + " " + rule + ", not " + Str(v));
    }
    std::string source_;
};

}  // namespace

void ValidatePipelineParams(const PipelineParams& p, const std::string& source) {
    RangeCheck c(source);
    const recon::PyramidParams& py = p.recon.pyramid;
    c.Within("recon.pyramid.working_level", py.working_level, 0, 5);
    c.Above("recon.pyramid.downsample_depth_rel", py.downsample_depth_rel, 0.0f);
    c.Above("recon.pyramid.bilateral_sigma_px", py.bilateral_sigma_px, 0.0f);
    c.Above("recon.pyramid.bilateral_sigma_m", py.bilateral_sigma_m, 0.0f);
    c.Within("recon.pyramid.normal_radius_px", py.normal_radius_px, 1, 32);
    c.Above("recon.pyramid.normal_depth_rel", py.normal_depth_rel, 0.0f);
    c.AtLeast("recon.pyramid.normal_window_switch_ratio", py.normal_window_switch_ratio, 1.0f);
    c.AtLeast("recon.pyramid.normal_min_samples", py.normal_min_samples, 3);
    c.AtLeast("recon.pyramid.depth_min_m", py.depth_min_m, 0.0f);
    c.Above("recon.pyramid.depth_max_m", py.depth_max_m, py.depth_min_m);
    const recon::SegmentationParams& sg = p.recon.segmentation;
    c.Within("recon.segmentation.normal_dot_min", sg.normal_dot_min, -1.0f, 1.0f);
    c.Within("recon.segmentation.normal_dot_min_fine", sg.normal_dot_min_fine, -1.0f, 1.0f);
    c.Within("recon.segmentation.convex_normal_dot_min", sg.convex_normal_dot_min, -1.0f, 1.0f);
    c.AtLeast("recon.segmentation.concavity_tolerance_rel", sg.concavity_tolerance_rel, 0.0f);
    c.Above("recon.segmentation.plane_dist_rel", sg.plane_dist_rel, 0.0f);
    c.AboveUpTo("recon.segmentation.depth_jump_rel", sg.depth_jump_rel, 0.0f, 1.0f);
    c.AtLeast("recon.segmentation.min_region_px", sg.min_region_px, 1);
    c.AtLeast("recon.segmentation.color_step_max", sg.color_step_max, 0.0f);
    c.AtLeast("recon.segmentation.color_part_px_min", sg.color_part_px_min, 0);
    c.AtLeast("recon.segmentation.color_part_mean_min", sg.color_part_mean_min, 0.0f);
    c.Within("recon.segmentation.edge_fill_iterations", sg.edge_fill_iterations, 0, 100);
    const recon::FusionParams& fu = p.recon.fusion;
    c.Within("recon.fusion.index_map_scale", fu.index_map_scale, 1, 16);
    c.AboveUpTo("recon.fusion.assoc_depth_rel", fu.assoc_depth_rel, 0.0f, 1.0f);
    c.AtLeast("recon.fusion.assoc_depth_abs_m", fu.assoc_depth_abs_m, 0.0f);
    c.Within("recon.fusion.assoc_normal_dot_min", fu.assoc_normal_dot_min, -1.0f, 1.0f);
    c.Above("recon.fusion.stable_confidence", fu.stable_confidence, 0.0f);
    c.Above("recon.fusion.confidence_max", fu.confidence_max, fu.stable_confidence);
    c.AtLeast("recon.fusion.unstable_timeout_frames", fu.unstable_timeout_frames, 1);
    c.Above("recon.fusion.radius_scale", fu.radius_scale, 0.0f);
    c.AtLeast("recon.fusion.cover_radius_ratio", fu.cover_radius_ratio, 0.0f);
    const recon::PropagationParams& pr = p.recon.propagation;
    c.AboveUpTo("recon.propagation.overlap_ratio_min", pr.overlap_ratio_min, 0.0f, 1.0f);
    c.AtLeast("recon.propagation.overlap_px_min", pr.overlap_px_min, 1);
    c.AboveUpTo("recon.propagation.merge_ratio_min", pr.merge_ratio_min, 0.0f, 1.0f);
    c.AtLeast("recon.propagation.merge_confidence", pr.merge_confidence, 1);
    c.Within("recon.propagation.merge_label_share_min", pr.merge_label_share_min, 0.0f, 1.0f);
    c.AtLeast("recon.propagation.new_segment_px_min", pr.new_segment_px_min, 1);
    c.AtLeast("recon.propagation.split_region_px_min", pr.split_region_px_min, 1);
    c.AtLeast("recon.propagation.label_confidence_max", pr.label_confidence_max, 1.0f);
    c.AtLeast("recon.propagation.fragment_surfels_max", pr.fragment_surfels_max, 0);
    c.AtLeast("recon.propagation.fragment_age_frames", pr.fragment_age_frames, 1);
    c.AtLeast("recon.propagation.fragment_check_frames", pr.fragment_check_frames, 1);
    c.AtLeast("recon.propagation.young_segment_frames", pr.young_segment_frames, 0);
    c.AtLeast("recon.threshold_reference_px", p.recon.threshold_reference_px, 0);
    const graph::GraphParams& g = p.graph;
    c.AtLeast("graph.neighbour_inflation_m", g.neighbour_inflation_m, 0.0f);
    c.Above("graph.index_cell_m", g.index_cell_m, 0.0f);
    c.AtLeast("graph.min_surfels", g.min_surfels, 1);
    c.Above("graph.refeed_change_ratio", g.refeed_change_ratio, 0.0f);
    c.AtLeast("graph.refeed_timeout_frames", g.refeed_timeout_frames, 1);
    c.Within("graph.sample_points", g.sample_points, 1, 1 << 16);
    c.Above("graph.min_extent_m", g.min_extent_m, 0.0f);
}

PipelineParams PipelineParamsFromJson(const std::string& text, const std::string& source) {
    PipelineParams params;
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        if (!j.is_object()) throw InputError(source, std::nullopt, "not a JSON object");
        const std::string unknown = UnknownKey(j, nlohmann::json(PipelineParams{}), "");
        if (!unknown.empty()) throw InputError(source, std::nullopt, "unknown key " + unknown);
        params = j.get<PipelineParams>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(source, std::nullopt, e.what());
    }
    ValidatePipelineParams(params, source);
    return params;
}

PipelineParams LoadPipelineParams(const std::string& path) {
    return PipelineParamsFromJson(io::ReadTextFile(path), path);
}

}  // namespace sgf::pipeline
