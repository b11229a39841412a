#pragma once
/// Placement engine of the scene generator: turns drafts into scene objects, keeps an
/// occupancy of world boxes (objects and keep-out zones in front of doors and windows), finds
/// free spots against walls, in the open and on support surfaces, and records relationships.
/// All rotations are quarter turns, so world boxes are exact and axis-aligned.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/synth/furniture.h"
#include "engine/synth/room.h"
#include "engine/synth/scene.h"

namespace sgf::synth {

class Rng;

/// Where to look for a spot against a wall.
struct WallQuery {
    int wall = -1;                    ///< wall index, or -1: any (drawn by length)
    std::optional<float> s_m;         ///< fixed centre along the wall, metres
    float elevation_m = 0.0f;         ///< height of the object's local z = 0, metres
    float gap_m = 0.01f;              ///< between the wall and the object's back, metres
    float clearance_m = 0.05f;        ///< to other objects, metres
    float corner_probability = 0.3f;  ///< chance to push the object into a corner
    int tries = 40;
};

/// A spot found against a wall.
struct WallSpot {
    Placement placement;
    int wall = 0;
    float s_m = 0.0f;  ///< centre along the wall, metres
};

/// What is known about a placed object.
struct PlacedInfo {
    Placement placement;
    Eigen::AlignedBox3f local_box;
    std::vector<Surface> surfaces;  ///< local frame
    std::vector<Anchor> anchors;    ///< local frame
    int wall = -1;                  ///< the wall it stands against, or -1
};

/// Builds a Scene object by object.
class SceneAssembler {
public:
    SceneAssembler(const SceneParams& params, RoomShell shell, std::uint64_t seed);

    const RoomShell& shell() const { return shell_; }
    float cell_m() const { return cell_m_; }
    std::uint32_t floor_id() const { return floor_id_; }
    const Scene& scene() const { return scene_; }
    const PlacedInfo& info(std::uint32_t id) const { return info_[id - 1]; }

    /// Adds `draft` placed by `placement` (ids, bounds); occupies its box unless `occupy` is
    /// false. Returns the new object id.
    std::uint32_t Add(Draft draft, const Placement& placement, bool occupy = true);
    /// Records `subject predicate object`.
    void Relate(std::uint32_t subject, int predicate, std::uint32_t object);
    /// Marks `box` (world) as a keep-out zone.
    void Block(const Eigen::AlignedBox3f& box);
    /// True when `box` (world) is inside the room and clear of occupants (other than `ignore`)
    /// by `clearance_m`; keep-out zones count unless `zones` is false.
    bool Fits(const Eigen::AlignedBox3f& box, float clearance_m, std::uint32_t ignore = 0,
              bool zones = true) const;

    /// A spot for `draft` with its back against a wall.
    std::optional<WallSpot> FindWallSpot(const Draft& draft, Rng& rng, const WallQuery& q) const;
    /// A spot anywhere on the floor, at least `wall_clearance_m` from the walls.
    std::optional<Placement> FindFreeSpot(const Draft& draft, Rng& rng, float wall_clearance_m,
                                          float clearance_m, int tries) const;
    /// Places `draft` against a wall, standing on the floor (or at q.elevation_m without a
    /// floor relation). Returns its id or 0.
    std::uint32_t PlaceAgainstWall(Draft draft, Rng& rng, const WallQuery& q);
    /// Places `draft` at `placement` relative to object `parent` (0: world) if it fits (ignoring
    /// `ignore`); standing on the floor when `on_floor`. Returns its id or 0.
    std::uint32_t PlaceRelative(Draft draft, std::uint32_t parent, const Placement& placement,
                                bool on_floor, std::uint32_t ignore = 0, float clearance_m = 0.02f,
                                bool zones = true);
    /// Adds `draft` at `placement` in the frame of `parent` without checks: sub-objects that
    /// the parent was built around (base cabinets, sinks, pillows). Returns its id.
    std::uint32_t AddChild(Draft draft, std::uint32_t parent, const Placement& placement);
    /// Removes the object added last (its occupancy and relationships too).
    void RemoveLast();
    /// Object id of wall `index` (walls are added in shell order), or 0.
    std::uint32_t wall_id(int index) const;
    /// Distance of the centre of object `id` along its wall from the wall's start, metres.
    float AlongWall(std::uint32_t id) const;
    /// Puts up to `count` small objects of `kinds` on the surfaces of `owner` (supported by).
    int Decorate(std::uint32_t owner, Rng& rng, const std::vector<SmallKind>& kinds, int count);

    /// The scene, with lights; the assembler is spent afterwards.
    Scene Finish(Rng& rng);

private:
    struct Occupant {
        Eigen::AlignedBox3f box;
        std::uint32_t id = 0;  ///< 0: keep-out zone
    };
    bool InsideRoom(const Eigen::AlignedBox3f& box) const;

    SceneParams params_;
    RoomShell shell_;
    float cell_m_;
    Scene scene_;
    std::vector<PlacedInfo> info_;
    std::vector<Occupant> occupants_;
    std::vector<std::uint32_t> wall_ids_;
    std::uint32_t floor_id_ = 0;
};

/// A stream for one role of the generator (e.g. "bed", 2), independent of every other role.
Rng RoleRng(const Rng& root, const char* role, int index = 0);

}  // namespace sgf::synth
