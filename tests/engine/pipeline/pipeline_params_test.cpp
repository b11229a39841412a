#include "engine/pipeline/pipeline_params.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace sgf::pipeline {
namespace {

// Every member set away from its default, so a member missing from the JSON key lists fails.
PipelineParams Changed() {
    PipelineParams p;
    auto& py = p.recon.pyramid;
    py.working_level = 1;
    py.downsample_depth_rel = 0.031f;
    py.bilateral_filter = true;
    py.bilateral_sigma_px = 2.5f;
    py.bilateral_sigma_m = 0.04f;
    py.normal_radius_px = 3;
    py.normal_depth_rel = 0.06f;
    py.normal_window_switch_ratio = 3.5f;
    py.vertex_on_plane = !py.vertex_on_plane;
    py.normal_min_samples = 7;
    py.depth_min_m = 0.2f;
    py.depth_max_m = 4.5f;
    auto& s = p.recon.segmentation;
    s.normal_dot_min = 0.97f;
    s.normal_dot_min_fine = 0.985f;
    s.convex_normal_dot_min = 0.9f;
    s.concavity_tolerance_rel = 0.003f;
    s.plane_dist_rel = 0.02f;
    s.depth_jump_rel = 0.2f;
    s.eight_connected = true;
    s.min_region_px = 11;
    s.edge_fill_iterations = 3;
    s.edge_fill_on_plane = true;
    s.color_step_max = 42.0f;
    s.color_part_px_min = 77;
    s.color_part_mean_min = 12.5f;
    auto& f = p.recon.fusion;
    f.index_map_scale = 2;
    f.assoc_depth_rel = 0.04f;
    f.assoc_depth_abs_m = 0.02f;
    f.assoc_normal_dot_min = 0.3f;
    f.confidence_max = 50.0f;
    f.stable_confidence = 3.0f;
    f.unstable_timeout_frames = 31;
    f.radius_scale = 0.8f;
    auto& pr = p.recon.propagation;
    pr.overlap_ratio_min = 0.4f;
    pr.overlap_px_min = 5;
    pr.merge_ratio_min = 0.35f;
    pr.merge_confidence = 4;
    p.recon.threshold_reference_px = 4321;
    pr.merge_label_share_min = 0.65f;
    pr.new_segment_px_min = 77;
    pr.split_region_px_min = 333;
    pr.label_confidence_max = 11.0f;
    auto& g = p.graph;
    g.neighbour_inflation_m = 0.25f;
    g.index_cell_m = 0.75f;
    g.min_surfels = 256;
    g.refeed_change_ratio = 0.2f;
    g.refeed_timeout_frames = 30;
    g.sample_points = 1024;
    g.min_extent_m = 0.002f;
    return p;
}

TEST(PipelineParamsTest, JsonRoundTripKeepsEveryMember) {
    const PipelineParams in = Changed();
    const PipelineParams out = PipelineParamsFromJson(PipelineParamsToJson(in));
    const auto &a = in.recon, &b = out.recon;
    EXPECT_EQ(b.pyramid.working_level, a.pyramid.working_level);
    EXPECT_EQ(b.pyramid.downsample_depth_rel, a.pyramid.downsample_depth_rel);
    EXPECT_EQ(b.pyramid.bilateral_filter, a.pyramid.bilateral_filter);
    EXPECT_EQ(b.pyramid.bilateral_sigma_px, a.pyramid.bilateral_sigma_px);
    EXPECT_EQ(b.pyramid.bilateral_sigma_m, a.pyramid.bilateral_sigma_m);
    EXPECT_EQ(b.pyramid.normal_radius_px, a.pyramid.normal_radius_px);
    EXPECT_EQ(b.pyramid.normal_depth_rel, a.pyramid.normal_depth_rel);
    EXPECT_EQ(b.pyramid.normal_window_switch_ratio, a.pyramid.normal_window_switch_ratio);
    EXPECT_EQ(b.pyramid.vertex_on_plane, a.pyramid.vertex_on_plane);
    EXPECT_EQ(b.pyramid.normal_min_samples, a.pyramid.normal_min_samples);
    EXPECT_EQ(b.pyramid.depth_min_m, a.pyramid.depth_min_m);
    EXPECT_EQ(b.pyramid.depth_max_m, a.pyramid.depth_max_m);
    EXPECT_EQ(b.segmentation.normal_dot_min, a.segmentation.normal_dot_min);
    EXPECT_EQ(b.segmentation.normal_dot_min_fine, a.segmentation.normal_dot_min_fine);
    EXPECT_EQ(b.segmentation.convex_normal_dot_min, a.segmentation.convex_normal_dot_min);
    EXPECT_EQ(b.segmentation.concavity_tolerance_rel, a.segmentation.concavity_tolerance_rel);
    EXPECT_EQ(b.segmentation.plane_dist_rel, a.segmentation.plane_dist_rel);
    EXPECT_EQ(b.segmentation.depth_jump_rel, a.segmentation.depth_jump_rel);
    EXPECT_EQ(b.segmentation.eight_connected, a.segmentation.eight_connected);
    EXPECT_EQ(b.segmentation.min_region_px, a.segmentation.min_region_px);
    EXPECT_EQ(b.segmentation.edge_fill_iterations, a.segmentation.edge_fill_iterations);
    EXPECT_EQ(b.segmentation.edge_fill_on_plane, a.segmentation.edge_fill_on_plane);
    EXPECT_EQ(b.segmentation.color_step_max, a.segmentation.color_step_max);
    EXPECT_EQ(b.segmentation.color_part_px_min, a.segmentation.color_part_px_min);
    EXPECT_EQ(b.segmentation.color_part_mean_min, a.segmentation.color_part_mean_min);
    EXPECT_EQ(b.fusion.index_map_scale, a.fusion.index_map_scale);
    EXPECT_EQ(b.fusion.assoc_depth_rel, a.fusion.assoc_depth_rel);
    EXPECT_EQ(b.fusion.assoc_depth_abs_m, a.fusion.assoc_depth_abs_m);
    EXPECT_EQ(b.fusion.assoc_normal_dot_min, a.fusion.assoc_normal_dot_min);
    EXPECT_EQ(b.fusion.confidence_max, a.fusion.confidence_max);
    EXPECT_EQ(b.fusion.stable_confidence, a.fusion.stable_confidence);
    EXPECT_EQ(b.fusion.unstable_timeout_frames, a.fusion.unstable_timeout_frames);
    EXPECT_EQ(b.fusion.radius_scale, a.fusion.radius_scale);
    EXPECT_EQ(b.propagation.overlap_ratio_min, a.propagation.overlap_ratio_min);
    EXPECT_EQ(b.propagation.overlap_px_min, a.propagation.overlap_px_min);
    EXPECT_EQ(b.propagation.merge_ratio_min, a.propagation.merge_ratio_min);
    EXPECT_EQ(b.propagation.merge_confidence, a.propagation.merge_confidence);
    EXPECT_EQ(b.threshold_reference_px, a.threshold_reference_px);
    EXPECT_EQ(b.propagation.merge_label_share_min, a.propagation.merge_label_share_min);
    EXPECT_EQ(b.propagation.new_segment_px_min, a.propagation.new_segment_px_min);
    EXPECT_EQ(b.propagation.split_region_px_min, a.propagation.split_region_px_min);
    EXPECT_EQ(b.propagation.label_confidence_max, a.propagation.label_confidence_max);
    const auto &ga = in.graph, &gb = out.graph;
    EXPECT_EQ(gb.neighbour_inflation_m, ga.neighbour_inflation_m);
    EXPECT_EQ(gb.index_cell_m, ga.index_cell_m);
    EXPECT_EQ(gb.min_surfels, ga.min_surfels);
    EXPECT_EQ(gb.refeed_change_ratio, ga.refeed_change_ratio);
    EXPECT_EQ(gb.refeed_timeout_frames, ga.refeed_timeout_frames);
    EXPECT_EQ(gb.sample_points, ga.sample_points);
    EXPECT_EQ(gb.min_extent_m, ga.min_extent_m);
    EXPECT_EQ(PipelineParamsToJson(out), PipelineParamsToJson(in));
}

TEST(PipelineParamsTest, MissingKeysKeepDefaultsAndBadJsonThrows) {
    const PipelineParams p = PipelineParamsFromJson(R"({"graph": {"min_surfels": 100}})");
    EXPECT_EQ(p.graph.min_surfels, 100);
    EXPECT_EQ(p.graph.refeed_timeout_frames, 60);
    EXPECT_EQ(p.recon.pyramid.working_level, 2);
    EXPECT_EQ(PipelineParamsToJson(PipelineParamsFromJson("{}")),
              PipelineParamsToJson(PipelineParams{}));
    EXPECT_THROW(PipelineParamsFromJson("{not json"), InputError);
    EXPECT_THROW(PipelineParamsFromJson(R"({"graph": {"min_surfels": "many"}})"), InputError);
}

// The message of the InputError that parsing `text` throws ("" when it does not throw).
std::string ErrorOf(const std::string& text) {
    try {
        PipelineParamsFromJson(text, "p.json");
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "p.json");
        return e.reason();
    }
    return "";
}

