// Edge labels of the graph panel: moved inside the canvas, none drawn over another.
#include <gtest/gtest.h>

#include "ui/label_layout.h"

namespace sgf::testing {
namespace {

using ui::LabelBox;

TEST(LabelLayoutTest, LabelsAreMovedInsideTheCanvas) {
    const LabelBox canvas{100, 50, 300, 200};
    std::vector<LabelBox> boxes = {{380, 60, 60, 12}, {90, 245, 40, 12}, {150, 100, 40, 12}};
    const std::vector<bool> drawn = ui::PlaceLabels(&boxes, canvas);
    ASSERT_EQ(drawn, (std::vector<bool>{true, true, true}));
    EXPECT_FLOAT_EQ(boxes[0].x, 340);  // right edge on the canvas' right edge
    EXPECT_FLOAT_EQ(boxes[0].y, 60);
    EXPECT_FLOAT_EQ(boxes[1].x, 100);
    EXPECT_FLOAT_EQ(boxes[1].y, 238);  // bottom edge on the canvas' bottom edge
    EXPECT_FLOAT_EQ(boxes[2].x, 150);  // inside: unmoved
    EXPECT_FLOAT_EQ(boxes[2].y, 100);
}

TEST(LabelLayoutTest, ALabelOverAnEarlierOneIsLeftOut) {
    const LabelBox canvas{0, 0, 500, 500};
    // The second overlaps the first; the third overlaps only the second, which is not drawn;
    // the fourth touches the first's right edge without overlapping it.
    std::vector<LabelBox> boxes = {
        {100, 100, 80, 12}, {150, 105, 80, 12}, {220, 110, 80, 12}, {180, 100, 30, 12}};
    const std::vector<bool> drawn = ui::PlaceLabels(&boxes, canvas);
    EXPECT_EQ(drawn, (std::vector<bool>{true, false, true, true}));
}

TEST(LabelLayoutTest, PriorityDecidesWhichOfTwoIsDrawn) {
    const LabelBox canvas{0, 0, 500, 500};
    std::vector<LabelBox> selected_first = {{10, 10, 50, 12}, {20, 12, 50, 12}};
    EXPECT_EQ(ui::PlaceLabels(&selected_first, canvas), (std::vector<bool>{true, false}));
    std::vector<LabelBox> other_first = {{20, 12, 50, 12}, {10, 10, 50, 12}};
    EXPECT_EQ(ui::PlaceLabels(&other_first, canvas), (std::vector<bool>{true, false}));
}

TEST(LabelLayoutTest, ALabelWiderThanTheCanvasKeepsItsLeftEdgeOnIt) {
    const LabelBox canvas{10, 10, 40, 40};
    std::vector<LabelBox> boxes = {{0, 0, 100, 12}};
    ASSERT_EQ(ui::PlaceLabels(&boxes, canvas), (std::vector<bool>{true}));
    EXPECT_FLOAT_EQ(boxes[0].x, 10);
    EXPECT_FLOAT_EQ(boxes[0].y, 10);
}

}  // namespace
}  // namespace sgf::testing
