#pragma once
/// Scene generation entry points beyond scene.h's GenerateScene, for the capture side and tests.

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "engine/synth/scene.h"

namespace sgf::synth {

/// Six room types in which bathrooms (the only source of toilets, tubs and shower curtains) are
/// a third: the mix of RoomTypeForSeed and of a dataset's blocks (BalancedRoomType).
inline constexpr std::array<RoomType, 6> kRoomCycle = {RoomType::kBedroom,    RoomType::kBathroom,
                                                       RoomType::kLivingRoom, RoomType::kKitchen,
                                                       RoomType::kBathroom,   RoomType::kOffice};

/// The room type GenerateScene uses for `seed` when params.room_type is -1: kRoomCycle at
/// seed mod 6. Consecutive seeds are balanced; a dataset's scene seeds (SceneSeed) are hashes,
/// so a dataset balances its types itself (BalancedRoomType).
RoomType RoomTypeForSeed(std::uint64_t seed);

/// True when the floor point `xy` (world, metres) is inside the room outline and at least
/// `margin_m` from every wall's inner face.
bool InsideRoom(const Scene& scene, const Eigen::Vector2f& xy, float margin_m);

}  // namespace sgf::synth
