// The Kinect-like sensor model on rendered geometry: noise growing with distance as the model
// says, exact clean mode, missing depth at grazing angles, edges and beyond the range.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/synth/dataset_writer.h"
#include "engine/synth/sensor.h"
#include "tests/support/gl_fixture.h"

namespace sgf::testing {
namespace {

using synth::KinectSensor;
using synth::SensorParams;

class CaptureSensorTest : public GlTest {
protected:
    // Renders `mesh` from the origin looking along +z at 320x240 (Kinect intrinsics).
    static DepthImage RenderDepth(const render::Mesh& mesh, ColorImage* color = nullptr,
                                  const Pose& pose = Pose::Identity()) {
        render::RenderView view;
        view.intrinsics = synth::KinectIntrinsics(320, 240);
        view.T_camera_to_world = pose;
        view.far_m = 50.0f;
        renderer().BeginFrame(view);
        renderer().Draw(mesh, {.shaded = false});
        if (color) *color = renderer().ReadColor();
        return renderer().ReadDepth();
    }
    static render::Mesh Wall(float z_m) {
        return MakeBox({-20, -20, z_m}, {20, 20, z_m + 0.1f}, 1);
    }
};

struct Stats {
    double mean = 0.0, std = 0.0;
    int valid = 0, total = 0;
};

Stats DepthStats(const Image<std::uint16_t>& mm) {
    Stats s;
    double sum = 0.0, sum_sq = 0.0;
    for (std::uint16_t v : mm.pixels()) {
        ++s.total;
        if (v == 0) continue;
        ++s.valid;
        sum += v * 0.001;
        sum_sq += v * 0.001 * v * 0.001;
    }
    if (s.valid == 0) return s;
    s.mean = sum / s.valid;
    s.std = std::sqrt(std::max(0.0, sum_sq / s.valid - s.mean * s.mean));
    return s;
}

TEST_F(CaptureSensorTest, NoiseGrowsWithDistanceAsModelled) {
    const SensorParams params;
    double measured[2] = {0.0, 0.0};
    const float distances[2] = {1.0f, 3.0f};
    for (int i = 0; i < 2; ++i) {
        const float z = distances[i];
        const DepthImage depth = RenderDepth(Wall(z));
        KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 42);
        const Stats s = DepthStats(sensor.MeasureDepth(depth));
        // Noise plus uniform quantisation of 1/z (step z^2 k) plus the 1 mm storage step.
        const double sigma = synth::DepthNoiseSigma(params, z);
        const double step = z * z * params.disparity_step_per_m;
        const double expected = std::sqrt(sigma * sigma + step * step / 12.0 + 1e-6 / 12.0);
        EXPECT_NEAR(s.std, expected, 0.15 * expected) << "at " << z << " m";
        EXPECT_NEAR(s.mean, z, 0.2 * expected + 0.002) << "unbiased at " << z << " m";
        EXPECT_GT(s.valid, 0.9 * s.total) << "a frontal wall in range is mostly valid";
        measured[i] = s.std;
    }
    EXPECT_GT(measured[1], 4.0 * measured[0]);
}

TEST_F(CaptureSensorTest, CleanModeIsExact) {
    SensorParams params;
    params.clean = true;
    render::Mesh scene = Wall(2.0f);
    const render::Mesh box = MakeBox({-0.3f, -0.3f, 1.0f}, {0.3f, 0.3f, 1.4f}, 2);
    scene.positions.insert(scene.positions.end(), box.positions.begin(), box.positions.end());
    for (std::uint32_t i : box.indices) scene.indices.push_back(i + 24);
    scene.normals.insert(scene.normals.end(), box.normals.begin(), box.normals.end());
    scene.colors.insert(scene.colors.end(), box.colors.begin(), box.colors.end());
    scene.ids.insert(scene.ids.end(), box.ids.begin(), box.ids.end());
    ColorImage color;
    const DepthImage depth = RenderDepth(scene, &color);
    KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 1);
    const Image<std::uint16_t> mm = sensor.MeasureDepth(depth);
    for (std::size_t i = 0; i < depth.size(); ++i) {
        ASSERT_EQ(mm.data()[i], static_cast<std::uint16_t>(std::lround(depth.data()[i] * 1000.0f)));
    }
    sensor.Advance(1.0);
    EXPECT_EQ(sensor.MeasureColor(color).pixels(), color.pixels());
}

