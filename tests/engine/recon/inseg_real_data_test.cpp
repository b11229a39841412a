// InSeg on the real 7-Scenes sample (50 raw Kinect v1 frames): counts and segment sizes.
#include <gtest/gtest.h>

#include "engine/io/frame_source.h"
#include "engine/recon/inseg.h"
#include "tests/support/fixtures.h"

namespace sgf::recon {
namespace {

TEST(InSegRealDataTest, RedKitchenSegmentsAreLarge) {
    const std::string path = test::SharedDataDir() + "/7scenes-redkitchen-50";
    auto source = io::OpenFrameSource(path);
    ASSERT_EQ(source->Size(), 50u);
    InSeg inseg;
    int added = 0, merged = 0;
    for (std::size_t i = 0; i < source->Size(); ++i) {
        inseg.ProcessFrame(source->Read(i));
        for (const SegmentEvent& e : inseg.events()) {
            added += e.type == SegmentEvent::Type::kAdded;
            merged += e.type == SegmentEvent::Type::kMerged;
        }
    }
    const SurfelMap& map = inseg.map();
    EXPECT_GT(map.size(), 30000u);
    EXPECT_LT(map.size(), 90000u);
    EXPECT_GT(map.StableCount(), map.size() * 8 / 10);
    EXPECT_GE(map.SegmentCount(), 15u);
    EXPECT_LE(map.SegmentCount(), 150u);
    EXPECT_GE(static_cast<std::size_t>(added - merged), map.SegmentCount());
    // The target: at least 70% of the stable surfels in segments of >= 512 surfels.
    std::size_t in_large = 0;
    int large_segments = 0;
    for (SegmentId id : map.SegmentIds()) large_segments += map.SegmentSurfelCount(id) >= 512;
    for (std::size_t i = 0; i < map.size(); ++i) {
        in_large += map.stable(i) && map.SegmentSurfelCount(map.label(i)) >= 512;
    }
    const double share = static_cast<double>(in_large) / static_cast<double>(map.StableCount());
    RecordProperty("share_512", std::to_string(share));
    EXPECT_GE(share, 0.70);
    EXPECT_GE(large_segments, 8);
}

}  // namespace
}  // namespace sgf::recon
