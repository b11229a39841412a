#include "engine/synth/layout.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/io/label_set.h"
#include "engine/synth/random.h"

namespace sgf::synth {

using Eigen::AlignedBox3f;
using Eigen::Vector2f;
using Eigen::Vector3f;

Rng RoleRng(const Rng& root, const char* role, int index) {
    std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a
    for (const char* c = role; *c != '\0'; ++c) {
        h = (h ^ static_cast<unsigned char>(*c)) * 0x100000001B3ull;
    }
    return root.Fork(h ^ (static_cast<std::uint64_t>(index) * 0xD6E8FEB86659FD93ull));
}

SceneAssembler::SceneAssembler(const SceneParams& params, RoomShell shell, std::uint64_t seed)
    : params_(params), shell_(std::move(shell)), cell_m_(params.mesh_cell_m) {
    scene_.seed = seed;
    scene_.room_type = shell_.type;
    scene_.l_shaped = shell_.l_shaped;
    scene_.floor_polygon = shell_.polygon;
    scene_.wall_height_m = shell_.height_m;
}

std::uint32_t SceneAssembler::Add(Draft draft, const Placement& placement, bool occupy) {
    const auto id = static_cast<std::uint32_t>(scene_.objects.size() + 1);
    PlacedInfo info;
    info.placement = placement;
    info.local_box = draft.Bounds();
    info.surfaces = std::move(draft.surfaces);
    info.anchors = std::move(draft.anchors);
    SceneObject object;
    object.id = id;
    object.class_id = draft.class_id;
    for (ObjectPart& part : draft.parts) {
        Transform(placement, &part.mesh);
        for (Solid& solid : part.solids) solid.box = Apply(placement, solid.box);
        part.mesh.ids.assign(part.mesh.positions.size(), id);
        for (const Vector3f& p : part.mesh.positions) object.bounds.extend(p);
    }
    object.parts = std::move(draft.parts);
    if (occupy) occupants_.push_back({object.bounds, id});
    if (object.class_id == cls::kFloor) floor_id_ = id;
    if (object.class_id == cls::kWall) wall_ids_.push_back(id);
    scene_.objects.push_back(std::move(object));
    info_.push_back(std::move(info));
    return id;
}

void SceneAssembler::Relate(std::uint32_t subject, int predicate, std::uint32_t object) {
    if (subject == 0 || object == 0 || subject == object) return;
    scene_.relationships.push_back(Relationship{subject, object, predicate});
}

void SceneAssembler::Block(const AlignedBox3f& box) { occupants_.push_back({box, 0}); }

bool SceneAssembler::InsideRoom(const AlignedBox3f& box) const {
    const Vector2f lo = box.min().head<2>(), hi = box.max().head<2>();
    const Vector2f corners[4] = {lo, hi, Vector2f(lo.x(), hi.y()), Vector2f(hi.x(), lo.y())};
    for (const Vector2f& c : corners) {
        if (!OutlineContains(shell_.polygon, c)) return false;
    }
    // A reflex corner of an L can poke into a box whose corners are all inside.
    for (const Vector2f& v : shell_.polygon) {
        if (v.x() > lo.x() + 1e-4f && v.x() < hi.x() - 1e-4f && v.y() > lo.y() + 1e-4f &&
            v.y() < hi.y() - 1e-4f) {
            return false;
        }
    }
    return true;
}

bool SceneAssembler::Fits(const AlignedBox3f& box, float clearance_m, std::uint32_t ignore,
                          bool zones) const {
    if (!InsideRoom(box)) return false;
    const Vector3f grow(clearance_m, clearance_m, 0.0f);
    const Vector3f lo = box.min() - grow, hi = box.max() + grow;
    constexpr float kEps = 1e-4f;
    for (const Occupant& o : occupants_) {
        if (o.id != 0 && o.id == ignore) continue;
        if (o.id == 0 && !zones) continue;
        const bool overlap = (lo.array() < o.box.max().array() - kEps).all() &&
                             (o.box.min().array() < hi.array() - kEps).all();
        if (overlap) return false;
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// Spots

std::optional<WallSpot> SceneAssembler::FindWallSpot(const Draft& draft, Rng& rng,
                                                     const WallQuery& q) const {
    const AlignedBox3f b = draft.Bounds();
    const float width = b.sizes().x(), cx = b.center().x();
    float total = 0.0f;
    for (const WallInfo& w : shell_.walls) total += w.length_m;
    const int tries = (q.wall >= 0 && q.s_m) ? 1 : q.tries;
    for (int t = 0; t < tries; ++t) {
        const float pick = rng.UniformF(0.0f, total);
        const float u = rng.UniformF(0.0f, 1.0f);
        const bool corner = rng.Bernoulli(q.corner_probability);
        const bool low_end = rng.Bernoulli(0.5);
        int index = q.wall;
        if (index < 0) {
            float acc = 0.0f;
            for (std::size_t i = 0; i < shell_.walls.size(); ++i) {
                acc += shell_.walls[i].length_m;
                index = static_cast<int>(i);
                if (pick < acc) break;
            }
        }
        const WallInfo& w = shell_.walls[static_cast<std::size_t>(index)];
        if (width > w.length_m - 0.01f) continue;
        const float lo = 0.5f * width + 0.005f, hi = w.length_m - 0.5f * width - 0.005f;
        float s = corner ? (low_end ? lo : hi) : lo + u * (hi - lo);
        if (q.s_m) s = *q.s_m;
        const Vector2f xy = w.start_m + (s - cx) * w.dir + (q.gap_m - b.min().y()) * w.inward;
        Placement p;
        p.quarter_turns = QuarterTurnsOf(w.dir);
        p.offset_m = Vector3f(xy.x(), xy.y(), q.elevation_m);
        if (Fits(Apply(p, b), q.clearance_m)) return WallSpot{p, index, s};
    }
    return std::nullopt;
}

std::optional<Placement> SceneAssembler::FindFreeSpot(const Draft& draft, Rng& rng,
                                                      float wall_clearance_m, float clearance_m,
                                                      int tries) const {
    const AlignedBox3f b = draft.Bounds();
    Eigen::AlignedBox2f room;
    for (const Vector2f& v : shell_.polygon) room.extend(v);
    const Vector3f grow(wall_clearance_m, wall_clearance_m, 0.0f);
    for (int t = 0; t < tries; ++t) {
        const int turns = rng.UniformInt(0, 3);
        const float x = rng.UniformF(room.min().x(), room.max().x());
        const float y = rng.UniformF(room.min().y(), room.max().y());
        const Vector3f c = Apply(Placement{turns, Vector3f::Zero()}, b).center();
        const Placement p{turns, Vector3f(x - c.x(), y - c.y(), 0.0f)};
        const AlignedBox3f box = Apply(p, b);
        if (!InsideRoom(AlignedBox3f(box.min() - grow, box.max() + grow))) continue;
        if (Fits(box, clearance_m)) return p;
    }
    return std::nullopt;
}

std::uint32_t SceneAssembler::PlaceAgainstWall(Draft draft, Rng& rng, const WallQuery& q) {
    const std::optional<WallSpot> spot = FindWallSpot(draft, rng, q);
    if (!spot) return 0;
    const std::uint32_t id = Add(std::move(draft), spot->placement);
    info_[id - 1].wall = spot->wall;
    if (q.elevation_m == 0.0f) Relate(id, io::kStandingOn, floor_id_);
    return id;
}

std::uint32_t SceneAssembler::PlaceRelative(Draft draft, std::uint32_t parent,
                                            const Placement& placement, bool on_floor,
                                            std::uint32_t ignore, float clearance_m, bool zones) {
    const Placement world = parent != 0 ? Compose(info(parent).placement, placement) : placement;
    if (!Fits(Apply(world, draft.Bounds()), clearance_m, ignore, zones)) return 0;
    const std::uint32_t id = Add(std::move(draft), world);
    if (on_floor) Relate(id, io::kStandingOn, floor_id_);
    return id;
}

std::uint32_t SceneAssembler::AddChild(Draft draft, std::uint32_t parent,
                                       const Placement& placement) {
    return Add(std::move(draft), Compose(info(parent).placement, placement));
}

void SceneAssembler::RemoveLast() {
    const auto id = static_cast<std::uint32_t>(scene_.objects.size());
    if (id == 0) return;
    SGF_ASSERT(scene_.objects.back().class_id != cls::kWall);
    scene_.objects.pop_back();
    info_.pop_back();
    std::erase_if(occupants_, [id](const Occupant& o) { return o.id == id; });
    std::erase_if(scene_.relationships,
                  [id](const Relationship& r) { return r.subject == id || r.object == id; });
}

std::uint32_t SceneAssembler::wall_id(int index) const {
    if (index < 0 || static_cast<std::size_t>(index) >= wall_ids_.size()) return 0;
    return wall_ids_[static_cast<std::size_t>(index)];
}

float SceneAssembler::AlongWall(std::uint32_t id) const {
    const int wall = info(id).wall;
    if (wall < 0) return 0.0f;
    const WallInfo& w = shell_.walls[static_cast<std::size_t>(wall)];
    const Vector2f centre = scene_.objects[id - 1].bounds.center().head<2>();
    return (centre - w.start_m).dot(w.dir);
}

int SceneAssembler::Decorate(std::uint32_t owner, Rng& rng, const std::vector<SmallKind>& kinds,
                             int count) {
    const std::vector<Surface> surfaces = info(owner).surfaces;  // copy: Add grows info_
    const Placement owner_p = info(owner).placement;
    if (surfaces.empty() || kinds.empty()) return 0;
    int placed = 0;
    for (int attempt = 0; attempt < 4 * count && placed < count; ++attempt) {
        const Surface& s = surfaces[static_cast<std::size_t>(
            rng.UniformInt(0, static_cast<int>(surfaces.size()) - 1))];
        const SmallKind kind =
            kinds[static_cast<std::size_t>(rng.UniformInt(0, static_cast<int>(kinds.size()) - 1))];
        const Vector2f size = s.rect_m.sizes();
        Draft item =
            BuildSmall(kind, Vector3f(size.x(), size.y(), s.clear_m - 0.01f), rng, cell_m_);
        const int turns = FacesFront(kind) ? 0 : rng.UniformInt(0, 3);
        const float u = rng.UniformF(0.0f, 1.0f);
        const float v = rng.UniformF(0.0f, FacesFront(kind) ? 0.25f : 1.0f);
        const AlignedBox3f rb = Apply(Placement{turns, Vector3f::Zero()}, item.Bounds());
        if (rb.sizes().x() > size.x() || rb.sizes().y() > size.y() ||
            rb.sizes().z() > s.clear_m - 0.005f) {
            continue;
        }
        const float x0 = s.rect_m.min().x() - rb.min().x(), x1 = s.rect_m.max().x() - rb.max().x();
        const float y0 = s.rect_m.min().y() - rb.min().y(), y1 = s.rect_m.max().y() - rb.max().y();
        const Placement local{
            turns, Vector3f(x0 + u * (x1 - x0), y0 + v * (y1 - y0), s.z_m - rb.min().z())};
        const Placement world = Compose(owner_p, local);
        if (!Fits(Apply(world, item.Bounds()), 0.01f, owner)) continue;
        const std::uint32_t id = Add(std::move(item), world);
        Relate(id, io::kSupportedBy, owner);
        ++placed;
    }
    return placed;
}

Scene SceneAssembler::Finish(Rng& rng) {
    Eigen::AlignedBox2f room;
    for (const Vector2f& v : shell_.polygon) room.extend(v);
    const float area = room.volume();
    const int lights = std::clamp(1 + (area > 14.0f ? 1 : 0) + (area > 30.0f ? 1 : 0), 1, 3);
    scene_.ambient = rng.UniformF(0.3f, 0.4f);
    for (int i = 0, tries = 0; i < lights && tries < 200; ++tries) {
        const float x = rng.UniformF(room.min().x(), room.max().x());
        const float y = rng.UniformF(room.min().y(), room.max().y());
        const float k = rng.UniformF(0.85f, 1.1f);
        const Vector2f p(x, y);
        if (!OutlineContains(shell_.polygon, p) || OutlineDistance(shell_.polygon, p) < 0.5f) {
            continue;
        }
        PointLight light;
        light.position_m = Vector3f(x, y, shell_.height_m - 0.3f);
        light.intensity = (1.0f - scene_.ambient) * k / static_cast<float>(lights);
        scene_.lights.push_back(light);
        ++i;
    }
    return std::move(scene_);
}

}  // namespace sgf::synth
