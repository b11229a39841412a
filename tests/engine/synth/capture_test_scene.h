#pragma once
// A hand-made room for the capture tests (independent of GenerateScene): a 5 m x 4 m box room,
// 2.6 m high, with a table in the middle, a box on the table and a cabinet against the far wall.

#include "engine/io/label_set.h"
#include "engine/synth/scene.h"
#include "tests/support/gl_fixture.h"

namespace sgf::testing {

inline void AddBoxObject(synth::Scene* scene, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                         int class_id) {
    synth::SceneObject o;
    o.id = static_cast<std::uint32_t>(scene->objects.size() + 1);
    o.class_id = class_id;
    o.parts.push_back({"box", MakeBox(lo, hi, o.id)});
    o.bounds = Eigen::AlignedBox3f(lo, hi);
    scene->objects.push_back(std::move(o));
}

/// Ids: 1 floor, 2-5 walls, 6 table, 7 box on the table, 8 cabinet (back against the y = 4 wall).
inline synth::Scene MakeTestRoom() {
    synth::Scene s;
    s.seed = 7;
    s.room_type = synth::RoomType::kOffice;
    s.floor_polygon = {{0, 0}, {5, 0}, {5, 4}, {0, 4}};
    s.wall_height_m = 2.6f;
    const float h = s.wall_height_m, t = 0.1f;
    AddBoxObject(&s, {0, 0, -t}, {5, 4, 0}, io::kFloorClass);
    AddBoxObject(&s, {-t, 0, 0}, {0, 4, h}, io::kWallClass);
    AddBoxObject(&s, {5, 0, 0}, {5 + t, 4, h}, io::kWallClass);
    AddBoxObject(&s, {0, -t, 0}, {5, 0, h}, io::kWallClass);
    AddBoxObject(&s, {0, 4, 0}, {5, 4 + t, h}, io::kWallClass);
    AddBoxObject(&s, {1.6f, 1.4f, 0}, {2.6f, 2.2f, 0.75f}, 6);       // table
    AddBoxObject(&s, {1.9f, 1.6f, 0.75f}, {2.2f, 1.9f, 0.95f}, 19);  // box on the table
    AddBoxObject(&s, {3.6f, 3.4f, 0}, {4.6f, 4.0f, 1.0f}, 2);        // cabinet at the wall
    s.relationships = {{6, 1, io::kStandingOn}, {7, 6, io::kSupportedBy}, {8, 1, io::kStandingOn}};
    s.lights = {{{1.5f, 2.0f, 2.4f}, 0.6f}, {{3.5f, 2.0f, 2.4f}, 0.6f}};
    s.ambient = 0.4f;
    return s;
}

}  // namespace sgf::testing
