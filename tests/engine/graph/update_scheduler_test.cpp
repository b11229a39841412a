#include "engine/graph/update_scheduler.h"

#include <gtest/gtest.h>

namespace sgf::graph {
namespace {

const SegmentId kA(1), kB(2);

TEST(UpdateSchedulerTest, MinimumSurfels) {
    UpdateScheduler s;
    s.Track(kA, 511);
    s.Track(kB, 512);
    EXPECT_FALSE(s.IsDue(kA, 0));
    EXPECT_TRUE(s.IsDue(kB, 0));
    EXPECT_EQ(s.Due(0), std::vector<SegmentId>{kB});
    s.Track(kA, 600);
    EXPECT_EQ(s.Due(0), (std::vector<SegmentId>{kA, kB}));
}

TEST(UpdateSchedulerTest, TenPercentChange) {
    UpdateScheduler s;
    s.Track(kA, 1000);
    s.MarkFed({kA}, 5);
    EXPECT_EQ(s.LastFed(kA), 5);
    EXPECT_FALSE(s.IsDue(kA, 6));
    s.Track(kA, 1099);
    EXPECT_FALSE(s.IsDue(kA, 6));
    s.Track(kA, 1100);
    EXPECT_TRUE(s.IsDue(kA, 6));
    s.Track(kA, 901);
    EXPECT_FALSE(s.IsDue(kA, 6));
    s.Track(kA, 900);  // shrinking by 10% counts too
    EXPECT_TRUE(s.IsDue(kA, 6));
    s.MarkFed({kA}, 6);
    EXPECT_FALSE(s.IsDue(kA, 7));
    s.Track(kA, 500);  // below the minimum: never due
    EXPECT_FALSE(s.IsDue(kA, 7));
}

TEST(UpdateSchedulerTest, SixtyFrameTimeout) {
    UpdateScheduler s;
    s.Track(kA, 2000);
    s.MarkFed({kA, SegmentId(99)}, 10);  // unknown ids are ignored
    EXPECT_EQ(s.LastFed(SegmentId(99)), -1);
    EXPECT_FALSE(s.IsDue(kA, 69));
    EXPECT_TRUE(s.IsDue(kA, 70));
    s.Forget(kA);
    EXPECT_FALSE(s.IsDue(kA, 1000));
    GraphParams p;
    p.refeed_timeout_frames = 5;
    UpdateScheduler t(p);
    t.Track(kA, 2000);
    t.MarkFed({kA}, 0);
    EXPECT_FALSE(t.IsDue(kA, 4));
    EXPECT_TRUE(t.IsDue(kA, 5));
}

}  // namespace
}  // namespace sgf::graph
