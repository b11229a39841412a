// Edge filling of the frame segmentation on hand-made geometry: a wall facing the camera with a
// small box in front of it, too small to be a region of its own. And colour steps: a window
// flush in a shaded, speckled wall, and colour parts: the same wall crossed by a dark line.
#include "engine/recon/frame_segmenter.h"

#include <gtest/gtest.h>

namespace sgf::recon {
namespace {

constexpr int kSize = 24;
constexpr float kF = 20.0f, kC = 12.0f;

// Wall at z = 2 m; pixels 11..13 x 11..13 are the front of a box 15 cm closer (within the
// 10% depth-jump tolerance, so only the plane test separates them).
FrameGeometry WallWithSmallBox() {
    FrameGeometry g;
    g.level = 2;
    g.depth_m = DepthImage(kSize, kSize, 0.0f);
    g.vertex_camera = Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Zero());
    g.normal_camera = Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Zero());
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const bool box = x >= 11 && x <= 13 && y >= 11 && y <= 13;
            const float z = box ? 1.85f : 2.0f;
            const std::size_t i = static_cast<std::size_t>(y) * kSize + x;
            g.depth_m.data()[i] = z;
            g.vertex_camera.data()[i] = {(x - kC) / kF * z, (y - kC) / kF * z, z};
            g.normal_camera.data()[i] = {0.0f, 0.0f, -1.0f};
        }
    }
    return g;
}

int LabelAt(const Image<int>& labels, int x, int y) {
    return labels.data()[static_cast<std::size_t>(y) * kSize + x];
}

TEST(FrameSegmenterTest, DepthOnlyFillGivesASmallObjectsRimToTheWallBehindIt) {
    SegmentationParams params;
    ASSERT_FALSE(params.edge_fill_on_plane);  // the default (docs/PIPELINE.md says why)
    FrameSegmenter segmenter(params);
    Image<int> labels;
    ASSERT_EQ(segmenter.Segment(WallWithSmallBox(), &labels), 1);
    const int wall = LabelAt(labels, 2, 2);
    ASSERT_GT(wall, 0);
    EXPECT_EQ(segmenter.edges().data()[11 * kSize + 11], 1);  // the box's rim is an edge
    EXPECT_EQ(LabelAt(labels, 11, 11), wall);  // ... and joins the wall 15 cm behind it
    EXPECT_EQ(LabelAt(labels, 12, 13), wall);
}

TEST(FrameSegmenterTest, OnPlaneFillKeepsTheRimOffTheWallAndStillClosesTheWallsGap) {
    SegmentationParams params;
    params.edge_fill_on_plane = true;
    FrameSegmenter segmenter(params);
    Image<int> labels;
    ASSERT_EQ(segmenter.Segment(WallWithSmallBox(), &labels), 1);
    const int wall = LabelAt(labels, 2, 2);
    ASSERT_GT(wall, 0);
    for (int y = 11; y <= 13; ++y) {
        for (int x = 11; x <= 13; ++x) EXPECT_EQ(LabelAt(labels, x, y), 0) << x << "," << y;
    }
    // The wall's own edge pixels around the box lie on its plane and are filled.
    EXPECT_EQ(segmenter.edges().data()[12 * kSize + 10], 1);
    EXPECT_EQ(LabelAt(labels, 10, 12), wall);
    EXPECT_EQ(LabelAt(labels, 14, 12), wall);
    EXPECT_EQ(LabelAt(labels, 12, 10), wall);
}

// A flat wall at z = 2 m, shaded from left to right (2 levels per pixel), with a window of
// another colour flush in it (x, y in 8..17) and a dark scratch (x = 3, y in 2..9) that does not
// close a contour.
FrameGeometry FlatWallWithWindow() {
    FrameGeometry g;
    g.level = 2;
    g.depth_m = DepthImage(kSize, kSize, 0.0f);
    g.color = ColorImage(kSize, kSize);
    g.vertex_camera = Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Zero());
    g.normal_camera = Image<Eigen::Vector3f>(kSize, kSize, Eigen::Vector3f::Zero());
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * kSize + x;
            const float z = 2.0f;
            g.depth_m.data()[i] = z;
            g.vertex_camera.data()[i] = {(x - kC) / kF * z, (y - kC) / kF * z, z};
            g.normal_camera.data()[i] = {0.0f, 0.0f, -1.0f};
            const auto shade = static_cast<std::uint8_t>(150 + 2 * x);
            Rgb8 c{shade, shade, static_cast<std::uint8_t>(shade - 10)};
            if (x >= 8 && x <= 17 && y >= 8 && y <= 17) c = {90, 110, 140};
            if (x == 3 && y >= 2 && y <= 9) c = {40, 40, 40};
            g.color.data()[i] = c;
        }
    }
    return g;
}

TEST(FrameSegmenterTest, GeometryAloneKeepsAFlushWindowInItsWall) {
    SegmentationParams params;
    params.color_step_max = 0.0f;  // colour off
    FrameSegmenter segmenter(params);
    Image<int> labels;
    ASSERT_EQ(segmenter.Segment(FlatWallWithWindow(), &labels), 1);
    EXPECT_EQ(LabelAt(labels, 12, 12), LabelAt(labels, 1, 1));
}

