#pragma once
/// Object builders of the scene generator. Each makes one object instance from parts, in the
/// object's local frame: x across, y depth with the front at +y (the back at -y goes against a
/// wall), z up, origin at the footprint centre on the floor. Sizes and styles are drawn from
/// the Rng within plausible ranges; colours come from the shared palettes of material.h.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/synth/material.h"
#include "engine/synth/scene.h"
#include "engine/synth/shapes.h"

namespace sgf::synth {

class Rng;

/// Class ids (indices into io::kClassNames; checked against it in furniture.cpp).
namespace cls {
inline constexpr int kWall = 0, kFloor = 1, kCabinet = 2, kBed = 3, kChair = 4, kSofa = 5;
inline constexpr int kTable = 6, kDoor = 7, kWindow = 8, kBookshelf = 9, kPicture = 10;
inline constexpr int kCounter = 11, kDesk = 12, kCurtain = 13, kRefrigerator = 14;
inline constexpr int kShowerCurtain = 15, kToilet = 16, kSink = 17, kBathtub = 18;
inline constexpr int kOtherFurniture = 19;
}  // namespace cls

/// A flat area an object offers to small objects, in the object's local frame.
struct Surface {
    Eigen::AlignedBox2f rect_m;  ///< usable xy extent, metres
    float z_m = 0.0f;            ///< height of the surface, metres
    float clear_m = 0.5f;        ///< free height above it, metres
};

/// A place for a sub-object (pillow, cushion, sink, base cabinet), in the local frame.
struct Anchor {
    std::string role;         ///< "pillow", "cushion", "sink", "base_cabinet", "sink_cabinet"
    Eigen::AlignedBox3f box;  ///< where the sub-object goes, metres
};

/// An object before placement.
struct Draft {
    int class_id = cls::kOtherFurniture;
    std::vector<ObjectPart> parts;  ///< local frame
    std::vector<Surface> surfaces;  ///< for small objects
    std::vector<Anchor> anchors;    ///< for sub-objects

