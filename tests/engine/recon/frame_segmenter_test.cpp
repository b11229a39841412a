// Edge filling of the frame segmentation on hand-made geometry: a wall facing the camera with a
// small box in front of it, too small to be a region of its own.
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

}  // namespace
}  // namespace sgf::recon