TEST(FrameSegmenterTest, AColourStepCutsOnlyWhereItClosesAContour) {
    SegmentationParams params;
    params.color_step_max = 30.0f;
    params.color_part_px_min = 0;  // every step cuts
    FrameSegmenter segmenter(params);
    Image<int> labels;
    // Wall and window; the scratch (8 pixels) is below min_region_px and stays unlabelled.
    ASSERT_EQ(segmenter.Segment(FlatWallWithWindow(), &labels), 2);
    const int wall = LabelAt(labels, 1, 1);
    const int window = LabelAt(labels, 12, 12);
    ASSERT_GT(wall, 0);
    ASSERT_GT(window, 0);
    EXPECT_NE(wall, window);
    EXPECT_EQ(LabelAt(labels, 8, 8), window);
    EXPECT_EQ(LabelAt(labels, 17, 17), window);
    // The shading (2 levels a pixel) does not cut: both sides of the wall and the pixels on
    // either side of the scratch are one region; no pixel is an edge pixel.
    EXPECT_EQ(LabelAt(labels, 23, 23), wall);
    EXPECT_EQ(LabelAt(labels, 2, 5), wall);
    EXPECT_EQ(LabelAt(labels, 4, 5), wall);
    EXPECT_EQ(LabelAt(labels, 3, 5), 0);
    EXPECT_EQ(segmenter.edges().data()[8 * kSize + 8], 0);
}

// A flat wall at z = 2 m (1 level of shading per 2 pixels) with a flush window (x, y in 8..17), a
// dark line from top to bottom at x = 4 and three white specks: the line closes a contour, as
// wood grain or a printed pattern does, although both sides are the same surface and colour.
FrameGeometry WallWithWindowLineAndSpecks() {
    FrameGeometry g = FlatWallWithWindow();
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            Rgb8& c = g.color.data()[static_cast<std::size_t>(y) * kSize + x];
            const auto shade = static_cast<std::uint8_t>(150 + x / 2);
            c = {shade, shade, static_cast<std::uint8_t>(shade - 10)};
            if (x >= 8 && x <= 17 && y >= 8 && y <= 17) c = {90, 110, 140};
            if (x == 4) c = {40, 40, 40};
        }
    }
    for (const auto& [x, y] : {std::pair{6, 3}, std::pair{20, 20}, std::pair{15, 2}}) {
        g.color.data()[static_cast<std::size_t>(y) * kSize + x] = {255, 255, 255};
    }
    return g;
}

TEST(FrameSegmenterTest, PixelColourStepsCutASurfaceAlongEveryClosedContour) {
    SegmentationParams params;
    params.color_step_max = 30.0f;
    params.color_part_px_min = 0;  // every step cuts
    FrameSegmenter segmenter(params);
    Image<int> labels;
    EXPECT_EQ(segmenter.Segment(WallWithWindowLineAndSpecks(), &labels), 3);
    EXPECT_NE(LabelAt(labels, 1, 1), LabelAt(labels, 20, 1));  // the line splits the wall
    EXPECT_EQ(LabelAt(labels, 4, 5), 0);                       // 24 pixels, under min_region_px
    EXPECT_EQ(LabelAt(labels, 20, 20), 0);                     // a speck
}

TEST(FrameSegmenterTest, ColourPartsSplitOffTheWindowButKeepTheWallWhole) {
    SegmentationParams params;
    ASSERT_EQ(params.color_step_max, 30.0f);  // the defaults (docs/PIPELINE.md, "Colour parts")
    ASSERT_EQ(params.color_part_px_min, 100);
    ASSERT_EQ(params.color_part_mean_min, 20.0f);
    params.color_part_px_min = 40;  // the test image is 24x24
    FrameSegmenter segmenter(params);
    Image<int> labels;
    ASSERT_EQ(segmenter.Segment(WallWithWindowLineAndSpecks(), &labels), 2);
    const int wall = LabelAt(labels, 20, 1);
    const int window = LabelAt(labels, 12, 12);
    ASSERT_GT(wall, 0);
    ASSERT_GT(window, 0);
    EXPECT_NE(wall, window);
    EXPECT_EQ(LabelAt(labels, 8, 17), window);
    // Both sides of the line have about the same mean colour: one part group, one region. The
    // line and the specks go back to the nearest part, so no pixel is left unlabelled.
    EXPECT_EQ(LabelAt(labels, 1, 1), wall);
    EXPECT_EQ(LabelAt(labels, 4, 5), wall);
    EXPECT_EQ(LabelAt(labels, 20, 20), wall);
    EXPECT_EQ(LabelAt(labels, 6, 3), wall);
    int unlabelled = 0;
    for (const int l : labels.pixels()) unlabelled += l == 0;
    EXPECT_EQ(unlabelled, 0);
    EXPECT_EQ(segmenter.region_sizes()[static_cast<std::size_t>(window)], 100);
}

TEST(FrameSegmenterTest, ColourPartsOfDifferentColoursAreNotJoinedBelowTheMeanContrast) {
    SegmentationParams params;
    params.color_step_max = 30.0f;
    params.color_part_px_min = 40;
    params.color_part_mean_min = 250.0f;  // the window's mean is within this of the wall's
    FrameSegmenter segmenter(params);
    Image<int> labels;
    ASSERT_EQ(segmenter.Segment(WallWithWindowLineAndSpecks(), &labels), 1);
    EXPECT_EQ(LabelAt(labels, 12, 12), LabelAt(labels, 1, 1));
}

}  // namespace
}  // namespace sgf::recon
