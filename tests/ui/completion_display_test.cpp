// How the viewer shows a segment labelled by completion (too small for the network): class and
// instance colours like a predicted one, grey where only the network's belief could say
// something, and an inspector that names where the label came from.
#include <gtest/gtest.h>

#include <memory>

#include <nlohmann/json.hpp>

#include "engine/io/label_set.h"
#include "tests/ui/viewer_scene.h"
#include "ui/panels.h"
#include "ui/scene_view.h"
#include "ui/viewer_frame.h"

namespace sgf::ui {
namespace {

TEST(CompletionDisplayTest, ACompletedSegmentShowsItsClassButNoConfidence) {
    // The viewer scene with predictions, and one of its unpredicted segments marked as
    // completed from its first predicted one.
    auto snap = std::make_shared<pipeline::SceneSnapshot>(*sgf::testing::ViewerTestSnapshot());
    pipeline::SnapshotSegment* open = nullptr;
    const pipeline::SnapshotSegment* source = nullptr;
    for (auto& [id, s] : snap->segments) {
        if (!s.predicted && open == nullptr) open = &s;
        if (s.predicted && source == nullptr) source = &s;
    }
    ASSERT_NE(open, nullptr) << "the viewer scene has segments too small for the network";
    ASSERT_NE(source, nullptr);
    const SegmentId id = open->properties.id;
    std::size_t surfel = snap->surfels.size();
    for (std::size_t i = 0; i < snap->surfels.size(); ++i) {
        if (snap->surfels.segments[i] == id) surfel = i;
    }
    ASSERT_LT(surfel, snap->surfels.size());
    // Before: grey in the semantic mode.
    const Rgb8 grey = SurfelColor(*snap, surfel, ColorMode::kConfidence);
    EXPECT_EQ(SurfelColor(*snap, surfel, ColorMode::kSemantic), grey);
    const int cls = source->class_id;
    open->completed = true;
    open->class_id = cls;
    open->instance = source->instance;
    open->completed_from = source->properties.id;
    open->completed_share = 0.75f;
    EXPECT_EQ(SurfelColor(*snap, surfel, ColorMode::kSemantic), io::ClassColor(cls));
    EXPECT_NE(SurfelColor(*snap, surfel, ColorMode::kSemantic), grey);
    // Its instance colour is that of the segment it joined.
    for (std::size_t i = 0; i < snap->surfels.size(); ++i) {
        if (snap->surfels.segments[i] != source->properties.id) continue;
        EXPECT_EQ(SurfelColor(*snap, surfel, ColorMode::kInstance),
                  SurfelColor(*snap, i, ColorMode::kInstance));
        break;
    }
    // The network has no belief about it.
    EXPECT_EQ(SurfelColor(*snap, surfel, ColorMode::kConfidence), grey);
    EXPECT_EQ(SurfelColor(*snap, surfel, ColorMode::kEntropy), grey);
    const auto node = InspectNode(*snap, id, 0.5f);
    ASSERT_TRUE(node.has_value());
    EXPECT_TRUE(node->completed);
    EXPECT_FALSE(node->predicted);
    EXPECT_EQ(node->completed_from, source->properties.id);
    ViewerState state;
    state.view.selected = id;
    const nlohmann::json j = nlohmann::json::parse(SelectionJson(state, *snap));
    EXPECT_EQ(j.at("selected").at("label_source"), "completion");
    EXPECT_EQ(j.at("selected").at("instance").get<long long>(), source->instance.value());
}

}  // namespace
}  // namespace sgf::ui
