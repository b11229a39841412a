// Synthetic scenes ray-cast analytically: a room corner (floor, two walls, a box on the floor)
// made of axis-aligned boxes, world z up, metres.
#include "engine/recon/inseg.h"

#include <algorithm>
#include <limits>
#include <map>

#include <gtest/gtest.h>

namespace sgf::recon {
namespace {

const CameraIntrinsics kVga{640, 480, 525.0, 525.0, 319.5, 239.5};

struct Box {
    Eigen::Vector3d lo, hi;
    int id;
};

enum : int { kNone = 0, kFloor = 1, kWallX = 2, kWallY = 3, kObject = 4 };

std::vector<Box> RoomCorner() {
    return {{{0, 0, -0.1}, {4, 4, 0}, kFloor},
            {{-0.1, 0, 0}, {0, 4, 2.5}, kWallX},
            {{0, -0.1, 0}, {4, 0, 2.5}, kWallY},
            {{1.0, 1.0, 0}, {1.6, 1.6, 0.5}, kObject}};
}

Pose LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Pose T = Pose::Identity();
    T.linear() << x, y, z;
    T.translation() = eye;
    return T;
}

// Nearest hit along the ray (slab method); returns the ray parameter and the box id.
std::pair<double, int> CastRay(const std::vector<Box>& boxes, const Eigen::Vector3d& o,
                               const Eigen::Vector3d& d) {
    double best = std::numeric_limits<double>::infinity();
    int id = kNone;
    for (const Box& b : boxes) {
        double t0 = 0.0, t1 = best;
        for (int a = 0; a < 3; ++a) {
            const double inv = 1.0 / d[a];
            double ta = (b.lo[a] - o[a]) * inv, tb = (b.hi[a] - o[a]) * inv;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
        }
        if (t0 <= t1 && t0 > 1e-6 && t0 < best) best = t0, id = b.id;
    }
    return {best, id};
}

// Renders depth (ray parameter of a z = 1 camera ray is the depth) and colour; `ids`, if given,
// receives the box id per pixel of an image of `ids_intrinsics`.
RgbdFrame Render(const std::vector<Box>& boxes, const Pose& T, int index = 0) {
    RgbdFrame f;
    f.index = FrameIndex(index);
    f.intrinsics = kVga;
    f.T_camera_to_world = T;
    f.depth_m = DepthImage(kVga.width, kVga.height);
    f.color = ColorImage(kVga.width, kVga.height);
    for (int v = 0; v < kVga.height; ++v) {
        for (int u = 0; u < kVga.width; ++u) {
            const Eigen::Vector3d ray = T.linear() * kVga.Backproject(u, v, 1.0);
            const auto [t, id] = CastRay(boxes, T.translation(), ray);
            if (id == kNone) continue;
            f.depth_m.at(u, v) = static_cast<float>(t);
            f.color.at(u, v) = {static_cast<std::uint8_t>(50 * id), 100, 200};
        }
    }
    return f;
}

Image<int> RenderIds(const std::vector<Box>& boxes, const Pose& T, int level = 2) {
    const CameraIntrinsics k = kVga.Resized(kVga.width >> level, kVga.height >> level);
    Image<int> ids(k.width, k.height);
    for (int v = 0; v < k.height; ++v) {
        for (int u = 0; u < k.width; ++u) {
            ids.at(u, v) =
                CastRay(boxes, T.translation(), T.linear() * k.Backproject(u, v, 1.0)).second;
        }
    }
    return ids;
}

const Pose kView0 = LookAt({3.2, 3.0, 1.6}, {0.8, 0.9, 0.4});
const Pose kView1 = LookAt({3.0, 3.3, 1.5}, {0.9, 0.8, 0.5});
const Pose kView2 = LookAt({3.4, 2.7, 1.7}, {0.7, 1.0, 0.3});

// For each ground-truth id: the most frequent non-zero label among its pixels, and its share.
std::map<int, std::pair<int, double>> MajorityLabels(const Image<int>& ids,
                                                     const Image<int>& labels) {
    std::map<int, std::map<int, int>> counts;
    std::map<int, int> totals;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        if (ids.data()[i] == kNone) continue;
        ++totals[ids.data()[i]];
        if (labels.data()[i] != 0) ++counts[ids.data()[i]][labels.data()[i]];
    }
    std::map<int, std::pair<int, double>> out;
    for (const auto& [id, c] : counts) {
        const auto best = std::max_element(c.begin(), c.end(),
                                           [](auto& a, auto& b) { return a.second < b.second; });
        out[id] = {best->first, static_cast<double>(best->second) / totals[id]};
    }
    return out;
}