TEST(PipelineParamsTest, UnknownKeysAndOutOfRangeValuesAreNamed) {
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"edge_fill_on_plan": true}}})"),
              "unknown key recon.segmentation.edge_fill_on_plan");
    EXPECT_EQ(ErrorOf(R"({"graf": {}})"), "unknown key graf");
    EXPECT_EQ(ErrorOf("[1, 2]"), "not a JSON object");
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"min_region_px": 0}}})"),
              "recon.segmentation.min_region_px must be at least 1, not 0");
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"color_step_max": -5}}})"),
              "recon.segmentation.color_step_max must be at least 0, not -5");
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"color_part_px_min": -1}}})"),
              "recon.segmentation.color_part_px_min must be at least 0, not -1");
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"color_part_mean_min": -2}}})"),
              "recon.segmentation.color_part_mean_min must be at least 0, not -2");
    EXPECT_EQ(ErrorOf(R"({"recon": {"pyramid": {"working_level": 9}}})"),
              "recon.pyramid.working_level must be in [0, 5], not 9");
    EXPECT_EQ(ErrorOf(R"({"recon": {"fusion": {"assoc_depth_rel": 0}}})"),
              "recon.fusion.assoc_depth_rel must be in (0, 1], not 0");
    EXPECT_EQ(ErrorOf(R"({"recon": {"fusion": {"confidence_max": 1.5}}})"),
              "recon.fusion.confidence_max must be greater than 2, not 1.5");
    EXPECT_EQ(ErrorOf(R"({"graph": {"index_cell_m": -1}})"),
              "graph.index_cell_m must be greater than 0, not -1");
    EXPECT_EQ(ErrorOf(R"({"graph": {"sample_points": 100000000}})"),
              "graph.sample_points must be in [1, 65536], not 100000000");
    EXPECT_EQ(ErrorOf(R"({"recon": {"segmentation": {"edge_fill_on_plane": true}}})"), "");
    // The values of every other test (all changed away from the defaults) are in range.
    EXPECT_NO_THROW(ValidatePipelineParams(Changed(), "changed"));
    EXPECT_NO_THROW(ValidatePipelineParams(PipelineParams{}, "defaults"));
}

TEST(PipelineParamsTest, LoadsAFileAndNamesItInErrors) {
    const std::string dir = ::testing::TempDir();
    const std::string good = dir + "/sgf-params-good.json";
    std::ofstream(good) << R"({"recon": {"segmentation": {"edge_fill_on_plane": true}}})";
    EXPECT_TRUE(LoadPipelineParams(good).recon.segmentation.edge_fill_on_plane);
    const std::string bad = dir + "/sgf-params-bad.json";
    std::ofstream(bad) << R"({"graph": {"min_surfels": 0}})";
    try {
        LoadPipelineParams(bad);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), bad);
        EXPECT_EQ(e.reason(), "graph.min_surfels must be at least 1, not 0");
    }
    EXPECT_THROW(LoadPipelineParams(dir + "/sgf-params-missing.json"), InputError);
    std::remove(good.c_str());
    std::remove(bad.c_str());
}

}  // namespace
}  // namespace sgf::pipeline
