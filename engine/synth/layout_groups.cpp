// Furniture groups and wall and floor decor shared by the room types.
#include <algorithm>

#include "engine/io/label_set.h"
#include "engine/synth/layout_rooms.h"

namespace sgf::synth {

using Eigen::AlignedBox3f;
using Eigen::Vector3f;

namespace {

const Vector3f kAnySize(3.0f, 3.0f, 3.0f);

/// The offset that puts a chair (box `rb`, already rotated) against side `turns` of `tb`.
Vector3f ChairOffset(const AlignedBox3f& tb, const AlignedBox3f& rb, int turns, float along,
                     float gap) {
    switch (turns) {
        case 2:  // on the +y side, facing -y
            return Vector3f(along - rb.center().x(), tb.max().y() + gap - rb.min().y(), 0.0f);
        case 0:
            return Vector3f(along - rb.center().x(), tb.min().y() - gap - rb.max().y(), 0.0f);
        case 1:  // on the +x side, facing -x
            return Vector3f(tb.max().x() + gap - rb.min().x(), along - rb.center().y(), 0.0f);
        default:
            return Vector3f(tb.min().x() - gap - rb.max().x(), along - rb.center().y(), 0.0f);
    }
}

}  // namespace

const std::vector<SmallKind>& DeskItems() {
    static const std::vector<SmallKind> k = {
        SmallKind::kMonitor, SmallKind::kLaptop, SmallKind::kLamp, SmallKind::kBooks,
        SmallKind::kPlant,   SmallKind::kBottle, SmallKind::kBox};
    return k;
}
const std::vector<SmallKind>& TableItems() {
    static const std::vector<SmallKind> k = {SmallKind::kVase,   SmallKind::kPlant,
                                             SmallKind::kBowl,   SmallKind::kBooks,
                                             SmallKind::kBottle, SmallKind::kBox};
    return k;
}
const std::vector<SmallKind>& ShelfItems() {
    static const std::vector<SmallKind> k = {SmallKind::kBooks, SmallKind::kBooks,
                                             SmallKind::kBooks, SmallKind::kBox,
                                             SmallKind::kVase,  SmallKind::kPlant};
    return k;
}
const std::vector<SmallKind>& CounterItems() {
    static const std::vector<SmallKind> k = {SmallKind::kMicrowave, SmallKind::kKettle,
                                             SmallKind::kBottle,    SmallKind::kBowl,
                                             SmallKind::kBox,       SmallKind::kPlant};
    return k;
}
const std::vector<SmallKind>& BathItems() {
    static const std::vector<SmallKind> k = {SmallKind::kBottle, SmallKind::kBottle,
                                             SmallKind::kBox, SmallKind::kPlant, SmallKind::kVase};
    return k;
}

std::uint32_t TableWithChairs(SceneAssembler& a, Rng& rng, TableKind kind, ChairKind chair,
                              int max_chairs) {
    Draft table = BuildTable(kind, rng, a.cell_m());
    std::optional<Placement> p = a.FindFreeSpot(table, rng, 0.7f, 0.7f, 60);
    if (!p) p = a.FindFreeSpot(table, rng, 0.3f, 0.35f, 60);
    if (!p) return 0;
    const std::uint32_t id = a.PlaceRelative(std::move(table), 0, *p, true);
    if (id == 0) return 0;
    const AlignedBox3f tb = a.info(id).local_box;
    struct Slot {
        int turns;
        float along;
    };
    std::vector<Slot> slots;
    const int nx = std::clamp(static_cast<int>(tb.sizes().x() / 0.6f), 1, 3);
    for (int i = 0; i < nx; ++i) {
        const float x =
            tb.min().x() + tb.sizes().x() * (static_cast<float>(i) + 0.5f) / static_cast<float>(nx);
        slots.push_back({2, x});
        slots.push_back({0, x});
    }
    if (tb.sizes().y() >= 0.45f) {
        slots.push_back({1, tb.center().y()});
        slots.push_back({3, tb.center().y()});
    }
    for (std::size_t i = slots.size(); i > 1; --i) {  // Fisher-Yates with our Rng
        std::swap(slots[i - 1],
                  slots[static_cast<std::size_t>(rng.UniformInt(0, static_cast<int>(i) - 1))]);
    }
    const Rng style = rng.Fork(17);
    int placed = 0;
    for (const Slot& s : slots) {
        if (placed >= max_chairs) break;
        Rng chair_rng = style;  // a copy: every chair of the set is the same
        Draft c = BuildChair(chair, chair_rng, a.cell_m());
        const float gap = rng.UniformF(0.03f, 0.15f);
        const AlignedBox3f rb = Apply(Placement{s.turns, Vector3f::Zero()}, c.Bounds());
        const Placement local{s.turns, ChairOffset(tb, rb, s.turns, s.along, gap)};
        if (a.PlaceRelative(std::move(c), id, local, true) != 0) ++placed;
    }
    a.Decorate(id, rng, TableItems(), rng.UniformInt(0, 3));
    return id;
}

std::uint32_t DeskWithChair(SceneAssembler& a, Rng& rng, ChairKind chair) {
    Draft desk = BuildDesk(rng, a.cell_m());
    Draft c = BuildChair(chair, rng, a.cell_m());
    const AlignedBox3f db = desk.Bounds();
    const AlignedBox3f rb = Apply(Placement{2, Vector3f::Zero()}, c.Bounds());
    const float along = rng.UniformF(-0.2f, 0.2f) * db.sizes().x();
    const float gap = rng.UniformF(0.03f, 0.2f);
    const Placement chair_local{2, ChairOffset(db, rb, 2, along, gap)};
    // Look for a spot where the chair fits too; a desk alone is the fallback.
    WallQuery q;
    q.tries = 1;
    std::optional<WallSpot> spot;
    for (int t = 0; t < 50 && !spot; ++t) {
        spot = a.FindWallSpot(desk, rng, q);
        if (spot && !a.Fits(Apply(Compose(spot->placement, chair_local), c.Bounds()), 0.02f)) {
            spot.reset();
        }
    }
    if (spot) {
        q.wall = spot->wall;
        q.s_m = spot->s_m;
    } else {
        q.tries = 50;
    }
    const std::uint32_t id = a.PlaceAgainstWall(std::move(desk), rng, q);
    if (id == 0) return 0;
    a.PlaceRelative(std::move(c), id, chair_local, true);
    a.Decorate(id, rng, DeskItems(), rng.UniformInt(1, 4));
    return id;
}

namespace {

void AddPillows(SceneAssembler& a, Rng& rng, std::uint32_t bed,
                const std::vector<Anchor>& anchors) {
    for (const Anchor& anchor : anchors) {
        if (anchor.role != "pillow") continue;
        const Vector3f c = anchor.box.center();
        const std::uint32_t pillow =
            a.AddChild(BuildPillow(anchor.box.sizes(), rng, a.cell_m()), bed,
                       Placement{0, Vector3f(c.x(), c.y(), anchor.box.min().z())});
        a.Relate(pillow, io::kPartOf, bed);
    }
}

}  // namespace

std::uint32_t FreeStandingBed(SceneAssembler& a, Rng& rng) {
    Draft bed = BuildBed(true, rng, a.cell_m());
    const std::vector<Anchor> anchors = bed.anchors;
    const std::optional<Placement> p = a.FindFreeSpot(bed, rng, 0.05f, 0.05f, 400);
    if (!p) return 0;
    const std::uint32_t id = a.PlaceRelative(std::move(bed), 0, *p, true);
    if (id != 0) AddPillows(a, rng, id, anchors);
    return id;
}

std::uint32_t BedWithNightstands(SceneAssembler& a, Rng& rng, bool single) {
    Draft bed = BuildBed(single, rng, a.cell_m());
    const std::vector<Anchor> anchors = bed.anchors;
    WallQuery q;
    q.corner_probability = single ? 0.5f : 0.1f;
    q.tries = 80;
    const std::uint32_t id = a.PlaceAgainstWall(std::move(bed), rng, q);
    if (id == 0) return 0;
    AddPillows(a, rng, id, anchors);
    const float s = a.AlongWall(id);
    const float bed_w = a.info(id).local_box.sizes().x();
    const Rng style = rng.Fork(5);
    for (float side : {-1.0f, 1.0f}) {
        if (!rng.Bernoulli(0.75)) continue;
        Rng style_copy = style;
        Draft ns = BuildSmall(SmallKind::kNightstand, kAnySize, style_copy, a.cell_m());
        WallQuery nq;
        nq.wall = a.info(id).wall;
        nq.s_m = s + side * (0.5f * bed_w + 0.04f + 0.5f * ns.Bounds().sizes().x());
        nq.clearance_m = 0.02f;
        const std::uint32_t nid = a.PlaceAgainstWall(std::move(ns), rng, nq);
        if (nid != 0) {
            a.Decorate(nid, rng,
                       {SmallKind::kLamp, SmallKind::kLamp, SmallKind::kBooks, SmallKind::kVase,
                        SmallKind::kBottle, SmallKind::kPlant},
                       rng.UniformInt(1, 2));
        }
    }
    return id;
}

std::uint32_t SofaGroup(SceneAssembler& a, Rng& rng, float width_m, bool coffee_table,
                        int armchairs) {
    Draft sofa = BuildSofa(width_m, rng, a.cell_m());
    const std::vector<Anchor> anchors = sofa.anchors;
    WallQuery q;
    q.corner_probability = 0.2f;
    q.tries = 80;
    const std::uint32_t id = a.PlaceAgainstWall(std::move(sofa), rng, q);
    if (id == 0) return 0;
    if (rng.Bernoulli(0.6)) {
        for (const Anchor& anchor : anchors) {
            if (anchor.role != "cushion" || !rng.Bernoulli(0.8)) continue;
            const Vector3f c = anchor.box.center();
            const std::uint32_t cushion =
                a.AddChild(BuildPillow(anchor.box.sizes(), rng, a.cell_m()), id,
                           Placement{0, Vector3f(c.x(), c.y(), anchor.box.min().z())});
            a.Relate(cushion, io::kPartOf, id);
        }
    }
    const AlignedBox3f sb = a.info(id).local_box;
    if (coffee_table) {
        Draft t = BuildTable(TableKind::kCoffee, rng, a.cell_m());
        const AlignedBox3f tb = t.Bounds();
        const float gap = rng.UniformF(0.3f, 0.5f);
        const Placement local{0, Vector3f(-tb.center().x(), sb.max().y() + gap - tb.min().y(), 0)};
        const std::uint32_t tid = a.PlaceRelative(std::move(t), id, local, true);
        if (tid != 0) a.Decorate(tid, rng, TableItems(), rng.UniformInt(0, 2));
    }
    const Rng style = rng.Fork(9);
    for (int k = 0; k < armchairs; ++k) {
        Rng style_copy = style;
        Draft c = BuildChair(ChairKind::kArmchair, style_copy, a.cell_m());
        const int turns = k == 0 ? 1 : 3;
        const AlignedBox3f rb = Apply(Placement{turns, Vector3f::Zero()}, c.Bounds());
        const float gap = rng.UniformF(0.1f, 0.35f);
        const float y = sb.max().y() + 0.55f - rb.center().y();
        const float x =
            k == 0 ? sb.max().x() + gap - rb.min().x() : sb.min().x() - gap - rb.max().x();
        a.PlaceRelative(std::move(c), id, Placement{turns, Vector3f(x, y, 0.0f)}, true);
    }
    return id;
}

std::uint32_t ShelfWithBooks(SceneAssembler& a, Rng& rng) {
    Draft shelf = BuildBookshelf(rng, a.cell_m());
    const int levels = static_cast<int>(shelf.surfaces.size());
    const int items = levels * rng.UniformInt(1, 2);
    return AgainstWall(a, rng, std::move(shelf), ShelfItems(), items);
}

std::uint32_t AgainstWall(SceneAssembler& a, Rng& rng, Draft draft,
                          const std::vector<SmallKind>& items, int count) {
    WallQuery q;
    q.tries = 50;
    const std::uint32_t id = a.PlaceAgainstWall(std::move(draft), rng, q);
    if (id != 0 && count > 0) a.Decorate(id, rng, items, count);
    return id;
}

std::uint32_t OnWall(SceneAssembler& a, Rng& rng, Draft draft, float centre_z_m, int predicate,
                     WallQuery q) {
    const AlignedBox3f b = draft.Bounds();
    const float top_limit = a.shell().height_m - 0.1f;
    q.elevation_m = std::min(centre_z_m - 0.5f * b.sizes().z(), top_limit - b.max().z());
    q.gap_m = 0.005f;
    const std::uint32_t id = a.PlaceAgainstWall(std::move(draft), rng, q);
    if (id != 0) a.Relate(id, predicate, a.wall_id(a.info(id).wall));
    return id;
}

void FloorExtras(SceneAssembler& a, const Rng& root, const std::vector<SmallKind>& kinds,
                 int count) {
    for (int i = 0; i < count && !kinds.empty(); ++i) {
        Rng r = RoleRng(root, "floor_extra", i);
        const SmallKind kind =
            kinds[static_cast<std::size_t>(r.UniformInt(0, static_cast<int>(kinds.size()) - 1))];
        WallQuery q;
        q.corner_probability = 0.5f;
        q.tries = 30;
        a.PlaceAgainstWall(BuildSmall(kind, kAnySize, r, a.cell_m()), r, q);
    }
}

void WallDecor(SceneAssembler& a, const Rng& root, int pictures, double clock_probability) {
    for (int i = 0; i < pictures; ++i) {
        Rng r = RoleRng(root, "picture", i);
        Draft picture = BuildPicture(r, a.cell_m());
        const float centre = r.UniformF(1.35f, 1.7f);
        WallQuery q;
        q.clearance_m = 0.1f;
        q.corner_probability = 0.0f;
        q.tries = 30;
        OnWall(a, r, std::move(picture), centre, io::kHangingOn, q);
    }
    Rng r = RoleRng(root, "clock");
    if (r.Bernoulli(clock_probability)) {
        Draft clock = BuildSmall(SmallKind::kClock, kAnySize, r, a.cell_m());
        const float centre = r.UniformF(1.7f, 2.0f);
        WallQuery q;
        q.clearance_m = 0.1f;
        q.corner_probability = 0.0f;
        OnWall(a, r, std::move(clock), centre, io::kHangingOn, q);
    }
}

}  // namespace sgf::synth