// -------------------------------------------------------------------------------------------
// Frame segmentation
// -------------------------------------------------------------------------------------------

TEST(FrameSegmenterTest, SplitsFloorWallsAndBox) {
    FramePreprocessor pre(PyramidParams{});
    FrameGeometry g;
    pre.Process(Render(RoomCorner(), kView0), &g);
    FrameSegmenter segmenter(SegmentationParams{});
    Image<int> labels;
    const int regions = segmenter.Segment(g, &labels);
    const auto major = MajorityLabels(RenderIds(RoomCorner(), kView0), labels);
    ASSERT_EQ(major.size(), 4u);
    for (int id : {kFloor, kWallX, kWallY}) EXPECT_GT(major.at(id).second, 0.9) << id;
    EXPECT_GT(major.at(kObject).second, 0.3);  // the box's largest face
    std::vector<int> distinct;
    for (const auto& [id, m] : major) distinct.push_back(m.first);
    std::sort(distinct.begin(), distinct.end());
    EXPECT_EQ(std::unique(distinct.begin(), distinct.end()), distinct.end());
    EXPECT_GE(regions, 4);
    EXPECT_LE(regions, 8);
}

TEST(FrameSegmenterTest, FlatPlaneIsOneRegion) {
    const std::vector<Box> floor = {{{-10, -10, -0.1}, {10, 10, 0}, kFloor}};
    FramePreprocessor pre(PyramidParams{});
    FrameGeometry g;
    pre.Process(Render(floor, LookAt({0, 0, 1.5}, {1.0, 1.0, 0})), &g);
    FrameSegmenter segmenter(SegmentationParams{});
    Image<int> labels;
    EXPECT_EQ(segmenter.Segment(g, &labels), 1);
    EXPECT_EQ(std::count(labels.pixels().begin(), labels.pixels().end(), 1),
              static_cast<long>(labels.size()));
}

TEST(FrameSegmenterTest, MinRegionSizeDropsSmallRegions) {
    FramePreprocessor pre(PyramidParams{});
    FrameGeometry g;
    pre.Process(Render(RoomCorner(), kView0), &g);
    std::vector<int> counts;
    for (int min_region_px : {1, 10, 2000, 100000}) {
        SegmentationParams params;
        params.min_region_px = min_region_px;
        params.edge_fill_iterations = 0;
        FrameSegmenter segmenter(params);
        Image<int> labels;
        const int regions = segmenter.Segment(g, &labels);
        counts.push_back(regions);
        ASSERT_EQ(segmenter.region_sizes().size(), static_cast<std::size_t>(regions) + 1);
        for (int r = 1; r <= regions; ++r) EXPECT_GE(segmenter.region_sizes()[r], min_region_px);
        const auto labelled = std::count_if(labels.pixels().begin(), labels.pixels().end(),
                                            [](int l) { return l != 0; });
        int sum = 0;
        for (int r = 1; r <= regions; ++r) sum += segmenter.region_sizes()[r];
        EXPECT_EQ(labelled, sum);
    }
    EXPECT_GE(counts[0], counts[1]);
    EXPECT_GT(counts[1], counts[2]);  // the box's small faces go
    EXPECT_GE(counts[2], 3);          // floor and walls stay
    EXPECT_EQ(counts[3], 0);
}

// -------------------------------------------------------------------------------------------
// Fusion
// -------------------------------------------------------------------------------------------

int UsablePixels(const FrameGeometry& g) {
    int n = 0;
    for (std::size_t i = 0; i < g.depth_m.size(); ++i) n += g.Usable(i);
    return n;
}

TEST(SurfelFusionTest, OneSurfelPerPixelAndNoDuplicatesOnRefusion) {
    InSeg inseg;
    const RgbdFrame frame = Render(RoomCorner(), kView0);
    const FrameResult first = inseg.ProcessFrame(frame);
    const int usable = UsablePixels(inseg.geometry());
    EXPECT_GT(usable, 160 * 120 * 9 / 10);
    EXPECT_EQ(static_cast<int>(first.surfels), usable);
    EXPECT_EQ(first.stable_surfels, 0u);
    const FrameResult second = inseg.ProcessFrame(frame);
    EXPECT_EQ(second.fusion.associated_px, usable);
    EXPECT_EQ(second.fusion.new_surfels, 0);
    EXPECT_EQ(second.surfels, first.surfels);
    EXPECT_EQ(second.stable_surfels, first.surfels);
    for (float c : inseg.map().confidences()) ASSERT_FLOAT_EQ(c, 2.0f);
}

