#pragma once
/// Room contents of the scene generator: furniture groups (table and chairs, desk and chair,
/// bed and nightstands, sofa corner) and the furnishing of each room type. Every group and
/// item draws from its own RoleRng stream, so adding one does not reshuffle the others.

#include <cstdint>
#include <vector>

#include "engine/synth/layout.h"
#include "engine/synth/random.h"

namespace sgf::synth {

// ---------------------------------------------------------------------------------------------
// Groups (layout_groups.cpp); each returns the main object's id or 0 when it did not fit.

/// A table (free-standing) with up to `max_chairs` identical chairs facing it.
std::uint32_t TableWithChairs(SceneAssembler& a, Rng& rng, TableKind kind, ChairKind chair,
                              int max_chairs);
/// A desk against a wall with a chair in front and things on it.
std::uint32_t DeskWithChair(SceneAssembler& a, Rng& rng, ChairKind chair);
/// A bed against a wall with pillows (part of it) and nightstands beside it.
std::uint32_t BedWithNightstands(SceneAssembler& a, Rng& rng, bool single);
/// A single bed with pillows in the open (at least 5 cm from the walls), for rooms whose doors,
/// windows and curtains leave no wall for one.
std::uint32_t FreeStandingBed(SceneAssembler& a, Rng& rng);
/// A sofa against a wall with cushions, a coffee table in front and armchairs beside it.
std::uint32_t SofaGroup(SceneAssembler& a, Rng& rng, float width_m, bool coffee_table,
                        int armchairs);
/// A bookshelf against a wall with books and ornaments on its boards.
std::uint32_t ShelfWithBooks(SceneAssembler& a, Rng& rng);
/// `draft` against any wall, standing on the floor, decorated with `count` of `items`.
std::uint32_t AgainstWall(SceneAssembler& a, Rng& rng, Draft draft,
                          const std::vector<SmallKind>& items = {}, int count = 0);
/// An item on a wall (picture, clock, mirror, TV) at `centre_z_m`: hanging on or attached to
/// (`predicate`) its wall.
std::uint32_t OnWall(SceneAssembler& a, Rng& rng, Draft draft, float centre_z_m, int predicate,
                     WallQuery q = {});
/// Up to `count` floor items of `kinds` against walls.
void FloorExtras(SceneAssembler& a, const Rng& root, const std::vector<SmallKind>& kinds,
                 int count);
/// `pictures` pictures (hanging on walls) and maybe a clock.
void WallDecor(SceneAssembler& a, const Rng& root, int pictures, double clock_probability);

/// Small things per supporter kind.
const std::vector<SmallKind>& DeskItems();
const std::vector<SmallKind>& TableItems();
const std::vector<SmallKind>& ShelfItems();
const std::vector<SmallKind>& CounterItems();
const std::vector<SmallKind>& BathItems();

// ---------------------------------------------------------------------------------------------
// Room types (layout_dry.cpp, layout_wet.cpp)

void FurnishBedroom(SceneAssembler& a, const Rng& root);
void FurnishLivingRoom(SceneAssembler& a, const Rng& root);
void FurnishOffice(SceneAssembler& a, const Rng& root);
void FurnishKitchen(SceneAssembler& a, const Rng& root);
void FurnishBathroom(SceneAssembler& a, const Rng& root);

}  // namespace sgf::synth
