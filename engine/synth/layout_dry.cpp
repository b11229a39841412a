// Bedrooms, living rooms and offices.
#include <algorithm>

#include "engine/io/label_set.h"
#include "engine/synth/layout_rooms.h"

namespace sgf::synth {

namespace {

float Area(const SceneAssembler& a) {
    float area = 0.0f;
    const auto& p = a.shell().polygon;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& u = p[i];
        const auto& v = p[(i + 1) % p.size()];
        area += u.x() * v.y() - v.x() * u.y();
    }
    return 0.5f * area;
}

std::uint32_t MiniFridge(SceneAssembler& a, const Rng& root, double probability) {
    Rng r = RoleRng(root, "mini_fridge");
    if (!r.Bernoulli(probability)) return 0;
    const int items = r.UniformInt(0, 1);
    return AgainstWall(a, r, BuildRefrigerator(true, r, a.cell_m()), TableItems(), items);
}

std::uint32_t Cabinet(SceneAssembler& a, Rng& r, CabinetKind kind, int items) {
    CabinetSpec spec;
    spec.kind = kind;
    return AgainstWall(a, r, BuildCabinet(spec, r, a.cell_m()), TableItems(), items);
}

}  // namespace

void FurnishBedroom(SceneAssembler& a, const Rng& root) {
    Rng plan = RoleRng(root, "bedroom_plan");
    const bool twin = plan.Bernoulli(0.6);
    const bool single = twin || plan.Bernoulli(0.2);
    // The bed is the room: retry with other draws (and a single bed) until one fits.
    std::uint32_t bed = 0;
    for (int attempt = 0; attempt < 4 && bed == 0; ++attempt) {
        Rng r = RoleRng(root, "bed", attempt);
        bed = BedWithNightstands(a, r, single || attempt >= 2);
    }
    for (int attempt = 0; twin && attempt < 3; ++attempt) {
        Rng r = RoleRng(root, "bed", 10 + attempt);
        const std::uint32_t second = BedWithNightstands(a, r, true);
        if (second != 0) {
            bed = bed != 0 ? bed : second;
            break;
        }
    }
    // Small rooms with a door and several curtained windows can leave no wall for a bed. The
    // bed then stands in the open; rooms that found a wall above are unchanged by this.
    for (int attempt = 0; attempt < 4 && bed == 0; ++attempt) {
        Rng r = RoleRng(root, "bed", 20 + attempt);
        bed = FreeStandingBed(a, r);
    }
    if (plan.Bernoulli(0.85)) {
        Rng r = RoleRng(root, "wardrobe");
        Cabinet(a, r, CabinetKind::kWardrobe, 0);
    }
    if (plan.Bernoulli(0.5)) {
        Rng r = RoleRng(root, "dresser");
        Cabinet(a, r, CabinetKind::kSideboard, r.UniformInt(1, 3));
    }
    if (plan.Bernoulli(0.5)) {
        Rng r = RoleRng(root, "desk");
        DeskWithChair(a, r, r.Bernoulli(0.5) ? ChairKind::kOffice : ChairKind::kDining);
    }
    if (plan.Bernoulli(0.4)) {
        Rng r = RoleRng(root, "bookshelf");
        ShelfWithBooks(a, r);
    }
    if (plan.Bernoulli(0.25)) {
        Rng r = RoleRng(root, "armchair");
        AgainstWall(a, r, BuildChair(ChairKind::kArmchair, r, a.cell_m()));
    }
    if (plan.Bernoulli(0.35)) {
        Rng r = RoleRng(root, "sofa");
        SofaGroup(a, r, r.UniformF(1.2f, 1.6f), false, 0);
    }
    MiniFridge(a, root, 0.15);
    FloorExtras(a, root,
                {SmallKind::kFloorLamp, SmallKind::kFloorPlant, SmallKind::kBasket,
                 SmallKind::kOttoman, SmallKind::kTrashCan},
                plan.UniformInt(1, 3));
    WallDecor(a, root, plan.UniformInt(1, 3), 0.2);
}

