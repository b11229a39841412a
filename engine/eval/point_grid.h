#pragma once
/// A uniform hash grid over points for nearest-neighbour and radius queries (eval internal).

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace sgf::eval {

class PointGrid {
public:
    PointGrid(const std::vector<Eigen::Vector3f>& points, float cell_m)
        : points_(points), inv_cell_(1.0f / cell_m) {
        for (std::size_t i = 0; i < points.size(); ++i) cells_[Key(Cell(points[i]))].push_back(i);
    }

    /// Index of the nearest point within `radius_m` (<= cell size), or -1.
    long long Nearest(const Eigen::Vector3f& q, float radius_m) const {
        long long best = -1;
        float best_d2 = radius_m * radius_m;
        ForNeighbours(q, [&](std::size_t i) {
            const float d2 = (points_[i] - q).squaredNorm();
            if (d2 <= best_d2) best_d2 = d2, best = static_cast<long long>(i);
        });
        return best;
    }

    /// Calls fn(i) for every point within `radius_m` (<= cell size) of q.
    template <typename Fn>
    void ForWithin(const Eigen::Vector3f& q, float radius_m, Fn&& fn) const {
        const float r2 = radius_m * radius_m;
        ForNeighbours(q, [&](std::size_t i) {
            if ((points_[i] - q).squaredNorm() <= r2) fn(i);
        });
    }

private:
    Eigen::Vector3i Cell(const Eigen::Vector3f& p) const {
        return (p * inv_cell_).array().floor().cast<int>();
    }
    static std::int64_t Key(const Eigen::Vector3i& c) {
        return (static_cast<std::int64_t>(c.x() & 0x1FFFFF) << 42) |
               (static_cast<std::int64_t>(c.y() & 0x1FFFFF) << 21) |
               static_cast<std::int64_t>(c.z() & 0x1FFFFF);
    }
    template <typename Fn>
    void ForNeighbours(const Eigen::Vector3f& q, Fn&& fn) const {
        const Eigen::Vector3i c = Cell(q);
        for (int dz = -1; dz <= 1; ++dz) {
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = cells_.find(Key(c + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (std::size_t i : it->second) fn(i);
                }
            }
        }
    }

    const std::vector<Eigen::Vector3f>& points_;
    float inv_cell_;
    std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

}  // namespace sgf::eval
