// Kitchens and bathrooms.
#include <algorithm>
#include <cmath>

#include "engine/io/label_set.h"
#include "engine/synth/furniture_parts.h"
#include "engine/synth/layout_rooms.h"

namespace sgf::synth {

using Eigen::AlignedBox3f;
using Eigen::Vector3f;

namespace {

/// The sink for anchor `an` of `owner`, drawn from a fork so that checking and building give
/// the same sink.
Draft SinkFor(const SceneAssembler& a, const Rng& rng, const Anchor& an, bool kitchen) {
    Rng sink_rng = rng.Fork(33);
    return BuildSink(an.box.sizes().head<2>(), kitchen, sink_rng, a.cell_m());
}

Placement SinkPlacement(const Anchor& an) {
    const Vector3f c = an.box.center();
    return Placement{0, Vector3f(c.x(), c.y(), an.box.max().z())};
}

/// False when the sink of `owner` (just placed) would run into something: its tap stands
/// above the owner's box, which is all that placing the owner checked.
bool SinkClear(const SceneAssembler& a, const Rng& rng, std::uint32_t owner, bool kitchen) {
    for (const Anchor& an : a.info(owner).anchors) {
        if (an.role != "sink") continue;
        const Draft sink = SinkFor(a, rng, an, kitchen);
        const Placement p = Compose(a.info(owner).placement, SinkPlacement(an));
        if (!a.Fits(Apply(p, sink.Bounds()), 0.0f, owner, false)) return false;
    }
    return true;
}

/// Sinks (build in) and base cabinets (part of) into the anchors of `owner`.
void FillAnchors(SceneAssembler& a, Rng& rng, std::uint32_t owner, bool kitchen,
                 const Material& cabinets) {
    const std::vector<Anchor> anchors = a.info(owner).anchors;
    const Rng style = rng.Fork(21);
    for (const Anchor& an : anchors) {
        const Vector3f c = an.box.center();
        if (an.role == "sink") {
            const std::uint32_t sink =
                a.AddChild(SinkFor(a, rng, an, kitchen), owner, SinkPlacement(an));
            a.Relate(sink, io::kBuildIn, owner);
        } else if (an.role == "base_cabinet" || an.role == "sink_cabinet") {
            CabinetSpec spec;
            spec.kind = CabinetKind::kBase;
            spec.width_m = an.box.sizes().x();
            spec.depth_m = an.box.sizes().y();
            spec.height_m = an.box.sizes().z();
            spec.open_top = an.role == "sink_cabinet";
            spec.material = cabinets;
            Rng style_copy = style;  // matching handles
            Draft cab = BuildCabinet(spec, style_copy, a.cell_m());
            const Placement p{0, Vector3f(c.x(), c.y(), an.box.min().z())};
            a.Relate(a.AddChild(std::move(cab), owner, p), io::kPartOf, owner);
        }
    }
}

/// A counter against a wall (shortened until it fits) with its base cabinets and sink.
std::uint32_t CounterRun(SceneAssembler& a, Rng& rng, bool sink, bool kitchen,
                         const Material& cabinets) {
    CounterSpec spec;
    spec.sink = sink;
    spec.depth_m = kitchen ? rng.UniformF(0.58f, 0.65f) : rng.UniformF(0.5f, 0.55f);
    spec.height_m = kitchen ? rng.UniformF(0.86f, 0.92f) : rng.UniformF(0.8f, 0.86f);
    const float want = kitchen ? rng.UniformF(1.8f, 3.6f) : rng.UniformF(0.8f, 1.6f);
    std::uint32_t id = 0;
    for (float len = want; len >= 0.79f && id == 0; len -= 0.4f) {
        spec.length_m = std::round(len * 100.0f) / 100.0f;
        WallQuery q;
        q.corner_probability = 0.5f;
        q.tries = 40;
        id = a.PlaceAgainstWall(BuildCounter(spec, rng, a.cell_m()), rng, q);
        if (id != 0 && !SinkClear(a, rng, id, kitchen)) {
            a.RemoveLast();
            id = 0;
        }
    }
    if (id != 0) FillAnchors(a, rng, id, kitchen, cabinets);
    return id;
}

/// Wall cabinets above the counter `counter`, attached to its wall.
void WallCabinets(SceneAssembler& a, Rng& rng, std::uint32_t counter, const Material& body) {
    const int wall = a.info(counter).wall;
    const float s = a.AlongWall(counter);
    const float len = a.info(counter).local_box.sizes().x();
    const float bottom = rng.UniformF(1.42f, 1.5f);
    const float tall = rng.UniformF(0.6f, 0.8f);
    const float h = std::min(tall, a.shell().height_m - 0.1f - bottom);
    const float target = rng.UniformF(0.5f, 0.8f);
    if (h < 0.4f) return;
    const int n = std::max(1, static_cast<int>(std::lround(len / target)));
    const float w = len / static_cast<float>(n);
    const Rng style = rng.Fork(3);
    for (int i = 0; i < n; ++i) {
        Rng style_copy = style;
        CabinetSpec spec;
        spec.kind = CabinetKind::kWall;
        spec.width_m = w - 0.004f;
        spec.height_m = h;
        spec.material = body;
        WallQuery q;
        q.wall = wall;
        q.s_m = s - 0.5f * len + w * (static_cast<float>(i) + 0.5f);
        q.elevation_m = bottom;
        q.gap_m = 0.005f;
        q.clearance_m = 0.0f;
        const std::uint32_t id =
            a.PlaceAgainstWall(BuildCabinet(spec, style_copy, a.cell_m()), rng, q);
        if (id != 0) a.Relate(id, io::kAttachedTo, a.wall_id(wall));
    }
}

/// A full-size fridge beside `counter` if there is room, else anywhere against a wall.
std::uint32_t Fridge(SceneAssembler& a, Rng& rng, std::uint32_t counter) {
    for (int attempt = 0; attempt < 4; ++attempt) {
        Draft fridge = BuildRefrigerator(false, rng, a.cell_m());
        const float fw = fridge.Bounds().sizes().x();
        WallQuery q;
        q.tries = 60;
        q.clearance_m = 0.02f;
        if (counter != 0 && attempt < 2) {
            const float len = a.info(counter).local_box.sizes().x();
            const float side = attempt == 0 ? 1.0f : -1.0f;
            q.wall = a.info(counter).wall;
            q.s_m = a.AlongWall(counter) + side * (0.5f * len + 0.03f + 0.5f * fw);
        }
        const std::uint32_t id = a.PlaceAgainstWall(std::move(fridge), rng, q);
        if (id != 0) return id;
    }
    return 0;
}

}  // namespace

void FurnishKitchen(SceneAssembler& a, const Rng& root) {
    Rng plan = RoleRng(root, "kitchen_plan");
    Rng paint = RoleRng(root, "kitchen_material");
    const Material cabinets = BodyMaterial(paint, 0.4);
    std::uint32_t counter = 0;
    for (int attempt = 0; attempt < 4 && counter == 0; ++attempt) {
        Rng r = RoleRng(root, "counter", attempt);
        counter = CounterRun(a, r, true, true, cabinets);
    }
    if (counter != 0) {
        Rng r = RoleRng(root, "wall_cabinets");
        if (r.Bernoulli(0.85)) WallCabinets(a, r, counter, cabinets);
        a.Decorate(counter, r, CounterItems(), r.UniformInt(1, 4));
    }
    Rng fr = RoleRng(root, "fridge");
    Fridge(a, fr, counter);
    if (plan.Bernoulli(0.45)) {
        Rng r = RoleRng(root, "freezer");
        Fridge(a, r, 0);
    }
    if (plan.Bernoulli(0.5)) {
        Rng r = RoleRng(root, "counter", 10);
        const std::uint32_t second = CounterRun(a, r, false, true, cabinets);
        if (second != 0 && r.Bernoulli(0.5)) WallCabinets(a, r, second, cabinets);
        if (second != 0) a.Decorate(second, r, CounterItems(), r.UniformInt(1, 3));
    }
    if (plan.Bernoulli(0.7)) {
        Rng r = RoleRng(root, "dining");
        TableWithChairs(a, r, TableKind::kDining, ChairKind::kDining, r.UniformInt(2, 6));
    }
    if (plan.Bernoulli(0.4)) {
        Rng r = RoleRng(root, "pantry");
        CabinetSpec spec;
        spec.kind = CabinetKind::kTall;
        spec.material = cabinets;
        AgainstWall(a, r, BuildCabinet(spec, r, a.cell_m()));
    }
    FloorExtras(a, root, {SmallKind::kTrashCan, SmallKind::kFloorPlant, SmallKind::kBox},
                plan.UniformInt(1, 2));
    WallDecor(a, root, plan.Bernoulli(0.4) ? 1 : 0, 0.3);
}

// ---------------------------------------------------------------------------------------------
// Bathrooms

namespace {

struct TubSpot {
    std::uint32_t id = 0;
    int corner_wall = -1;  ///< the wall at the tub's end, or its own wall
    bool at_start = true;  ///< the corner is at the start of the tub's wall (local -x)
};

TubSpot PlaceTub(SceneAssembler& a, const Rng& root) {
    const auto& walls = a.shell().walls;
    const int n = static_cast<int>(walls.size());
    Rng r = RoleRng(root, "bathtub");
    const float want = r.UniformF(1.5f, 1.75f);
    const float width = r.UniformF(0.7f, 0.8f);
    const int first = r.UniformInt(0, n - 1);
    for (int pass = 0; pass < 2; ++pass) {  // corners first, then anywhere
        for (int k = 0; k < 2 * n; ++k) {
            const int wi = (first + k / 2) % n;
            const bool start = k % 2 == 0;
            const WallInfo& w = walls[static_cast<std::size_t>(wi)];
            const float len = std::min(want, w.length_m - 0.05f);
            const bool convex = start ? w.convex_start : w.convex_end;
            if (len < 1.3f || (pass == 0 && !convex)) continue;
            WallQuery q;
            q.wall = wi;
            q.clearance_m = 0.03f;
            if (pass == 0) q.s_m = start ? 0.5f * len + 0.005f : w.length_m - 0.5f * len - 0.005f;
            const std::uint32_t id =
                a.PlaceAgainstWall(BuildBathtub(len, width, r, a.cell_m()), r, q);
            if (id == 0) continue;
            const int corner = pass == 1 ? wi : start ? (wi + n - 1) % n : (wi + 1) % n;
            return TubSpot{id, corner, start};
        }
    }
    return TubSpot{};
}

void ShowerCurtains(SceneAssembler& a, const Rng& root, const TubSpot& tub) {
    Rng r = RoleRng(root, "shower_curtain");
    const AlignedBox3f tb = a.info(tub.id).local_box;
    const float len = tb.sizes().x();
    const float z0 = tb.max().z() + 0.02f;
    const float z1 = std::min(a.shell().height_m - 0.2f, r.UniformF(1.85f, 2.0f));
    const float frac = r.UniformF(0.35f, 0.85f);
    const bool second = r.Bernoulli(0.4);
    const float frac2 = r.UniformF(0.15f, 0.3f);
    const float y = tb.max().y() - 0.045f;
    const std::uint32_t wall = a.wall_id(tub.corner_wall);
    for (int panel = 0; panel < (second ? 2 : 1); ++panel) {
        const bool near = panel == 0 ? tub.at_start : !tub.at_start;
        const float first = second ? std::min(frac, 0.75f - frac2) : frac;
        const float pw = (panel == 0 ? first : frac2) * len;
        for (float shift : {0.02f, 0.08f, 0.15f}) {
            Rng style = r;
            // One rod along the tub: the first panel's reaches the second panel's own piece.
            const float rest = second ? frac2 * len + 0.17f : 0.02f;
            const float rod = panel == 0 ? std::max(pw, len - shift - rest) : pw;
            Draft sc = BuildShowerCurtain(pw, z0, z1, rod, style, a.cell_m());
            const float x =
                near ? tb.min().x() + shift + 0.5f * pw : tb.max().x() - shift - 0.5f * pw;
            const Placement local{near ? 0 : 2, Vector3f(x, y, 0.0f)};
            const std::uint32_t id =
                a.PlaceRelative(std::move(sc), tub.id, local, false, tub.id, 0.0f, false);
            if (id == 0) continue;
            // The rod meets the corner wall; a panel at the far end is held off the tub's wall.
            a.Relate(id, io::kAttachedTo, panel == 0 ? wall : a.wall_id(a.info(tub.id).wall));
            break;
        }
    }
}

/// A vanity: a bathroom counter (with base cabinets) or a vanity cabinet, with a sink.
std::uint32_t Vanity(SceneAssembler& a, const Rng& root, bool counter) {
    Rng r = RoleRng(root, "vanity");
    const Material body = BodyMaterial(r, 0.5);
    if (counter) {
        const std::uint32_t id = CounterRun(a, r, true, false, body);
        if (id != 0) return id;
    }
    for (int attempt = 0; attempt < 4; ++attempt) {
        CabinetSpec spec;
        spec.kind = CabinetKind::kVanity;
        spec.sink_hole = true;
        if (attempt > 0) spec.width_m = 0.6f;
        const std::uint32_t id = AgainstWall(a, r, BuildCabinet(spec, r, a.cell_m()));
        if (id == 0) continue;
        if (!SinkClear(a, r, id, false)) {
            a.RemoveLast();
            continue;
        }
        FillAnchors(a, r, id, false, body);
        return id;
    }
    return 0;
}

}  // namespace

void FurnishBathroom(SceneAssembler& a, const Rng& root) {
    Rng plan = RoleRng(root, "bathroom_plan");
    const TubSpot tub = PlaceTub(a, root);
    if (tub.id != 0) ShowerCurtains(a, root, tub);
    for (int attempt = 0; attempt < 4; ++attempt) {
        Rng r = RoleRng(root, "toilet", attempt);
        const std::uint32_t toilet = AgainstWall(a, r, BuildToilet(r, a.cell_m()));
        if (toilet == 0) continue;
        a.Relate(toilet, io::kConnectedTo, a.wall_id(a.info(toilet).wall));
        break;
    }
    const std::uint32_t vanity = Vanity(a, root, plan.Bernoulli(0.5));
    if (vanity != 0) {
        Rng r = RoleRng(root, "mirror");
        const AlignedBox3f vb = a.scene().objects[vanity - 1].bounds;
        const float vw = a.info(vanity).local_box.sizes().x();
        if (r.Bernoulli(0.8)) {
            Draft mirror = BuildMirror(std::min(0.9f, vw - 0.1f), r, a.cell_m());
            const float centre = vb.max().z() + 0.42f + 0.5f * mirror.Bounds().sizes().z();
            WallQuery q;
            q.wall = a.info(vanity).wall;
            q.s_m = a.AlongWall(vanity);
            q.clearance_m = 0.0f;
            OnWall(a, r, std::move(mirror), centre, io::kAttachedTo, q);
        }
        a.Decorate(vanity, r, BathItems(), r.UniformInt(1, 3));
    }
    Rng cr = RoleRng(root, "bath_cabinet");
    const double kind = cr.Uniform();
    if (kind < 0.4) {
        CabinetSpec spec;
        spec.kind = CabinetKind::kTall;
        AgainstWall(a, cr, BuildCabinet(spec, cr, a.cell_m()));
    } else if (kind < 0.8) {
        CabinetSpec spec;
        spec.kind = CabinetKind::kWall;
        spec.width_m = cr.UniformF(0.4f, 0.6f);
        const float centre = cr.UniformF(1.6f, 1.8f);
        OnWall(a, cr, BuildCabinet(spec, cr, a.cell_m()), centre, io::kAttachedTo);
    }
    FloorExtras(a, root, {SmallKind::kTrashCan, SmallKind::kBasket, SmallKind::kFloorPlant},
                plan.UniformInt(1, 2));
    WallDecor(a, root, plan.Bernoulli(0.25) ? 1 : 0, 0.0);
}

}  // namespace sgf::synth