TEST(SurfelFusionTest, OverlappingViewAssociates) {
    InSeg inseg;
    const FrameResult first = inseg.ProcessFrame(Render(RoomCorner(), kView0));
    const FrameResult second = inseg.ProcessFrame(Render(RoomCorner(), kView1, 1));
    const int usable = UsablePixels(inseg.geometry());
    EXPECT_GT(second.fusion.associated_px, usable * 8 / 10);
    EXPECT_LT(second.fusion.new_surfels, usable / 5);
    EXPECT_LT(second.surfels, first.surfels * 13 / 10);
    // Fused positions stay on the surfaces: the floor's stable surfels have z ~ 0.
    const auto& map = inseg.map();
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (map.stable(i) && map.normals()[i].z() > 0.99f && map.positions()[i].z() < 0.25f) {
            ASSERT_NEAR(map.positions()[i].z(), 0.0f, 5e-3f);
        }
    }
}

TEST(SurfelFusionTest, UnstableSurfelsAreRemovedAfterTheTimeout) {
    ReconParams params;
    params.fusion.unstable_timeout_frames = 5;
    InSeg inseg(params);
    inseg.ProcessFrame(Render(RoomCorner(), kView0));
    const std::size_t corner_surfels = inseg.map().size();
    // Then look at the other side of the floor, away from the corner.
    const std::vector<Box> floor = {{{-10, -10, -0.1}, {10, 10, 0}, kFloor}};
    const RgbdFrame away = Render(floor, LookAt({0, 0, 1.5}, {-1.0, -1.0, 0}), 1);
    int removed = 0, removed_events = 0;
    for (int k = 0; k < 7; ++k) {
        const FrameResult r = inseg.ProcessFrame(away);
        removed += r.fusion.removed_surfels;
        if (k < 5) {
            EXPECT_EQ(r.fusion.removed_surfels, 0) << k;
        }
        for (const auto& e : inseg.events())
            removed_events += e.type == SegmentEvent::Type::kRemoved;
    }
    EXPECT_EQ(static_cast<std::size_t>(removed), corner_surfels);
    EXPECT_GE(removed_events, 4);
    EXPECT_EQ(inseg.map().SegmentCount(), 1u);
}

// -------------------------------------------------------------------------------------------
// Label propagation and events
// -------------------------------------------------------------------------------------------

int CountEvents(const InSeg& inseg, SegmentEvent::Type type) {
    const auto& ev = inseg.events();
    return static_cast<int>(std::count_if(
        ev.begin(), ev.end(), [type](const SegmentEvent& e) { return e.type == type; }));
}

TEST(InSegTest, FirstFrameAddsOneSegmentPerRegion) {
    InSeg inseg;
    const FrameResult r = inseg.ProcessFrame(Render(RoomCorner(), kView0));
    EXPECT_EQ(static_cast<int>(r.segments), r.regions);
    EXPECT_EQ(CountEvents(inseg, SegmentEvent::Type::kAdded), r.regions);
    EXPECT_EQ(static_cast<int>(inseg.events().size()), r.regions);
    // The same view again: every segment grows (fused), none is added.
    inseg.ProcessFrame(Render(RoomCorner(), kView0, 1));
    EXPECT_EQ(CountEvents(inseg, SegmentEvent::Type::kAdded), 0);
    EXPECT_EQ(CountEvents(inseg, SegmentEvent::Type::kGrown), r.regions);
}

TEST(InSegTest, LabelsStayConsistentAcrossViews) {
    InSeg inseg;
    std::map<int, int> first;  // ground-truth surface -> global segment in the first frame
    const Pose views[] = {kView0, kView1, kView2, kView1, kView0};
    for (int f = 0; f < 5; ++f) {
        inseg.ProcessFrame(Render(RoomCorner(), views[f], f));
        const auto major =
            MajorityLabels(RenderIds(RoomCorner(), views[f]), inseg.frame_segment_ids());
        for (int id : {kFloor, kWallX, kWallY}) {
            ASSERT_TRUE(major.count(id));
            EXPECT_GT(major.at(id).second, 0.9) << "frame " << f << " surface " << id;
            if (f == 0) first[id] = major.at(id).first;
            EXPECT_EQ(inseg.ResolveSegment(SegmentId(first[id])), SegmentId(major.at(id).first))
                << "frame " << f << " surface " << id;
        }
    }
    EXPECT_LE(inseg.map().SegmentCount(), 8u);
}

