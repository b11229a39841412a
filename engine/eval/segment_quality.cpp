#include "engine/eval/segment_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "engine/core/error.h"
#include "engine/eval/point_grid.h"

namespace sgf::eval {

SegmentQuality EvaluateSegments(const GtSurface& gt, const std::vector<Eigen::Vector3f>& positions,
                                const std::vector<std::int64_t>& segment,
                                const SegmentQualityParams& params) {
    SGF_ASSERT(positions.size() == segment.size());
    SegmentQuality q;
    const float cell = std::max(params.assign_distance_m, params.coverage_radius_m);
    const PointGrid gt_grid(gt.points, cell);

    // Instance histogram per segment, from each surfel's nearest GT sample.
    std::map<std::int64_t, std::map<std::uint32_t, std::size_t>> histogram;
    std::size_t unassigned = 0;
    for (std::size_t i = 0; i < positions.size(); ++i) {
        if (segment[i] <= 0) {
            ++q.unlabelled;
            continue;
        }
        ++q.surfels;
        const long long nearest = gt_grid.Nearest(positions[i], params.assign_distance_m);
        if (nearest < 0) {
            ++unassigned;
            continue;
        }
        ++histogram[segment[i]][gt.instance[static_cast<std::size_t>(nearest)]];
    }
    std::size_t assigned = 0, majority_sum = 0, matched = 0, under = 0;
    for (const auto& [seg, counts] : histogram) {
        std::size_t total = 0, first = 0, second = 0;
        for (const auto& [instance, n] : counts) {
            total += n;
            if (n > first) {
                second = first, first = n;
            } else if (n > second) {
                second = n;
            }
        }
        assigned += total;
        majority_sum += first;
        if (second > params.second_instance_share * total) {
            ++under;
            MixedSegment m{seg, total, {}};
            for (const auto& [instance, n] : counts) {
                const int cls =
                    instance < gt.instance_class.size() ? gt.instance_class[instance] : 0;
                m.instances.push_back({instance, cls, n});
            }
            std::stable_sort(m.instances.begin(), m.instances.end(),
                             [](const auto& a, const auto& b) { return a.surfels > b.surfels; });
            q.mixed.push_back(std::move(m));
        }
        if (first >= params.match_min_share * total &&
            second <= params.match_max_other_share * total) {
            matched += total;
        }
    }
    q.segments = histogram.size();
    q.purity = assigned ? static_cast<double>(majority_sum) / assigned : 0.0;
    q.undersegmentation = q.segments ? static_cast<double>(under) / q.segments : 0.0;
    q.matched_surfel_share = assigned ? static_cast<double>(matched) / assigned : 0.0;
    q.unassigned_share = q.surfels ? static_cast<double>(unassigned) / q.surfels : 0.0;
    q.unlabelled_share =
        positions.empty() ? 0.0 : static_cast<double>(q.unlabelled) / positions.size();

    // Coverage: visible GT samples with a surfel nearby, per instance.
    std::vector<std::uint8_t> covered(gt.size(), 0);
    const PointGrid surfel_grid(positions, cell);
    for (std::size_t s = 0; s < gt.size(); ++s) {
        if (!gt.visible[s]) continue;
        surfel_grid.ForWithin(gt.points[s], params.coverage_radius_m,
                              [&](std::size_t) { covered[s] = 1; });
    }
    std::map<std::uint32_t, InstanceCoverage> per_instance;
    for (std::size_t s = 0; s < gt.size(); ++s) {
        if (!gt.visible[s]) continue;
        InstanceCoverage& c = per_instance[gt.instance[s]];
        c.instance = gt.instance[s];
        c.class_id =
            gt.instance[s] < gt.instance_class.size() ? gt.instance_class[gt.instance[s]] : 0;
        ++c.visible_samples;
        c.covered_samples += covered[s];
    }
    double coverage_sum = 0.0;
    for (const auto& [id, c] : per_instance) {
        q.instances.push_back(c);
        coverage_sum += static_cast<double>(c.covered_samples) / c.visible_samples;
    }
    q.coverage = q.instances.empty() ? 0.0 : coverage_sum / q.instances.size();
    return q;
}

SegmentQuality Combine(const std::vector<SegmentQuality>& scenes) {
    SegmentQuality all;
    double purity = 0, matched = 0, under = 0, coverage = 0, unassigned = 0;
    double assigned_surfels = 0;
    for (const SegmentQuality& s : scenes) {
        const double assigned = static_cast<double>(s.surfels) * (1.0 - s.unassigned_share);
        assigned_surfels += assigned;
        purity += s.purity * assigned;
        matched += s.matched_surfel_share * assigned;
        under += s.undersegmentation * static_cast<double>(s.segments);
        unassigned += s.unassigned_share * static_cast<double>(s.surfels);
        for (const InstanceCoverage& c : s.instances) {
            coverage += static_cast<double>(c.covered_samples) / c.visible_samples;
            all.instances.push_back(c);
        }
        all.segments += s.segments;
        all.surfels += s.surfels;
        all.unlabelled += s.unlabelled;
    }
    all.purity = assigned_surfels > 0 ? purity / assigned_surfels : 0.0;
    all.matched_surfel_share = assigned_surfels > 0 ? matched / assigned_surfels : 0.0;
    all.undersegmentation = all.segments ? under / static_cast<double>(all.segments) : 0.0;
    all.unassigned_share = all.surfels ? unassigned / static_cast<double>(all.surfels) : 0.0;
    const double given = static_cast<double>(all.surfels + all.unlabelled);
    all.unlabelled_share = given > 0 ? static_cast<double>(all.unlabelled) / given : 0.0;
    all.coverage = all.instances.empty() ? 0.0 : coverage / all.instances.size();
    return all;
}

std::vector<MixedClassPair> MixedByClasses(const std::vector<SegmentQuality>& scenes) {
    std::map<std::pair<int, int>, MixedClassPair> pairs;
    for (const SegmentQuality& s : scenes) {
        for (const MixedSegment& m : s.mixed) {
            SGF_ASSERT(m.instances.size() >= 2);  // a second instance made it mixed
            const int a = m.instances[0].class_id, b = m.instances[1].class_id;
            MixedClassPair& p = pairs[{std::min(a, b), std::max(a, b)}];
            p.class_a = std::min(a, b);
            p.class_b = std::max(a, b);
            ++p.segments;
            p.surfels += m.surfels;
        }
    }
    std::vector<MixedClassPair> out;
    for (const auto& [key, p] : pairs) out.push_back(p);
    std::stable_sort(out.begin(), out.end(), [](const MixedClassPair& x, const MixedClassPair& y) {
        return x.segments != y.segments ? x.segments > y.segments : x.surfels > y.surfels;
    });
    return out;
}

}  // namespace sgf::eval
