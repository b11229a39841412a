// Golden pictures of the viewer: the 3D view in every colour mode and the whole window, at the
// last frame of a fixed generated scene (tests/ui/viewer_scene.h). SGF_UPDATE_GOLDEN=1 rewrites.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "engine/render/gl_context.h"
#include "tests/support/gl_fixture.h"
#include "tests/support/golden.h"
#include "tests/ui/viewer_scene.h"
#include "ui/scene_view.h"
#include "ui/viewer.h"
#include "ui/viewer_frame.h"

namespace sgf::ui {
namespace {

using sgf::testing::CompareWithGolden;
using sgf::testing::GoldenThresholds;

// llvmpipe is deterministic on one machine; the network runs on several LibTorch threads, whose
// reductions may move a probability in the last bits (a confidence colour by one level).
const GoldenThresholds kViewSlack{32, 0.3,
                                  "llvmpipe edge pixels across Mesa releases; LibTorch "
                                  "reductions shift ramp colours by a level"};

class ViewerGoldenTest : public sgf::testing::GlTest {
protected:
    void SetUp() override {
        if (!context_) GTEST_SKIP() << "no OSMesa GL 3.3 context: " << context_error_;
        snap_ = sgf::testing::ViewerTestSnapshot();
        GlTest::SetUp();  // the scene's capture used a context of its own
    }
    ColorImage Draw(const SceneViewOptions& options) {
        const render::RenderView view = DefaultOrbit(*snap_, 0.9).View(240, 180);
        DrawSceneView(renderer(), view, *snap_, options);
        return renderer().ReadColor();
    }
    std::shared_ptr<const pipeline::SceneSnapshot> snap_;
};

double MeanDiff(const ColorImage& a, const ColorImage& b) {
    long long sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Rgb8 x = a.pixels()[i], y = b.pixels()[i];
        sum += std::abs(x.r - y.r) + std::abs(x.g - y.g) + std::abs(x.b - y.b);
    }
    return static_cast<double>(sum) / (3.0 * static_cast<double>(a.size()));
}

int CountHighlight(const ColorImage& image) {
    int n = 0;
    for (const Rgb8 c : image.pixels()) {
        n += (c.r > 60 && c.b > 60 && std::abs(c.r - c.b) < 24 && c.g < 20) ? 1 : 0;
    }
    return n;
}

TEST_F(ViewerGoldenTest, TheSceneHasPredictedSegmentsAndEdges) {
    int predicted = 0;
    for (const auto& [id, s] : snap_->segments) predicted += s.predicted ? 1 : 0;
    EXPECT_GE(predicted, 5);
    EXPECT_GE(snap_->edges.size(), 20u);
    EXPECT_EQ(snap_->frame, 59);
    EXPECT_FALSE(snap_->graph_layout.empty());
}

TEST_F(ViewerGoldenTest, EveryColourModeMatchesItsGoldenAndDiffersFromTheOthers) {
    std::vector<ColorImage> pictures;
    for (ColorMode mode : kColorModes) {
        SceneViewOptions options;
        options.mode = mode;
        pictures.push_back(Draw(options));
        const auto r = CompareWithGolden("viewer_mode_" + std::string(ColorModeName(mode)),
                                         pictures.back(), kViewSlack);
        EXPECT_TRUE(r.ok) << r.message;
    }
    for (std::size_t i = 0; i < pictures.size(); ++i) {
        for (std::size_t j = i + 1; j < pictures.size(); ++j) {
            EXPECT_GT(MeanDiff(pictures[i], pictures[j]), 2.0)
                << ColorModeName(kColorModes[i]) << " vs " << ColorModeName(kColorModes[j]);
        }
    }
}

TEST_F(ViewerGoldenTest, TheSelectedSegmentIsHighlightedWhereItsSurfelsAre) {
    SceneViewOptions options;
    options.mode = ColorMode::kSemantic;
    options.show_graph = false;
    const ColorImage plain = Draw(options);
    EXPECT_LT(CountHighlight(plain), 5);
    options.selected = snap_->LargestSegment();
    const ColorImage selected = Draw(options);
    const IdImage ids = renderer().ReadIds();
    int segment_px = 0, highlighted_there = 0;
    for (int y = 0; y < ids.height(); ++y) {
        for (int x = 0; x < ids.width(); ++x) {
            if (ids.at(x, y) != static_cast<std::uint32_t>(options.selected.value())) continue;
            ++segment_px;
            const Rgb8 c = selected.at(x, y);
            highlighted_there += (c.r > 60 && c.b > 60 && c.g < 20) ? 1 : 0;
        }
    }
    EXPECT_GT(segment_px, 200);
    EXPECT_GT(highlighted_there, 0.95 * segment_px);
    EXPECT_GE(CountHighlight(selected), highlighted_there * 9 / 10);
}

// While playing or dragging, a redraw over its budget lowers the 3D picture's resolution and
// thins the cloud; at rest the full picture comes back, and the view export is always the full
// picture (drawn again for it).
TEST_F(ViewerGoldenTest, WhileMovingTheViewDropsToItsBudgetAndExportsInFull) {
    constexpr int kW = 960, kH = 600;
    std::string error;
    auto context = render::CreateOsMesaContext({kW, kH}, &error);
    ASSERT_TRUE(context) << error;
    const ViewerLayout layout = ComputeLayout(kW, kH);
    ColorImage moving_export, rest_export;
    {
        ViewerFrame frame(*context, nullptr);
        ViewerState state;
        state.has_engine = false;
        state.view.mode = ColorMode::kSegment;
        UiCommands ignored;
        frame.Draw(*snap_, state, &ignored, kW, kH);  // frames the scene
        state.playing = true;
        state.moving_budget_ms = 1e-3;  // no redraw fits: every one climbs
        for (int i = 0; i < 4; ++i) {
            state.camera.Orbit(1e-4, 0.0);  // a new picture each frame
            frame.Draw(*snap_, state, &ignored, kW, kH);
        }
        EXPECT_LE(state.view_scale, 0.5);
        moving_export = frame.ReadView(*snap_, state);
        state.playing = false;
        frame.Draw(*snap_, state, &ignored, kW, kH);
        EXPECT_EQ(state.view_scale, 1.0);
        rest_export = frame.ReadView(*snap_, state);
    }
    GlTest::SetUp();
    ASSERT_EQ(moving_export.width(), layout.view_w);
    ASSERT_EQ(moving_export.height(), layout.view_h);
    ASSERT_EQ(rest_export.width(), layout.view_w);
    EXPECT_LT(MeanDiff(moving_export, rest_export), 0.5);
}

// The first framing is the default orbit; a reset keeps its direction and frames the whole map
// tightly: every surfel inside the 3D view, and the view closer than the first.
TEST_F(ViewerGoldenTest, AResetFramesTheWholeMap) {
    ViewerState state;
    ObserveSnapshot(state, *snap_, 1.6);
    const render::OrbitCamera first = DefaultOrbit(*snap_, state.camera.vertical_fov_rad);
    EXPECT_EQ(state.camera.distance_m, first.distance_m);
    state.camera.Orbit(0.4, 0.0);
    state.camera_ready = false;  // "Reset view"
    ObserveSnapshot(state, *snap_, 1.6);
    const Eigen::Vector3d dir = (first.Eye() - first.target).normalized();
    EXPECT_LT(((state.camera.Eye() - state.camera.target).normalized() - dir).norm(), 1e-9);
    EXPECT_LT(state.camera.distance_m, first.distance_m);
    const render::RenderView view = state.camera.View(320, 200);
    const Pose world_to_camera = view.T_camera_to_world.inverse();
    for (const Eigen::Vector3f& p : snap_->surfels.positions) {
        const Eigen::Vector3d c = world_to_camera * p.cast<double>();
        ASSERT_GT(c.z(), 0.0);
        const double u = view.intrinsics.fx * c.x() / c.z() + view.intrinsics.cx;
        const double v = view.intrinsics.fy * c.y() / c.z() + view.intrinsics.cy;
        ASSERT_TRUE(u >= 0.0 && u < 320.0 && v >= 0.0 && v < 200.0) << u << " " << v;
    }
}

TEST_F(ViewerGoldenTest, TheWholeWindowMatchesItsGolden) {
    ViewerState state;
    state.view.mode = ColorMode::kSemantic;
    state.view.selected = snap_->LargestSegment();
    const ColorImage window = RenderUiPicture(*snap_, state, 960, 600);
    GlTest::SetUp();
    ASSERT_EQ(window.width(), 960);
    ASSERT_EQ(window.height(), 600);
    // The 3D view shows the highlight; the panels are drawn (not the clear colour).
    const ViewerLayout layout = ComputeLayout(960, 600);
    int highlight = 0, panel_text = 0;
    for (int y = 0; y < layout.view_h; ++y) {
        for (int x = layout.view_x; x < layout.view_x + layout.view_w; ++x) {
            const Rgb8 c = window.at(x, y);
            highlight += (c.r > 60 && c.b > 60 && c.g < 20) ? 1 : 0;
        }
    }
    for (int y = 0; y < layout.height / 2; ++y) {
        for (int x = 0; x < layout.left_w; ++x) {
            const Rgb8 c = window.at(x, y);
            panel_text += (c.r > 200 && c.g > 200 && c.b > 200) ? 1 : 0;
        }
    }
    EXPECT_GT(highlight, 100);
    EXPECT_GT(panel_text, 300);
    const auto r = CompareWithGolden("viewer_ui", window, kViewSlack);
    EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace sgf::ui
