// LabelPropagator on hand-made frames: one surfel per pixel, regions given directly.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "engine/recon/label_propagation.h"
#include "engine/recon/surfel_map.h"

namespace sgf::recon {
namespace {

constexpr int kW = 20, kH = 10;  // left half: columns 0-11 (120 px); right: 12-19 (80 px)

bool Right(int x) { return x >= 12; }

// A label seen as one surface splits: the frame's edges now cut it into a bigger left region,
// which keeps the label, and a right one, which must start a new segment. The right surfels'
// label confidences are staggered (1..10), as when they were confirmed over different frames,
// so a few of them give up the old label in every frame.
struct SplitScene {
    SurfelMap map;
    PixelSurfels pixels;
    Image<int> regions{kW, kH};
    SegmentId old_label;

    SplitScene() {
        pixels.surfel = Image<std::int32_t>(kW, kH);
        pixels.is_new = Image<std::uint8_t>(kW, kH);
        pixels.covered = Image<std::uint8_t>(kW, kH);
        old_label = map.NewSegment();
        for (int y = 0; y < kH; ++y) {
            for (int x = 0; x < kW; ++x) {
                Surfel s;
                s.position = Eigen::Vector3f(0.01f * x, 0.01f * y, 1.0f);
                const std::uint32_t i = map.Add(s);
                map.SetLabel(i, old_label,
                             Right(x) ? 1.0f + static_cast<float>((x + y) % 10) : 10.0f);
                pixels.surfel.at(x, y) = static_cast<std::int32_t>(i);
                pixels.is_new.at(x, y) = 0;
                regions.at(x, y) = Right(x) ? 2 : 1;
            }
        }
    }

    // Labels of the right half's surfels, with their counts.
    std::map<std::int32_t, int> RightLabels() const {
        std::map<std::int32_t, int> out;
        for (int y = 0; y < kH; ++y) {
            for (int x = 12; x < kW; ++x) {
                ++out[map.label(static_cast<std::size_t>(pixels.surfel.at(x, y))).value()];
            }
        }
        return out;
    }
};

PropagationParams SplitParams(int young_segment_frames) {
    PropagationParams p;
    p.new_segment_px_min = 20;
    p.split_region_px_min = 50;
    p.young_segment_frames = young_segment_frames;
    return p;
}

// With young_segment_frames on, the right region keeps the segment it started: the surfels that
// give up the old label all go to it, and its id stays. Off, the region starts another segment
// in each frame until one is big enough to qualify as its label (30 % of the region): each new
// one takes over the surfels of the one before, which is removed again. Either way the old
// label, most of which is in the left region, cannot merge with the right one, so its surfels
// there do not wait for a merge vote: by frame 10 (the highest confidence) all have moved.
TEST(LabelPropagationTest, ARegionSplittingOffContinuesTheSegmentItStarted) {
    for (int young : {30, 0}) {
        SCOPED_TRACE("young_segment_frames " + std::to_string(young));
        SplitScene scene;
        LabelPropagator propagator(SplitParams(young));
        Image<int> ids;
        int added = 0, removed = 0, created = 0;
        std::set<std::int32_t> new_labels;  // right-half labels other than the old one, any frame
        for (int f = 1; f <= 12; ++f) {
            std::vector<SegmentEvent> events;
            const PropagationStats stats =
                propagator.Process(scene.regions, 2, scene.pixels, f, &scene.map, &events, &ids);
            created += stats.new_segments;
            for (const SegmentEvent& e : events) {
                added += e.type == SegmentEvent::Type::kAdded;
                removed += e.type == SegmentEvent::Type::kRemoved;
            }
            for (const auto& [label, n] : scene.RightLabels()) {
                if (label != scene.old_label.value()) new_labels.insert(label);
            }
        }
        std::map<std::int32_t, int> right = scene.RightLabels();
        right.erase(scene.old_label.value());
        ASSERT_EQ(right.size(), 1u);
        EXPECT_EQ(right.begin()->second, 80) << "every right surfel left the old label";
        if (young > 0) {
            EXPECT_EQ(created, 1);
            EXPECT_EQ(added, 1);
            EXPECT_EQ(removed, 0);
            EXPECT_EQ(new_labels.size(), 1u);
        } else {
            EXPECT_GE(created, 3);
            EXPECT_EQ(added, created);
            EXPECT_EQ(removed, created - 1);
            EXPECT_EQ(new_labels.size(), static_cast<std::size_t>(created));
        }
        EXPECT_EQ(scene.map.SegmentSurfelCount(scene.old_label), 120);
    }
}

}  // namespace
}  // namespace sgf::recon
