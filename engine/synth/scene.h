#pragma once
/// A procedural indoor scene with ground truth: object instances built from parts, their
/// classes and the support relationships between them.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/render/render_types.h"

namespace sgf::synth {

/// Kinds of room, each with its own contents.
enum class RoomType { kBedroom, kLivingRoom, kOffice, kKitchen, kBathroom };
inline constexpr int kNumRoomTypes = 5;

/// "bedroom", "living_room", "office", "kitchen", "bathroom".
const char* RoomTypeName(RoomType type);
/// Parses a RoomTypeName; false when `name` is none of them.
bool ParseRoomType(const std::string& name, RoomType* type);

/// One rigid part of an object (a table top, a leg). Geometry in world coordinates, metres,
/// z up; `mesh.ids` holds the owning object's id on every vertex; `mesh.colors` carries the
/// part's albedo texture as vertex colours (unlit).
/// A closed primitive of a part (a box or a capped frustum): the space it fills, which no camera
/// can see into, and the part's triangles that bound it.
struct Solid {
    Eigen::AlignedBox3f box;           ///< its axis-aligned bounds, world metres once placed
    std::uint32_t first_triangle = 0;  ///< its triangles in the part's mesh: [first, end)
    std::uint32_t end_triangle = 0;
};

struct ObjectPart {
    std::string name;  ///< e.g. "top", "leg", "door", "handle"
    render::Mesh mesh;
    std::vector<Solid> solids;  ///< its closed primitives (open faces and panels are none)
};

/// One object instance.
struct SceneObject {
    std::uint32_t id = 0;  ///< instance id, >= 1 (0 is "no object" in instance images)
    int class_id = 0;      ///< index into io::kClassNames
    std::vector<ObjectPart> parts;
    Eigen::AlignedBox3f bounds;  ///< of all parts, world metres
};

/// A ground-truth relationship `subject predicate object`, e.g. "lamp supported by table".
struct Relationship {
    std::uint32_t subject = 0;  ///< object id
    std::uint32_t object = 0;   ///< object id
    int predicate_id = 0;       ///< index into io::kPredicateNames
};

/// A light used to shade the albedo into observed colour.
struct PointLight {
    Eigen::Vector3f position_m = Eigen::Vector3f::Zero();
    float intensity = 1.0f;  ///< relative; colour = albedo * (ambient + sum lights)
};

/// A generated room. Walls (one object per straight wall) and the floor are objects too.
struct Scene {
    std::uint64_t seed = 0;
    RoomType room_type = RoomType::kBedroom;
    bool l_shaped = false;
    std::vector<Eigen::Vector2f> floor_polygon;  ///< room outline (counter-clockwise), metres
    float wall_height_m = 2.6f;
    std::vector<SceneObject> objects;         ///< ids 1..N in order
    std::vector<Relationship> relationships;  ///< no `same part` (that comes from segments)
    std::vector<PointLight> lights;
    float ambient = 0.35f;  ///< ambient light share

    /// The object with `id`, or nullptr.
    const SceneObject* Find(std::uint32_t id) const;
    /// All parts in one mesh (ids = object ids), for rendering.
    render::Mesh CombinedMesh() const;
    /// The parts named `part_name` of all objects in one mesh (ids = object ids), e.g. "glass".
    render::Mesh PartsMesh(const std::string& part_name) const;
};

/// What GenerateScene may vary; every field has a documented default.
struct SceneParams {
    int room_type = -1;       ///< RoomType as int, or -1: chosen by the seed (datasets: RoomOrder)
    float min_side_m = 3.0f;  ///< room side lengths, metres
    float max_side_m = 9.0f;
    float min_height_m = 2.4f;  ///< wall height range, metres
    float max_height_m = 3.2f;
    float l_shape_probability = 0.3f;  ///< chance of an L-shaped room, [0,1]
    float mesh_cell_m = 0.08f;         ///< surfaces are subdivided to about this size (textures)
};

/// Generates a scene. Deterministic: the same params and seed give the same scene everywhere.
Scene GenerateScene(const SceneParams& params, std::uint64_t seed);

/// Version of the generator, written to scene.json; bump it when output changes.
inline constexpr const char* kGeneratorVersion = "8";

}  // namespace sgf::synth