TEST_F(CaptureSensorTest, GrazingAnglesAreDropped) {
    const SensorParams params;
    // A floor 0.3 m below a camera tilted 30 degrees down (OpenCV +y is down): rays near the
    // top of the image meet it ever flatter.
    const render::Mesh floor = MakeBox({-10, 0.3f, -1}, {10, 0.4f, 20}, 1);
    Pose tilt = Pose::Identity();
    tilt.linear() = Eigen::AngleAxisd(-30.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
    const DepthImage depth = RenderDepth(floor, nullptr, tilt);
    KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 3);
    const Image<std::uint16_t> mm = sensor.MeasureDepth(depth);
    const CameraIntrinsics k = synth::KinectIntrinsics(320, 240);
    int steep = 0, steep_kept = 0, grazing = 0, grazing_kept = 0;
    for (int v = 0; v < depth.height(); ++v) {
        for (int u = 0; u < depth.width(); ++u) {
            const float z = depth.at(u, v);
            if (z < params.min_range_m + 0.05f || z > params.max_range_m) continue;
            const Eigen::Vector3d p = tilt.linear() * k.Backproject(u, v, z);
            const double angle_deg = std::acos(std::abs(p.y()) / p.norm()) * 180.0 / M_PI;
            if (angle_deg > params.grazing_max_deg + 1.0) {
                ++grazing;
                grazing_kept += mm.at(u, v) != 0;
            } else if (angle_deg < params.grazing_start_deg - 5.0) {
                ++steep;
                steep_kept += mm.at(u, v) != 0;
            }
        }
    }
    ASSERT_GT(grazing, 1000);
    ASSERT_GT(steep, 1000);
    EXPECT_EQ(grazing_kept, 0) << "of " << grazing << " pixels beyond " << params.grazing_max_deg;
    EXPECT_GT(steep_kept, 0.9 * steep) << "steeper views keep their depth";
}

TEST_F(CaptureSensorTest, BeyondMaxRangeIsDropped) {
    const SensorParams params;
    KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 4);
    EXPECT_EQ(DepthStats(sensor.MeasureDepth(RenderDepth(Wall(params.max_range_m + 0.3f)))).valid,
              0);
    const Stats near =
        DepthStats(sensor.MeasureDepth(RenderDepth(Wall(params.max_range_m - 0.3f))));
    EXPECT_GT(near.valid, 0.9 * near.total);
    EXPECT_EQ(DepthStats(sensor.MeasureDepth(RenderDepth(Wall(0.3f)))).valid, 0) << "too close";
}

TEST_F(CaptureSensorTest, EdgesLoseSomeDepth) {
    const SensorParams params;
    render::Mesh scene = MakeBox({-0.4f, -0.4f, 1.5f}, {0.4f, 0.4f, 1.8f}, 1);
    const DepthImage depth = RenderDepth(scene);  // the box against empty space
    KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 5);
    const Image<std::uint16_t> mm = sensor.MeasureDepth(depth);
    int edge = 0, edge_kept = 0, inner = 0, inner_kept = 0;
    for (int v = 2; v + 2 < depth.height(); ++v) {
        for (int u = 2; u + 2 < depth.width(); ++u) {
            if (depth.at(u, v) <= 0.0f) continue;
            const bool at_edge = depth.at(u - 1, v) == 0.0f || depth.at(u + 1, v) == 0.0f ||
                                 depth.at(u, v - 1) == 0.0f || depth.at(u, v + 1) == 0.0f;
            const bool far_from_edge = depth.at(u - 2, v) > 0.0f && depth.at(u + 2, v) > 0.0f &&
                                       depth.at(u, v - 2) > 0.0f && depth.at(u, v + 2) > 0.0f;
            if (at_edge) {
                ++edge;
                edge_kept += mm.at(u, v) != 0;
            } else if (far_from_edge) {
                ++inner;
                inner_kept += mm.at(u, v) != 0;
            }
        }
    }
    ASSERT_GT(edge, 100);
    const double edge_drop = 1.0 - static_cast<double>(edge_kept) / edge;
    EXPECT_NEAR(edge_drop, params.edge_drop_probability, 0.15);
    EXPECT_GT(inner_kept, 0.9 * inner);
}

TEST_F(CaptureSensorTest, ColourNoiseAndSlowExposureDrift) {
    const SensorParams params;
    ColorImage color;
    RenderDepth(Wall(2.0f), &color);
    KinectSensor sensor(params, synth::KinectIntrinsics(320, 240), 6);
    double min_gain = 10.0, max_gain = 0.0, max_step = 0.0, previous = sensor.ExposureGain();
    for (int f = 0; f < 300; ++f) {
        sensor.Advance(1.0 / 30.0);
        const double g = sensor.ExposureGain();
        min_gain = std::min(min_gain, g);
        max_gain = std::max(max_gain, g);
        max_step = std::max(max_step, std::abs(g - previous));
        previous = g;
    }
    EXPECT_GT(max_gain - min_gain, 0.02) << "exposure drifts over 10 s";
    EXPECT_LT(max_step, 0.01) << "but slowly from frame to frame";
    const ColorImage noisy = sensor.MeasureColor(color);
    int differing = 0;
    for (std::size_t i = 0; i < color.size(); ++i) differing += noisy.data()[i] != color.data()[i];
    EXPECT_GT(differing, static_cast<int>(color.size() / 2));
}

}  // namespace
}  // namespace sgf::testing
