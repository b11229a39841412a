#pragma once
/// Scene generation entry points beyond scene.h's GenerateScene, for the capture side and tests.

#include <cstdint>

#include <Eigen/Core>

#include "engine/synth/scene.h"

namespace sgf::synth {

/// The room type GenerateScene uses for `seed` when params.room_type is -1: a fixed cycle of
/// six (bedroom, bathroom, living room, kitchen, bathroom, office), so any run of consecutive
/// seeds is balanced and bathrooms (the only source of toilets, tubs and shower curtains) are
/// a third of the scenes.
RoomType RoomTypeForSeed(std::uint64_t seed);

/// True when the floor point `xy` (world, metres) is inside the room outline and at least
/// `margin_m` from every wall's inner face.
bool InsideRoom(const Scene& scene, const Eigen::Vector2f& xy, float margin_m);

}  // namespace sgf::synth
