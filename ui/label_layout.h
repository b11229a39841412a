#pragma once
/// Placement of text labels on a 2D canvas (the graph panel's edge labels): each label is moved
/// inside the canvas, and one that would overlap a label placed before it is left out, so that
/// what is drawn can be read. Labels are given in priority order.

#include <algorithm>
#include <vector>

namespace sgf::ui {

/// An axis-aligned box in pixels: top-left corner and size.
struct LabelBox {
    float x = 0.0f, y = 0.0f, w = 0.0f, h = 0.0f;
    bool Overlaps(const LabelBox& o) const {
        return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h;
    }
};

/// Moves each box of `boxes` (in priority order) inside `bounds` (a box larger than the label
/// keeps its left or top edge on the bounds') and returns, per box, whether it is drawn: it is
/// when it overlaps no box drawn before it.
inline std::vector<bool> PlaceLabels(std::vector<LabelBox>* boxes, const LabelBox& bounds) {
    std::vector<bool> drawn(boxes->size(), false);
    std::vector<LabelBox> placed;
    for (std::size_t i = 0; i < boxes->size(); ++i) {
        LabelBox& b = (*boxes)[i];
        b.x = std::max(bounds.x, std::min(b.x, bounds.x + bounds.w - b.w));
        b.y = std::max(bounds.y, std::min(b.y, bounds.y + bounds.h - b.h));
        const bool free = std::none_of(placed.begin(), placed.end(),
                                       [&](const LabelBox& p) { return p.Overlaps(b); });
        if (!free) continue;
        drawn[i] = true;
        placed.push_back(b);
    }
    return drawn;
}

}  // namespace sgf::ui