// The floor is first seen cut in two by a band of missing depth, so it starts as two segments;
// once it is seen whole, the two keep sharing one region and merge after merge_confidence frames.
TEST(InSegTest, TwoPartsOfOneSurfaceMerge) {
    for (int merge_confidence : {3, 5}) {
        ReconParams params;
        params.propagation.merge_confidence = merge_confidence;
        InSeg inseg(params);
        const std::vector<Box> floor = {{{-10, -10, -0.1}, {10, 10, 0}, kFloor}};
        const Pose T = LookAt({0, 0, 1.5}, {1.0, 1.0, 0});
        RgbdFrame cut = Render(floor, T);
        for (int v = 0; v < kVga.height; ++v)
            for (int u = 300; u < 340; ++u) cut.depth_m.at(u, v) = 0.0f;
        inseg.ProcessFrame(cut);
        ASSERT_EQ(inseg.map().SegmentCount(), 2u);
        const std::vector<SegmentId> parts = inseg.map().SegmentIds();
        int merged_at = -1;
        for (int f = 1; f <= 6 && merged_at < 0; ++f) {
            inseg.ProcessFrame(Render(floor, T, f));
            for (const SegmentEvent& e : inseg.events()) {
                if (e.type != SegmentEvent::Type::kMerged) continue;
                merged_at = f;
                EXPECT_NE(e.segment, e.into);
                EXPECT_TRUE(e.segment == parts[0] || e.segment == parts[1]);
                EXPECT_TRUE(e.into == parts[0] || e.into == parts[1]);
                EXPECT_EQ(inseg.ResolveSegment(e.segment), e.into);
            }
        }
        EXPECT_EQ(merged_at, merge_confidence);
        EXPECT_EQ(inseg.map().SegmentCount(), 1u);
        const SegmentId survivor = inseg.map().SegmentIds().front();
        EXPECT_EQ(inseg.map().SegmentSurfelCount(survivor), static_cast<int>(inseg.map().size()));
    }
}

// The segments on the box of RoomCorner (mostly there) -> their stable surfels on the box;
// key 0: the box's unlabelled stable surfels.
std::map<std::int64_t, int> BoxSegments(const InSeg& inseg) {
    std::map<std::int64_t, int> labels;
    const auto& p = inseg.map().positions();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector3f& x = p[i];
        const bool on_box = x.x() > 1.0f - 0.02f && x.x() < 1.6f + 0.02f && x.y() > 1.0f - 0.02f &&
                            x.y() < 1.6f + 0.02f && x.z() > 0.03f && x.z() < 0.52f;
        if (on_box && inseg.map().stable(i)) ++labels[inseg.map().label(i).value()];
    }
    // Segments mostly elsewhere (the floor's edge at the box) are not the box's.
    for (auto it = labels.begin(); it != labels.end();) {
        const int all = inseg.map().SegmentSurfelCount(SegmentId(it->first));
        it = it->first != 0 && 2 * it->second < all ? labels.erase(it) : std::next(it);
    }
    return labels;
}

