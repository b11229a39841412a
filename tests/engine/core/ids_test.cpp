#include "engine/core/ids.h"

#include <sstream>
#include <type_traits>
#include <unordered_set>

#include <gtest/gtest.h>

namespace sgf {
namespace {

TEST(StrongIdTest, ValueAndComparisons) {
    const FrameIndex a(3), b(7), c(3);
    EXPECT_EQ(a.value(), 3);
    EXPECT_TRUE(a == c);
    EXPECT_TRUE(a != b);
    EXPECT_TRUE(a < b);
    EXPECT_TRUE(a <= c);
    EXPECT_TRUE(b > a);
    EXPECT_TRUE(b >= a);
    EXPECT_FALSE(b < a);
    EXPECT_EQ(FrameIndex().value(), 0);
}

TEST(StrongIdTest, DistinctTypesDoNotConvert) {
    static_assert(!std::is_convertible_v<SegmentId, FrameIndex>);
    static_assert(!std::is_convertible_v<std::int64_t, SegmentId>);  // explicit constructor
    static_assert(!std::is_same_v<NodeId, InstanceId>);
    SUCCEED();
}

TEST(StrongIdTest, HashAndStream) {
    std::unordered_set<SegmentId> set{SegmentId(1), SegmentId(2), SegmentId(1)};
    EXPECT_EQ(set.size(), 2u);
    EXPECT_EQ(set.count(SegmentId(2)), 1u);
    std::ostringstream s;
    s << NodeId(42);
    EXPECT_EQ(s.str(), "42");
}

}  // namespace
}  // namespace sgf
