// GenerateScene: room shell, doors, windows and curtains, then the room type's contents.
#include "engine/synth/generate.h"

#include <algorithm>
#include <array>

#include "engine/io/label_set.h"
#include "engine/synth/layout.h"
#include "engine/synth/layout_rooms.h"
#include "engine/synth/random.h"
#include "engine/synth/room.h"

namespace sgf::synth {

using Eigen::AlignedBox3f;
using Eigen::Vector3f;

namespace {

/// Wall-local box -> world box for wall `w`.
AlignedBox3f WallBox(const WallInfo& w, const AlignedBox3f& local) {
    return Apply(WallPlacement(w), local);
}

Material WallMaterial(RoomType type, Rng& rng) {
    const bool tiled = (type == RoomType::kBathroom && rng.Bernoulli(0.5)) ||
                       (type == RoomType::kKitchen && rng.Bernoulli(0.2));
    if (!tiled) return WallPaint(rng);
    Material m = WhiteMaterial(rng);
    m.texture = Texture::kTiles;
    m.scale_m = rng.UniformF(0.15f, 0.3f);
    m.albedo2 = m.albedo * 0.93f;
    m.contrast = 0.05f;
    return m;
}

void AddShell(SceneAssembler& a, const Rng& root) {
    const RoomShell& shell = a.shell();
    Rng fr = RoleRng(root, "floor");
    const bool wet = shell.type == RoomType::kKitchen || shell.type == RoomType::kBathroom;
    a.Add(BuildFloor(shell, FloorMaterial(fr, wet), a.cell_m()), Placement{}, false);
    Rng wr = RoleRng(root, "walls");
    const Material paint = WallMaterial(shell.type, wr);
    const bool accent = wr.Bernoulli(0.25);
    const int accent_wall = wr.UniformInt(0, static_cast<int>(shell.walls.size()) - 1);
    const Material accent_paint = WallPaint(wr);
    const int n = static_cast<int>(shell.walls.size());
    for (int i = 0; i < n; ++i) {
        const Material& m = accent && i == accent_wall ? accent_paint : paint;
        a.Add(BuildWall(shell, i, m, a.cell_m()),
              WallPlacement(shell.walls[static_cast<std::size_t>(i)]), false);
    }
    for (int i = 0; i < n; ++i) a.Relate(a.wall_id(i), io::kConnectedTo, a.wall_id((i + 1) % n));
}

void AddOpenings(SceneAssembler& a, const Rng& root) {
    const RoomShell& shell = a.shell();
    int index = 0;
    for (const Opening& o : shell.openings) {
        Rng r = RoleRng(root, o.door ? "door" : "window", index++);
        const WallInfo& w = shell.walls[static_cast<std::size_t>(o.wall)];
        Draft d =
            o.door ? BuildDoor(shell, o, r, a.cell_m()) : BuildWindow(shell, o, r, a.cell_m());
        const std::uint32_t id = a.Add(std::move(d), WallPlacement(w));
        a.Relate(id, io::kBuildIn, a.wall_id(o.wall));
        // Nothing may stand in a door's swing.
        if (o.door)
            a.Block(
                WallBox(w, BoxOf(o.s0_m - 0.1f, 0.0f, 0.0f, o.s1_m + 0.1f, 1.0f, shell.height_m)));
    }
}

/// Curtain panels beside (and a little over) windows, hanging on the wall.
void AddCurtains(SceneAssembler& a, const Rng& root) {
    const RoomShell& shell = a.shell();
    const double p = shell.type == RoomType::kBathroom  ? 0.0
                     : shell.type == RoomType::kKitchen ? 0.45
                                                        : 0.8;
    int index = 0;
    for (const Opening& o : shell.openings) {
        if (o.door) continue;
        Rng r = RoleRng(root, "curtain", index++);
        if (!r.Bernoulli(p)) continue;
        const Material fabric = r.Bernoulli(0.3) ? WhiteMaterial(r) : FabricMaterial(r);
        // Kitchen curtains reach the floor so no counter (whose tap is not checked) goes under.
        const bool long_drop = r.Bernoulli(0.6) || shell.type == RoomType::kKitchen;
        const float z0 = long_drop ? 0.02f : std::max(0.02f, o.z0_m - 0.2f);
        const float z1 = std::min(shell.height_m - 0.08f, o.z1_m + r.UniformF(0.08f, 0.2f));
        const float pw = r.UniformF(0.25f, 0.55f);
        const float over = r.UniformF(0.0f, 0.12f);
        const float standoff = r.UniformF(0.07f, 0.1f);
        const int panels = r.Bernoulli(0.75) ? 2 : 1;
        const float len = shell.walls[static_cast<std::size_t>(o.wall)].length_m;
        for (int k = 0; k < panels; ++k) {
            const float s = k == 0 ? o.s0_m - 0.5f * pw + over : o.s1_m + 0.5f * pw - over;
            if (s - 0.5f * pw - 0.03f < 0.02f || s + 0.5f * pw + 0.03f > len - 0.02f) continue;
            Rng style = r;
            WallQuery q;
            q.wall = o.wall;
            q.s_m = s;
            q.elevation_m = 0.001f;  // a hanging panel, not standing on the floor
            q.gap_m = standoff;
            q.clearance_m = 0.01f;
            const std::uint32_t id =
                a.PlaceAgainstWall(BuildCurtain(pw, z0, z1, fabric, style, a.cell_m()), r, q);
            if (id != 0) a.Relate(id, io::kHangingOn, a.wall_id(o.wall));
        }
    }
    // Tall furniture stays clear of windows (low furniture may stand under a sill).
    for (const Opening& o : shell.openings) {
        if (o.door) continue;
        const WallInfo& w = shell.walls[static_cast<std::size_t>(o.wall)];
        const float top = std::min(shell.height_m, o.z1_m + 0.25f);
        a.Block(
            WallBox(w, BoxOf(o.s0_m - 0.05f, 0.0f, o.z0_m - 0.05f, o.s1_m + 0.05f, 0.45f, top)));
    }
}

}  // namespace

RoomType RoomTypeForSeed(std::uint64_t seed) {
    return kRoomCycle[static_cast<std::size_t>(seed % kRoomCycle.size())];
}

bool InsideRoom(const Scene& scene, const Eigen::Vector2f& xy, float margin_m) {
    return OutlineContains(scene.floor_polygon, xy) &&
           OutlineDistance(scene.floor_polygon, xy) >= margin_m;
}

Scene GenerateScene(const SceneParams& params, std::uint64_t seed) {
    const Rng root(seed);
    const RoomType type = params.room_type >= 0 && params.room_type < kNumRoomTypes
                              ? static_cast<RoomType>(params.room_type)
                              : RoomTypeForSeed(seed);
    Rng shell_rng = RoleRng(root, "shell");
    RoomShell shell = MakeRoomShell(params, type, shell_rng);
    Rng openings_rng = RoleRng(root, "openings");
    ChooseOpenings(&shell, openings_rng);
    SceneAssembler a(params, std::move(shell), seed);
    AddShell(a, root);
    AddOpenings(a, root);
    AddCurtains(a, root);
    switch (type) {
        case RoomType::kBedroom:
            FurnishBedroom(a, root);
            break;
        case RoomType::kLivingRoom:
            FurnishLivingRoom(a, root);
            break;
        case RoomType::kOffice:
            FurnishOffice(a, root);
            break;
        case RoomType::kKitchen:
            FurnishKitchen(a, root);
            break;
        case RoomType::kBathroom:
            FurnishBathroom(a, root);
            break;
    }
    Rng light_rng = RoleRng(root, "lights");
    return a.Finish(light_rng);
}

}  // namespace sgf::synth
