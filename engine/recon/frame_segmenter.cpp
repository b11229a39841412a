#include "engine/recon/frame_segmenter.h"

#include <algorithm>
#include <cmath>

namespace sgf::recon {

namespace {

constexpr int kDx4[4] = {1, -1, 0, 0};
constexpr int kDy4[4] = {0, 0, 1, -1};
constexpr int kDx8[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy8[8] = {0, 0, 1, -1, 1, -1, 1, -1};

int ColorDistance2(Rgb8 a, Rgb8 b) {
    const int dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
    return dr * dr + dg * dg + db * db;
}

// Squared colour threshold in integer units; 0 turns the colour test off.
int ColorMax2(float color_step_max) {
    if (color_step_max <= 0.0f) return 0;
    return std::max(1, static_cast<int>(std::floor(color_step_max * color_step_max)));
}

// Depth-first flood fill from `seed` over the n neighbours (dx, dy) of a w x h image: marks
// every pixel it reaches with `id` in `mark`, calls visit(p) once for each, and steps from p to
// a neighbour q when joins(p, q). Returns the number of pixels reached.
template <typename Joins, typename Visit>
int FloodFill(int seed, int w, int h, int n, const int* dx, const int* dy, int id, int* mark,
              std::vector<int>& stack, Joins&& joins, Visit&& visit) {
    int size = 0;
    stack.clear();
    stack.push_back(seed);
    mark[seed] = id;
    while (!stack.empty()) {
        const int p = stack.back();
        stack.pop_back();
        ++size;
        visit(p);
        const int px = p % w, py = p / w;
        for (int k = 0; k < n; ++k) {
            const int qx = px + dx[k], qy = py + dy[k];
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const int q = qy * w + qx;
            if (!joins(p, q)) continue;
            mark[q] = id;
            stack.push_back(q);
        }
    }
    return size;
}

}  // namespace

int FrameSegmenter::Segment(const FrameGeometry& g, Image<int>* labels) {
    SGF_ASSERT(params_.min_region_px >= 1 && params_.edge_fill_iterations >= 0);
    ComputeEdges(g);
    int regions = GrowRegions(g, labels);
    if (ColorParts()) regions = SplitByColor(g, labels, regions);
    FillEdges(g, labels);
    return regions;
}

// ---------------------------------------------------------------------------------------------
// Edges
// ---------------------------------------------------------------------------------------------

// With normals facing the camera, a neighbour in front of the tangent plane ((v_j - v_i).n_i > 0)
// lies on a concave fold (floor meeting a wall, an object standing on a table): such folds are
// boundaries as soon as the normals differ. Convex folds (box edges, seen from outside) bound
// parts of one object and are only cut below convex_normal_dot_min.
void FrameSegmenter::ComputeEdges(const FrameGeometry& g) {
    const int w = g.width(), h = g.height();
    if (edges_.width() != w || edges_.height() != h) edges_ = Image<std::uint8_t>(w, h);
    const float dot_min = g.level <= 1 ? params_.normal_dot_min_fine : params_.normal_dot_min;
    const int nn = params_.eight_connected ? 8 : 4;
    const int* ddx = params_.eight_connected ? kDx8 : kDx4;
    const int* ddy = params_.eight_connected ? kDy8 : kDy4;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            std::uint8_t edge = 1;
            if (g.Usable(i)) {
                edge = 0;
                const float zi = g.depth_m.data()[i];
                const Eigen::Vector3f& vi = g.vertex_camera.data()[i];
                const Eigen::Vector3f& ni = g.normal_camera.data()[i];
                const float plane_tol = params_.plane_dist_rel * zi * zi;
                const float concave_tol = params_.concavity_tolerance_rel * zi;
                for (int k = 0; k < nn && !edge; ++k) {
                    const int xj = x + ddx[k], yj = y + ddy[k];
                    if (xj < 0 || yj < 0 || xj >= w || yj >= h) continue;
                    const std::size_t j = static_cast<std::size_t>(yj) * w + xj;
                    const float zj = g.depth_m.data()[j];
                    if (zj <= 0.0f) continue;
                    if (std::abs(zj - zi) > params_.depth_jump_rel * zi) {
                        edge = 1;
                        break;
                    }
                    const Eigen::Vector3f dv = g.vertex_camera.data()[j] - vi;
                    const Eigen::Vector3f& nj = g.normal_camera.data()[j];
                    const float d = std::max(std::abs(dv.dot(ni)), std::abs(dv.dot(nj)));
                    if (d > plane_tol) {
                        edge = 1;
                        break;
                    }
                    if (nj.squaredNorm() == 0.0f) continue;
                    const float dot = ni.dot(nj);
                    const float concavity = (nj - ni).dot(dv);
                    edge = concavity < -concave_tol ? dot < dot_min
                                                    : dot < params_.convex_normal_dot_min;
                }
            }
            edges_.data()[i] = edge;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Regions
// ---------------------------------------------------------------------------------------------

// Regions grow over 4 (or 8) neighbours that are not edge pixels. With color_step_max, growth
// also stops between two neighbours whose colours differ by more than it: a colour step cuts
// a region only where it closes a contour (a window in its wall, a cushion on its sofa), while
// shading, texture and sensor noise, which rarely close one, leave the region whole. Unlike an
// edge pixel, a colour step takes no pixels off either side; only specks that differ from all
// their neighbours end up as regions below min_region_px.

int FrameSegmenter::GrowRegions(const FrameGeometry& g, Image<int>* labels) {
    const int w = g.width(), h = g.height();
    if (labels->width() != w || labels->height() != h) *labels = Image<int>(w, h);
    std::fill(labels->pixels().begin(), labels->pixels().end(), 0);
    const int nn = params_.eight_connected ? 8 : 4;
    const int* ddx = params_.eight_connected ? kDx8 : kDx4;
    const int* ddy = params_.eight_connected ? kDy8 : kDy4;
    int* lab = labels->data();
    const std::uint8_t* edge = edges_.data();
    region_sizes_.assign(1, 0);
    int next = 1;
    const Rgb8* color = g.color.data();
    const bool has_color = g.color.width() == w && g.color.height() == h;
    const int color_max2 = has_color && !ColorParts() ? ColorMax2(params_.color_step_max) : 0;
    const auto joins = [&](int p, int q) {
        if (edge[q] || lab[q] != 0) return false;
        return color_max2 == 0 || ColorDistance2(color[p], color[q]) <= color_max2;
    };
    for (int seed = 0; seed < w * h; ++seed) {
        if (edge[seed] || lab[seed] != 0) continue;
        region_sizes_.push_back(
            FloodFill(seed, w, h, nn, ddx, ddy, next, lab, stack_, joins, [](int) {}));
        ++next;
    }
    // Relabel: small regions become 0, the others 1..N in order of discovery.
    remap_.assign(region_sizes_.size(), 0);
    int kept = 0;
    for (std::size_t r = 1; r < region_sizes_.size(); ++r) {
        if (region_sizes_[r] >= params_.min_region_px) {
            remap_[r] = ++kept;
            region_sizes_[static_cast<std::size_t>(kept)] = region_sizes_[r];
        }
    }
    region_sizes_.resize(static_cast<std::size_t>(kept) + 1);
    for (int i = 0; i < w * h; ++i) lab[i] = remap_[static_cast<std::size_t>(lab[i])];
    return kept;
}

// Colour parts. Pixel-to-pixel colour steps also cut textured surfaces (wood grain, printed
// fabric, reflections) wherever their contours close. Here a geometric region is first cut into
// pieces at every colour step; pieces of at least color_part_px_min pixels are parts, and parts
// whose mean colours lie within color_part_mean_min of a larger part's group join it (a wall on
// both sides of a window frame stays one). A region with one group stays whole. Otherwise every
// pixel takes the group of the nearest part pixel (breadth first inside the region, ignoring
// colour), so texture specks and thin colour bands go back to a part instead of becoming holes.
int FrameSegmenter::SplitByColor(const FrameGeometry& g, Image<int>* labels, int regions) {
    const int w = g.width(), h = g.height();
    if (g.color.width() != w || g.color.height() != h) return regions;
    const int color_max2 = ColorMax2(params_.color_step_max);
    const float mean_min2 = params_.color_part_mean_min * params_.color_part_mean_min;
    int* lab = labels->data();
    const Rgb8* color = g.color.data();
    // Pieces: 4-connected pixels of one region without a colour step between them.
    piece_.assign(static_cast<std::size_t>(w) * h, -1);
    struct Piece {
        int region = 0, size = 0, group = -1;
        double r = 0, g = 0, b = 0;
    };
    std::vector<Piece> pieces;
    for (int seed = 0; seed < w * h; ++seed) {
        if (lab[seed] == 0 || piece_[static_cast<std::size_t>(seed)] >= 0) continue;
        // A region under two parts' size cannot split; its pixels need no pieces.
        if (region_sizes_[static_cast<std::size_t>(lab[seed])] < 2 * params_.color_part_px_min)
            continue;
        Piece pc;
        pc.region = lab[seed];
        const auto joins = [&](int p, int q) {
            return lab[q] == pc.region && piece_[static_cast<std::size_t>(q)] < 0 &&
                   ColorDistance2(color[p], color[q]) <= color_max2;
        };
        const auto add_colour = [&](int p) {
            pc.r += color[p].r, pc.g += color[p].g, pc.b += color[p].b;
        };
        pc.size = FloodFill(seed, w, h, 4, kDx4, kDy4, static_cast<int>(pieces.size()),
                            piece_.data(), stack_, joins, add_colour);
        pieces.push_back(pc);
    }
    // Parts, largest first, grouped per region by mean colour.
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
        if (pieces[static_cast<std::size_t>(i)].size >= params_.color_part_px_min)
            order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return pieces[static_cast<std::size_t>(a)].size > pieces[static_cast<std::size_t>(b)].size;
    });
    struct Group {
        int region = 0;
        double n = 0, r = 0, g = 0, b = 0;
    };
    std::vector<Group> groups;
    std::vector<int> groups_of_region(static_cast<std::size_t>(regions) + 1, 0);
    for (const int i : order) {
        Piece& pc = pieces[static_cast<std::size_t>(i)];
        const double r = pc.r / pc.size, gg = pc.g / pc.size, b = pc.b / pc.size;
        for (std::size_t k = 0; k < groups.size() && pc.group < 0; ++k) {
            const Group& gr = groups[k];
            if (gr.region != pc.region) continue;
            const double dr = gr.r / gr.n - r, dg = gr.g / gr.n - gg, db = gr.b / gr.n - b;
            if (dr * dr + dg * dg + db * db < mean_min2) pc.group = static_cast<int>(k);
        }
        if (pc.group < 0) {
            pc.group = static_cast<int>(groups.size());
            groups.push_back({pc.region});
            ++groups_of_region[static_cast<std::size_t>(pc.region)];
        }
        Group& gr = groups[static_cast<std::size_t>(pc.group)];
        gr.n += pc.size, gr.r += pc.r, gr.g += pc.g, gr.b += pc.b;
    }
    // Regions with two or more groups: every pixel takes the nearest part pixel's group.
    group_of_.assign(static_cast<std::size_t>(w) * h, -1);
    queue_.clear();
    for (int i = 0; i < w * h; ++i) {
        if (lab[i] == 0 || groups_of_region[static_cast<std::size_t>(lab[i])] < 2) continue;
        const int grp = pieces[static_cast<std::size_t>(piece_[static_cast<std::size_t>(i)])].group;
        if (grp < 0) continue;
        group_of_[static_cast<std::size_t>(i)] = grp;
        queue_.push_back(i);
    }
    if (queue_.empty()) return regions;
    for (std::size_t head = 0; head < queue_.size(); ++head) {
        const int p = queue_[head];
        const int px = p % w, py = p / w;
        for (int k = 0; k < 4; ++k) {
            const int qx = px + kDx4[k], qy = py + kDy4[k];
            if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
            const int q = qy * w + qx;
            if (lab[q] != lab[p] || group_of_[static_cast<std::size_t>(q)] >= 0) continue;
            group_of_[static_cast<std::size_t>(q)] = group_of_[static_cast<std::size_t>(p)];
            queue_.push_back(q);
        }
    }
    // The first group of a region keeps its label; each other group becomes a new region.
    std::vector<int> group_label(groups.size(), 0);
    std::vector<char> region_kept(static_cast<std::size_t>(regions) + 1, 0);
    int next = regions;
    for (std::size_t k = 0; k < groups.size(); ++k) {
        const auto r = static_cast<std::size_t>(groups[k].region);
        if (groups_of_region[r] < 2) continue;
        if (!region_kept[r]) {
            region_kept[r] = 1;
            group_label[k] = groups[k].region;
        } else {
            group_label[k] = ++next;
        }
    }
    region_sizes_.assign(static_cast<std::size_t>(next) + 1, 0);
    for (int i = 0; i < w * h; ++i) {
        const int grp = group_of_[static_cast<std::size_t>(i)];
        if (grp >= 0) lab[i] = group_label[static_cast<std::size_t>(grp)];
        ++region_sizes_[static_cast<std::size_t>(lab[i])];
    }
    region_sizes_[0] = 0;
    return next;
}

// Edge pixels would otherwise leave a gap of unlabelled surfels along every boundary. Each pass
// gives an edge pixel the region of the adjacent labelled pixel nearest in depth (within the
// depth-jump tolerance), reading the previous pass so regions grow by one pixel per pass. With
// edge_fill_on_plane the pixel must also lie on that neighbour's tangent plane (the edge test's
// plane tolerance): the rim of a small object in front of a wall or a shelf back stays off the
// wall's region instead of joining it across the depth step.
void FrameSegmenter::FillEdges(const FrameGeometry& g, Image<int>* labels) {
    const int w = g.width(), h = g.height();
    int* lab = labels->data();
    const float* depth = g.depth_m.data();
    const Eigen::Vector3f* vertex = g.vertex_camera.data();
    const Eigen::Vector3f* normal = g.normal_camera.data();
    for (int it = 0; it < params_.edge_fill_iterations; ++it) {
        scratch_ = *labels;
        const int* prev = scratch_.data();
        int changed = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const int i = y * w + x;
                if (!edges_.data()[i] || prev[i] != 0 || depth[i] <= 0.0f) continue;
                const float tol = params_.depth_jump_rel * depth[i];
                const float plane_tol = params_.plane_dist_rel * depth[i] * depth[i];
                float best = tol;
                int best_label = 0;
                for (int k = 0; k < 4; ++k) {
                    const int xj = x + kDx4[k], yj = y + kDy4[k];
                    if (xj < 0 || yj < 0 || xj >= w || yj >= h) continue;
                    const int j = yj * w + xj;
                    if (params_.edge_fill_on_plane &&
                        (normal[j].squaredNorm() == 0.0f ||
                         std::abs((vertex[i] - vertex[j]).dot(normal[j])) > plane_tol))
                        continue;
                    const float dz = std::abs(depth[j] - depth[i]);
                    if (prev[j] == 0) continue;
                    if (dz <= best) best = dz, best_label = prev[j];
                }
                if (best_label != 0) {
                    lab[i] = best_label;
                    ++region_sizes_[static_cast<std::size_t>(best_label)];
                    ++changed;
                }
            }
        }
        if (changed == 0) break;
    }
}

}  // namespace sgf::recon