    /// Moves the builder's mesh in as part `name` (nothing when it is empty).
    void Add(const std::string& name, MeshBuilder& builder);
    /// Bounds of all parts, local frame, metres.
    Eigen::AlignedBox3f Bounds() const;
};

// ---------------------------------------------------------------------------------------------
// Tables, seating, beds (furniture.cpp)

enum class TableKind { kDining, kCoffee, kSide, kMeeting };
/// table: top (rectangular or round) + legs or pedestal (+ apron, lower shelf).
Draft BuildTable(TableKind kind, Rng& rng, float cell_m);
/// desk: top + legs, side panels or a drawer pedestal (+ modesty panel).
Draft BuildDesk(Rng& rng, float cell_m);
enum class ChairKind { kDining, kOffice, kArmchair };
/// chair: seat + back + legs (+ arms); office chairs on a star base; armchairs upholstered.
Draft BuildChair(ChairKind kind, Rng& rng, float cell_m);
/// sofa: base + seat + back + arms on feet; `width_m` <= 0: random. Anchors "cushion".
Draft BuildSofa(float width_m, Rng& rng, float cell_m);
/// bed: frame + mattress + duvet + headboard (+ footboard, legs). Anchors "pillow".
Draft BuildBed(bool single, Rng& rng, float cell_m);
/// A soft box (pillow or cushion, otherfurniture) of `size_m` standing on z = 0.
Draft BuildPillow(const Eigen::Vector3f& size_m, Rng& rng, float cell_m);

// ---------------------------------------------------------------------------------------------
// Storage (furniture_storage.cpp)

enum class CabinetKind { kWardrobe, kSideboard, kFile, kBase, kWall, kVanity, kTall };
/// What BuildCabinet makes; zero sizes are drawn at random for the kind.
struct CabinetSpec {
    CabinetKind kind = CabinetKind::kSideboard;
    float width_m = 0.0f, depth_m = 0.0f, height_m = 0.0f;
    bool open_top = false;             ///< no top face (a sink basin comes down into it)
    bool sink_hole = false;            ///< vanity: top slab with a hole, anchor "sink"
    std::optional<Material> material;  ///< body colour; none: drawn
};
/// cabinet: body + doors or drawers + handles (+ plinth); top surface when low.
Draft BuildCabinet(const CabinetSpec& spec, Rng& rng, float cell_m);
/// bookshelf: sides + top + bottom + back + 2-5 boards; a surface on every board.
Draft BuildBookshelf(Rng& rng, float cell_m);
/// What BuildCounter makes.
struct CounterSpec {
    float length_m = 2.0f;  ///< along x
    float depth_m = 0.62f;
    float height_m = 0.9f;
    bool sink = true;           ///< hole and anchors "sink" and "sink_cabinet"
    bool base_cabinets = true;  ///< anchors "base_cabinet" along the front
};
/// counter: worktop (with a sink hole) + recessed plinth + end panels; surface on the top.
Draft BuildCounter(const CounterSpec& spec, Rng& rng, float cell_m);
/// refrigerator: body + 1-2 doors + handles; `mini`: an under-counter one.
Draft BuildRefrigerator(bool mini, Rng& rng, float cell_m);

// ---------------------------------------------------------------------------------------------
// Bathroom and wall items (furniture_bath.cpp)

/// toilet: pedestal + bowl + seat (+ lid) + tank with lid and button.
Draft BuildToilet(Rng& rng, float cell_m);
/// sink: basin + rim + tap. Local origin at the hole centre, z = 0 at the top it is set in;
/// `hole_m` is the hole size (x, y); `kitchen`: steel and rectangular.
Draft BuildSink(const Eigen::Vector2f& hole_m, bool kitchen, Rng& rng, float cell_m);
/// The hole size (x, y) a sink of this kind wants, at most `max_m`.
Eigen::Vector2f SinkHoleSize(bool kitchen, const Eigen::Vector2f& max_m, Rng& rng);
/// bathtub: bottom + four walls around the inner cavity + tap; length along x.
Draft BuildBathtub(float length_m, float width_m, Rng& rng, float cell_m);
/// shower curtain: a pleated double-sided panel from z0 to z1 along x (+ rod over `rod_m`).
Draft BuildShowerCurtain(float width_m, float z0_m, float z1_m, float rod_m, Rng& rng,
                         float cell_m);
/// curtain: a pleated panel of `width_m` from z0 to z1 + rod; back at y = -depth/2.
Draft BuildCurtain(float width_m, float z0_m, float z1_m, const Material& fabric, Rng& rng,
                   float cell_m);
/// picture: frame + canvas, back at y = -depth/2, z from 0 to its height.
Draft BuildPicture(Rng& rng, float cell_m);
/// A wall mirror (otherfurniture): glass (+ frame), z from 0 to its height.
Draft BuildMirror(float width_m, Rng& rng, float cell_m);

// ---------------------------------------------------------------------------------------------
// Small objects, otherfurniture (furniture_small.cpp)

enum class SmallKind {
    kLamp,
    kVase,
    kPlant,
    kBox,
    kBooks,
    kBottle,
    kMonitor,
    kLaptop,
    kTv,
    kMicrowave,
    kKettle,
    kBowl,
    kClock,
    kWallTv,
    // Standing on the floor:
    kFloorLamp,
    kFloorPlant,
    kTrashCan,
    kBasket,
    kOttoman,
    kNightstand,
};
/// An otherfurniture object of `kind`; small kinds fit in `max_m` (x, y, z) where possible.
Draft BuildSmall(SmallKind kind, const Eigen::Vector3f& max_m, Rng& rng, float cell_m);
/// True for kinds that face the front (monitors, TVs, books), placed at the back of a surface.
bool FacesFront(SmallKind kind);

}  // namespace sgf::synth
