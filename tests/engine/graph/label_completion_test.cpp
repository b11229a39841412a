// Label completion on hand-made surfel sets whose right answers are known.
#include "engine/graph/label_completion.h"

#include <gtest/gtest.h>

namespace sgf::graph {
namespace {

/// Surfels of one segment on a line along x, `step_m` apart from `x0_m`.
void AddLine(SegmentId segment, int count, float x0_m, float step_m, float y_m,
             std::vector<Eigen::Vector3f>* positions, std::vector<SegmentId>* segments) {
    for (int k = 0; k < count; ++k) {
        positions->emplace_back(x0_m + step_m * static_cast<float>(k), y_m, 0.0f);
        segments->push_back(segment);
    }
}

TEST(LabelCompletionTest, ASmallSegmentTakesTheLabelMostOfItsSurfelsFindNextToThem) {
    std::vector<Eigen::Vector3f> pos;
    std::vector<SegmentId> seg;
    // A table (segment 1, instance 1) from x = 0 to 0.99 m and a chair (segment 2, instance 2)
    // from 1.5 to 1.99 m, surfels 1 cm apart. Segment 7 (too small to predict) runs from 0.9 to
    // 1.55 m, 5 cm off their line. Within 0.1 m: the table reaches x <= 0.99 + 0.0866 m (18
    // surfels of segment 7), the chair x >= 1.5 - 0.0866 m (14); the 34 between vote for none.
    AddLine(SegmentId(1), 100, 0.0f, 0.01f, 0.0f, &pos, &seg);
    AddLine(SegmentId(2), 50, 1.5f, 0.01f, 0.0f, &pos, &seg);
    AddLine(SegmentId(7), 66, 0.9f, 0.01f, 0.05f, &pos, &seg);
    const std::map<SegmentId, SegmentLabel> labelled = {{SegmentId(1), {7, SegmentId(1)}},
                                                        {SegmentId(2), {4, SegmentId(2)}}};
    const auto out = CompleteLabels(pos, seg, labelled, 0.1f);
    ASSERT_EQ(out.size(), 1u);
    const CompletedLabel& c = out.at(SegmentId(7));
    EXPECT_EQ(c.class_id, 7);
    EXPECT_EQ(c.instance, SegmentId(1));
    EXPECT_EQ(c.source, SegmentId(1));
    const int table_votes = 18;
    EXPECT_NEAR(c.share, static_cast<float>(table_votes) / 66.0f, 1e-6f);
}

TEST(LabelCompletionTest, VotesCountPerInstanceAcrossItsSegments) {
    std::vector<Eigen::Vector3f> pos;
    std::vector<SegmentId> seg;
    // Two segments of one cabinet (instance 3) on either side of the open segment 9, and a
    // third segment of another instance taking more surfels than either alone.
    AddLine(SegmentId(3), 10, 0.0f, 0.01f, 0.0f, &pos, &seg);   // x 0 .. 0.09
    AddLine(SegmentId(4), 10, 0.0f, 0.01f, 0.2f, &pos, &seg);   // y 0.2
    AddLine(SegmentId(5), 10, 0.0f, 0.01f, -0.2f, &pos, &seg);  // y -0.2
    // Segment 9: 4 surfels next to segment 3 (y 0.05), 3 next to 4 (y 0.15), 5 next to 5.
    AddLine(SegmentId(9), 4, 0.0f, 0.01f, 0.05f, &pos, &seg);
    AddLine(SegmentId(9), 3, 0.0f, 0.01f, 0.15f, &pos, &seg);
    AddLine(SegmentId(9), 5, 0.0f, 0.01f, -0.15f, &pos, &seg);
    const std::map<SegmentId, SegmentLabel> labelled = {{SegmentId(3), {5, SegmentId(3)}},
                                                        {SegmentId(4), {5, SegmentId(3)}},
                                                        {SegmentId(5), {8, SegmentId(5)}}};
    const CompletedLabel c = CompleteLabels(pos, seg, labelled, 0.1f).at(SegmentId(9));
    // Instance 3 gets 4 + 3 = 7 votes against 5: it wins, and segment 3 gave most of them.
    EXPECT_EQ(c.instance, SegmentId(3));
    EXPECT_EQ(c.class_id, 5);
    EXPECT_EQ(c.source, SegmentId(3));
    EXPECT_NEAR(c.share, 7.0f / 12.0f, 1e-6f);
}

TEST(LabelCompletionTest, FarSegmentsUnlabelledSourcesAndNoSegmentStayOpen) {
    std::vector<Eigen::Vector3f> pos;
    std::vector<SegmentId> seg;
    AddLine(SegmentId(1), 10, 0.0f, 0.01f, 0.0f, &pos, &seg);
    AddLine(SegmentId(2), 10, 0.0f, 0.01f, 0.5f, &pos, &seg);   // 0.5 m away: out of reach
    AddLine(SegmentId(0), 10, 0.0f, 0.01f, 0.02f, &pos, &seg);  // surfels in no segment
    AddLine(SegmentId(3), 10, 0.0f, 0.01f, 0.6f, &pos, &seg);   // next to 2, which is open too
    const std::map<SegmentId, SegmentLabel> labelled = {{SegmentId(1), {2, SegmentId(1)}}};
    const auto out = CompleteLabels(pos, seg, labelled, 0.1f);
    EXPECT_TRUE(out.empty());  // one pass: an open segment passes nothing on
    // A labelled segment without a class gives nothing either.
    const std::map<SegmentId, SegmentLabel> classless = {{SegmentId(2), {-1, SegmentId(2)}}};
    EXPECT_TRUE(CompleteLabels(pos, seg, classless, 0.2f).empty());
    // Radius 0 turns it off; a wider radius reaches segment 2.
    EXPECT_TRUE(CompleteLabels(pos, seg, labelled, 0.0f).empty());
    const auto wide = CompleteLabels(pos, seg, labelled, 0.6f);
    ASSERT_EQ(wide.count(SegmentId(2)), 1u);
    EXPECT_EQ(wide.at(SegmentId(2)).class_id, 2);
    EXPECT_FLOAT_EQ(wide.at(SegmentId(2)).share, 1.0f);
}

TEST(LabelCompletionTest, ATieGoesToTheLowerInstance) {
    std::vector<Eigen::Vector3f> pos;
    std::vector<SegmentId> seg;
    AddLine(SegmentId(6), 5, 0.0f, 0.01f, 0.0f, &pos, &seg);
    AddLine(SegmentId(2), 5, 0.0f, 0.01f, 0.2f, &pos, &seg);
    AddLine(SegmentId(9), 5, 0.0f, 0.01f, 0.05f, &pos, &seg);  // nearer 6
    AddLine(SegmentId(9), 5, 0.0f, 0.01f, 0.15f, &pos, &seg);  // nearer 2
    const std::map<SegmentId, SegmentLabel> labelled = {{SegmentId(6), {1, SegmentId(6)}},
                                                        {SegmentId(2), {3, SegmentId(2)}}};
    const CompletedLabel c = CompleteLabels(pos, seg, labelled, 0.1f).at(SegmentId(9));
    EXPECT_EQ(c.instance, SegmentId(2));
    EXPECT_EQ(c.class_id, 3);
    EXPECT_FLOAT_EQ(c.share, 0.5f);
}

TEST(LabelCompletionTest, AWideScanGetsCoarserCellsAndTheSameAnswer) {
    // Open segments 300 m apart: the search grid over their box would need 6000^2 cells of
    // 5 cm, so its cells grow past the radius; the answers must not change.
    std::vector<Eigen::Vector3f> pos;
    std::vector<SegmentId> seg;
    AddLine(SegmentId(1), 20, 0.0f, 0.01f, 0.0f, &pos, &seg);
    AddLine(SegmentId(5), 10, 0.0f, 0.01f, 0.07f, &pos, &seg);  // next to 1
    AddLine(SegmentId(2), 20, 300.0f, 0.01f, 300.0f, &pos, &seg);
    AddLine(SegmentId(6), 10, 300.0f, 0.01f, 300.09f, &pos, &seg);  // next to 2
    AddLine(SegmentId(7), 10, 150.0f, 0.01f, 150.0f, &pos, &seg);   // next to nothing
    const std::map<SegmentId, SegmentLabel> labelled = {{SegmentId(1), {3, SegmentId(1)}},
                                                        {SegmentId(2), {9, SegmentId(2)}}};
    const auto out = CompleteLabels(pos, seg, labelled, 0.1f);
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out.at(SegmentId(5)).class_id, 3);
    EXPECT_FLOAT_EQ(out.at(SegmentId(5)).share, 1.0f);
    EXPECT_EQ(out.at(SegmentId(6)).class_id, 9);
    EXPECT_EQ(out.at(SegmentId(6)).source, SegmentId(2));
    EXPECT_EQ(out.count(SegmentId(7)), 0u);
    // 0.11 m off, segment 6 is just out of reach whatever the cell size.
    for (std::size_t i = 0; i < pos.size(); ++i) {
        if (seg[i] == SegmentId(6)) pos[i].y() = 300.11f;
    }
    EXPECT_EQ(CompleteLabels(pos, seg, labelled, 0.1f).count(SegmentId(6)), 0u);
}

}  // namespace
}  // namespace sgf::graph
