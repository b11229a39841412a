#include "engine/synth/scene.h"

#include <array>

namespace sgf::synth {
namespace {

constexpr std::array<const char*, kNumRoomTypes> kRoomTypeNames = {"bedroom", "living_room",
                                                                   "office", "kitchen", "bathroom"};

}  // namespace

const char* RoomTypeName(RoomType type) { return kRoomTypeNames[static_cast<int>(type)]; }

bool ParseRoomType(const std::string& name, RoomType* type) {
    for (int i = 0; i < kNumRoomTypes; ++i) {
        if (name == kRoomTypeNames[i]) {
            *type = static_cast<RoomType>(i);
            return true;
        }
    }
    return false;
}

const SceneObject* Scene::Find(std::uint32_t id) const {
    // Ids are 1..N in order, so the lookup is direct; the check keeps it honest.
    if (id >= 1 && id <= objects.size() && objects[id - 1].id == id) return &objects[id - 1];
    for (const SceneObject& o : objects) {
        if (o.id == id) return &o;
    }
    return nullptr;
}

namespace {

void AppendPart(const render::Mesh& m, std::uint32_t id, render::Mesh* out) {
    const auto base = static_cast<std::uint32_t>(out->positions.size());
    out->positions.insert(out->positions.end(), m.positions.begin(), m.positions.end());
    out->normals.insert(out->normals.end(), m.normals.begin(), m.normals.end());
    out->colors.insert(out->colors.end(), m.colors.begin(), m.colors.end());
    out->ids.insert(out->ids.end(), m.positions.size(), id);
    for (std::uint32_t i : m.indices) out->indices.push_back(base + i);
}

}  // namespace

render::Mesh Scene::CombinedMesh() const {
    render::Mesh out;
    for (const SceneObject& object : objects) {
        for (const ObjectPart& part : object.parts) AppendPart(part.mesh, object.id, &out);
    }
    return out;
}

render::Mesh Scene::PartsMesh(const std::string& part_name) const {
    render::Mesh out;
    for (const SceneObject& object : objects) {
        for (const ObjectPart& part : object.parts) {
            if (part.name == part_name) AppendPart(part.mesh, object.id, &out);
        }
    }
    return out;
}

}  // namespace sgf::synth