// The box is seen in frames 0 and 1 only (its surfels become stable), then the camera looks at
// the far wall. With fragment_surfels_max above the box faces' stable surfels (a few hundred at
// 160x120) and below the floor's and walls', the box segments are fragments: at the first check
// at least fragment_age_frames after their creation they are removed and their surfels become
// unlabelled, while the floor and walls keep theirs. With the rule off (0) they stay.
TEST(InSegTest, SegmentsThatStaySmallAreDroppedAsFragments) {
    const Pose away = LookAt({2.5, 3.5, 1.6}, {0.0, 3.5, 1.2});
    for (int max_surfels : {0, 1500}) {
        ReconParams params;
        params.propagation.fragment_surfels_max = max_surfels;
        params.threshold_reference_px = 0;  // thresholds as given
        InSeg inseg(params);
        inseg.ProcessFrame(Render(RoomCorner(), kView0, 0));
        inseg.ProcessFrame(Render(RoomCorner(), kView0, 1));
        std::map<std::int64_t, int> before = BoxSegments(inseg);
        const int unlabelled_before = before.count(0) ? before.at(0) : 0;
        before.erase(0);  // boundary slivers no region labelled
        ASSERT_FALSE(before.empty());
        const std::size_t segments_before = inseg.map().SegmentCount();
        int removed = 0, removed_at = -1;
        const RgbdFrame far_wall = Render(RoomCorner(), away, 2);
        for (int f = 2; f <= 40; ++f) {
            RgbdFrame frame = far_wall;
            frame.index = FrameIndex(f);
            inseg.ProcessFrame(frame);
            const int n = CountEvents(inseg, SegmentEvent::Type::kRemoved);
            if (n > 0 && removed_at < 0) removed_at = f;
            removed += n;
        }
        std::map<std::int64_t, int> after = BoxSegments(inseg);
        if (max_surfels == 0) {
            after.erase(0);
            EXPECT_EQ(after, before) << "with the rule off the box keeps its segments";
            EXPECT_EQ(removed, 0);
            continue;
        }
        // Created at frame 0, checked every 10 frames: dropped at frame 30.
        EXPECT_EQ(removed_at, 30);
        EXPECT_GE(removed, static_cast<int>(before.size()));
        ASSERT_EQ(after.size(), 1u);
        EXPECT_EQ(after.begin()->first, 0) << "the box's surfels are unlabelled";
        int labelled_before = 0;
        for (const auto& [label, n] : before) labelled_before += n;
        EXPECT_EQ(after.at(0), unlabelled_before + labelled_before);
        for (const auto& [label, n] : before) {
            EXPECT_EQ(inseg.map().SegmentSurfelCount(SegmentId(label)), 0) << "segment " << label;
        }
        // The floor and the two walls (thousands of stable surfels each) are still there.
        EXPECT_GE(inseg.map().SegmentCount() + before.size(), segments_before);
        EXPECT_GE(inseg.map().SegmentCount(), 3u);
    }
}

// After the last frame no frame can grow a fragment, so the end of the sequence drops those
// the age rule has not reached yet; the rule off, it drops nothing.
TEST(InSegTest, FinishingTheSequenceDropsTheFragmentsTooYoungForTheRule) {
    const Pose away = LookAt({2.5, 3.5, 1.6}, {0.0, 3.5, 1.2});
    for (int max_surfels : {0, 1500}) {
        ReconParams params;
        params.propagation.fragment_surfels_max = max_surfels;
        params.threshold_reference_px = 0;  // thresholds as given
        InSeg inseg(params);
        inseg.ProcessFrame(Render(RoomCorner(), kView0, 0));
        inseg.ProcessFrame(Render(RoomCorner(), kView0, 1));
        for (int f = 2; f <= 8; ++f) {  // well before the rule's check at frame 30
            RgbdFrame frame = Render(RoomCorner(), away, 2);
            frame.index = FrameIndex(f);
            inseg.ProcessFrame(frame);
            ASSERT_EQ(CountEvents(inseg, SegmentEvent::Type::kRemoved), 0) << "frame " << f;
        }
        std::map<std::int64_t, int> box = BoxSegments(inseg);
        box.erase(0);
        ASSERT_FALSE(box.empty());
        const std::size_t segments = inseg.map().SegmentCount();
        const int dropped = inseg.FinishSequence();
        const int removals = CountEvents(inseg, SegmentEvent::Type::kRemoved);
        if (max_surfels == 0) {
            EXPECT_EQ(dropped, 0);
            EXPECT_EQ(removals, 0);
            EXPECT_EQ(inseg.map().SegmentCount(), segments);
            continue;
        }
        EXPECT_GE(dropped, static_cast<int>(box.size()));
        EXPECT_EQ(removals, dropped);
        for (const auto& [label, n] : box) {
            EXPECT_EQ(inseg.map().SegmentSurfelCount(SegmentId(label)), 0) << "segment " << label;
        }
        EXPECT_EQ(inseg.map().SegmentCount(), segments - static_cast<std::size_t>(dropped));
        EXPECT_GE(inseg.map().SegmentCount(), 3u);  // the floor and the two walls
        // Every segment left is larger than a fragment.
        for (SegmentId id : inseg.map().SegmentIds()) {
            EXPECT_GT(inseg.map().SegmentSurfelCount(id), max_surfels) << "segment " << id.value();
        }
    }
}

TEST(InSegTest, RejectsFramesWithBadSizes) {
    InSeg inseg;
    RgbdFrame frame = Render(RoomCorner(), kView0);
    frame.color = ColorImage(10, 10);
    EXPECT_THROW(inseg.ProcessFrame(frame), InputError);
}

}  // namespace
}  // namespace sgf::recon