void FurnishLivingRoom(SceneAssembler& a, const Rng& root) {
    Rng plan = RoleRng(root, "living_plan");
    std::uint32_t sofa = 0;
    const int armchairs = plan.UniformInt(0, 2);
    for (int attempt = 0; attempt < 4 && sofa == 0; ++attempt) {
        Rng r = RoleRng(root, "sofa", attempt);
        sofa = SofaGroup(a, r, attempt >= 2 ? 1.5f : 0.0f, plan.Bernoulli(0.9), armchairs);
    }
    const bool second_sofa = plan.Bernoulli(0.8);
    for (int attempt = 0; second_sofa && attempt < 3; ++attempt) {
        Rng r = RoleRng(root, "sofa", 10 + attempt);
        if (SofaGroup(a, r, r.UniformF(1.2f, 1.8f), false, 0) != 0) break;
    }
    if (plan.Bernoulli(0.8)) {
        Rng r = RoleRng(root, "tv_cabinet");
        const std::uint32_t cab = Cabinet(a, r, CabinetKind::kSideboard, 0);
        if (cab != 0 && r.Bernoulli(0.7)) {
            a.Decorate(cab, r, {SmallKind::kTv}, 1);
        } else {
            Draft tv = BuildSmall(SmallKind::kWallTv, Eigen::Vector3f(3, 3, 3), r, a.cell_m());
            const float centre = r.UniformF(1.2f, 1.5f);
            OnWall(a, r, std::move(tv), centre, io::kAttachedTo);
        }
        if (cab != 0) a.Decorate(cab, r, TableItems(), r.UniformInt(0, 2));
    }
    const int shelves = plan.Bernoulli(0.75) ? plan.UniformInt(1, 2) : 0;
    for (int i = 0; i < shelves; ++i) {
        Rng r = RoleRng(root, "bookshelf", i);
        ShelfWithBooks(a, r);
    }
    if (plan.Bernoulli(0.5)) {
        Rng r = RoleRng(root, "side_table");
        AgainstWall(a, r, BuildTable(TableKind::kSide, r, a.cell_m()),
                    {SmallKind::kLamp, SmallKind::kPlant, SmallKind::kVase}, 1);
    }
    if (plan.Bernoulli(0.35)) {
        Rng r = RoleRng(root, "daybed");
        BedWithNightstands(a, r, true);
    }
    if (plan.Bernoulli(Area(a) > 20.0f ? 0.5 : 0.15)) {
        Rng r = RoleRng(root, "dining");
        TableWithChairs(a, r, TableKind::kDining, ChairKind::kDining, r.UniformInt(2, 6));
    }
    MiniFridge(a, root, 0.2);
    FloorExtras(a, root,
                {SmallKind::kFloorLamp, SmallKind::kFloorPlant, SmallKind::kFloorPlant,
                 SmallKind::kOttoman, SmallKind::kBasket},
                plan.UniformInt(1, 3));
    WallDecor(a, root, plan.UniformInt(1, 3), 0.3);
}

void FurnishOffice(SceneAssembler& a, const Rng& root) {
    Rng plan = RoleRng(root, "office_plan");
    const int desks = std::clamp(1 + static_cast<int>(Area(a) / 9.0f), 1, 4);
    for (int i = 0; i < desks; ++i) {
        Rng r = RoleRng(root, "desk", i);
        DeskWithChair(a, r, r.Bernoulli(0.75) ? ChairKind::kOffice : ChairKind::kDining);
    }
    const int shelves = plan.UniformInt(1, 3);
    for (int i = 0; i < shelves; ++i) {
        Rng r = RoleRng(root, "bookshelf", i);
        ShelfWithBooks(a, r);
    }
    const int files = plan.UniformInt(1, 2);
    for (int i = 0; i < files; ++i) {
        Rng r = RoleRng(root, "file_cabinet", i);
        Cabinet(a, r, CabinetKind::kFile, r.UniformInt(0, 2));
    }
    if (plan.Bernoulli(0.4)) {
        Rng r = RoleRng(root, "meeting");
        const TableKind kind = r.Bernoulli(0.5) ? TableKind::kMeeting : TableKind::kDining;
        TableWithChairs(a, r, kind, ChairKind::kDining, r.UniformInt(2, 6));
    }
    if (plan.Bernoulli(0.6)) {
        Rng r = RoleRng(root, "sofa");
        SofaGroup(a, r, 0.0f, r.Bernoulli(0.5), 0);
    }
    if (plan.Bernoulli(0.6)) {
        Rng r = RoleRng(root, "guest_bed");
        BedWithNightstands(a, r, true);
    }
    if (plan.Bernoulli(0.3)) {
        Rng r = RoleRng(root, "tall_cabinet");
        Cabinet(a, r, CabinetKind::kTall, 0);
    }
    MiniFridge(a, root, 0.6);
    FloorExtras(a, root, {SmallKind::kFloorPlant, SmallKind::kTrashCan, SmallKind::kBox},
                plan.UniformInt(1, 3));
    WallDecor(a, root, plan.UniformInt(1, 2), 0.4);
}

}  // namespace sgf::synth
