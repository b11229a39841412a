#pragma once
/// The room shell of the scene generator: outline (rectangle or L), one wall slab per straight
/// edge (outside the outline, with real openings), the floor, and the doors and windows built
/// into the openings. Wall-local frame: x = distance along the wall from its start vertex, y
/// towards the room (the slab occupies -thickness..0), z up; WallPlacement maps it to the world.

#include <vector>

#include <Eigen/Core>

#include "engine/synth/furniture.h"
#include "engine/synth/scene.h"
#include "engine/synth/shapes.h"

namespace sgf::synth {

class Rng;

/// One straight wall: the outline edge from `start_m` to `end_m` (room on its left).
struct WallInfo {
    Eigen::Vector2f start_m = Eigen::Vector2f::Zero();
    Eigen::Vector2f end_m = Eigen::Vector2f::Zero();
    Eigen::Vector2f dir = Eigen::Vector2f::UnitX();     ///< unit, start to end (axis-aligned)
    Eigen::Vector2f inward = Eigen::Vector2f::UnitY();  ///< unit normal into the room
    float length_m = 0.0f;
    bool convex_start = true;  ///< the corner at start_m is convex (90 deg inside)
    bool convex_end = true;
    std::uint32_t id = 0;  ///< object id once added
};

/// A door or window opening in a wall, in wall-local coordinates, metres.
struct Opening {
    int wall = 0;
    float s0_m = 0.0f, s1_m = 0.0f;  ///< along the wall
    float z0_m = 0.0f, z1_m = 0.0f;  ///< bottom (0 for doors) and top
    bool door = false;
};

/// Outline, walls and openings of a room.
struct RoomShell {
    RoomType type = RoomType::kBedroom;
    bool l_shaped = false;
    std::vector<Eigen::Vector2f> polygon;  ///< counter-clockwise, metres
    std::vector<WallInfo> walls;           ///< walls[i] runs polygon[i] -> polygon[i+1]
    std::vector<Opening> openings;
    float height_m = 2.6f;
    float thickness_m = 0.1f;
};

/// Draws the outline (sides within the type's range clamped to params) and the walls.
RoomShell MakeRoomShell(const SceneParams& params, RoomType type, Rng& rng);
/// Adds doors (1-2) and windows (0-3 by room type) to `shell`, clear of corners and each other.
void ChooseOpenings(RoomShell* shell, Rng& rng);

/// Wall-local to world for `wall`.
Placement WallPlacement(const WallInfo& wall);
/// Wall `index` as boxes around its openings, in wall-local coordinates.
Draft BuildWall(const RoomShell& shell, int index, const Material& paint, float cell_m);
/// The floor (top surface only, z = 0), in world coordinates.
Draft BuildFloor(const RoomShell& shell, const Material& material, float cell_m);
/// door: frame (casing and lining) + panel + handle, in wall-local coordinates.
Draft BuildDoor(const RoomShell& shell, const Opening& opening, Rng& rng, float cell_m);
/// window: lining + frame + glass + mullions + sill, in wall-local coordinates.
Draft BuildWindow(const RoomShell& shell, const Opening& opening, Rng& rng, float cell_m);

/// True when `p` is inside `polygon` (even-odd rule; the boundary is ambiguous).
bool OutlineContains(const std::vector<Eigen::Vector2f>& polygon, const Eigen::Vector2f& p);
/// Distance from `p` to the nearest edge of `polygon`, metres.
float OutlineDistance(const std::vector<Eigen::Vector2f>& polygon, const Eigen::Vector2f& p);

}  // namespace sgf::synth
