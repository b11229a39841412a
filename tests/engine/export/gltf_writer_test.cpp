// scene.glb read back with tinygltf: node names and hierarchy, geometry counts and bounds, discs,
// materials and extras.
#include "engine/export/gltf_writer.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace sgf::exporter {
namespace {

tinygltf::Model Load(const std::vector<std::uint8_t>& glb) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, glb.data(),
                                                static_cast<unsigned int>(glb.size()));
    EXPECT_TRUE(ok) << err;
    EXPECT_TRUE(err.empty()) << err;
    return model;
}

ResultScene Fixture(bool predictions) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path(), {.predictions = predictions});
    return ReadResultDir(dir.path());
}

const tinygltf::Node& Named(const tinygltf::Model& m, const std::string& name) {
    for (const tinygltf::Node& n : m.nodes) {
        if (n.name == name) return n;
    }
    ADD_FAILURE() << "no node " << name;
    static const tinygltf::Node kNone;
    return kNone;
}

// The vec3 floats of accessor `index` (tightly packed, as the writer makes them).
std::vector<Eigen::Vector3f> Vec3s(const tinygltf::Model& m, int index) {
    const tinygltf::Accessor& a = m.accessors.at(index);
    const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    EXPECT_EQ(a.type, TINYGLTF_TYPE_VEC3);
    std::vector<float> raw(a.count * 3);
    std::memcpy(raw.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset,
                a.count * 12);
    std::vector<Eigen::Vector3f> out;
    for (std::size_t i = 0; i < a.count; ++i)
        out.emplace_back(raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]);
    return out;
}

std::vector<std::uint32_t> Indices(const tinygltf::Model& m, int index) {
    const tinygltf::Accessor& a = m.accessors.at(index);
    const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    std::vector<std::uint32_t> out(a.count);
    std::memcpy(out.data(), m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset,
                a.count * 4);
    return out;
}

TEST(GltfWriterTest, InstanceNodesWithSegmentChildren) {
    const ResultScene scene = Fixture(true);
    const tinygltf::Model m = Load(SceneGlb(scene));
    ASSERT_EQ(m.scenes.size(), 1u);
    ASSERT_EQ(m.scenes[0].nodes.size(), 1u);
    const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
    EXPECT_EQ(root.name, test::kFixtureScan);
    // z-up world to glTF y-up: -90 degrees about x.
    ASSERT_EQ(root.rotation.size(), 4u);
    EXPECT_NEAR(root.rotation[0], -std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(root.rotation[3], std::sqrt(0.5), 1e-12);

    std::vector<std::string> names;
    for (int c : root.children) names.push_back(m.nodes[c].name);
    EXPECT_EQ(names, (std::vector<std::string>{"floor_1", "wall_2", "chair_3", "table_5",
                                               "unassigned_surfels", "camera_trajectory"}));

    const tinygltf::Node& chair = Named(m, "chair_3");
    ASSERT_EQ(chair.children.size(), 2u);
    EXPECT_EQ(m.nodes[chair.children[0]].name, "segment_3");
    EXPECT_EQ(m.nodes[chair.children[1]].name, "segment_4");
    EXPECT_EQ(chair.extras.Get("class").Get<std::string>(), "chair");
    EXPECT_EQ(chair.extras.Get("instance_id").Get<int>(), 3);
    EXPECT_EQ(chair.extras.Get("segment_ids").ArrayLen(), 2u);
    EXPECT_EQ(chair.extras.Get("class_distribution").ArrayLen(), 20u);
    // Surfel-weighted mean of 0.7 and 0.6 (25 surfels each).
    EXPECT_NEAR(chair.extras.Get("class_distribution").Get(4).GetNumberAsDouble(), 0.65, 1e-6);
    EXPECT_NEAR(chair.extras.Get("fusion_weight").GetNumberAsDouble(), 6.5, 1e-6);

    const tinygltf::Node& seat = Named(m, "segment_3");
    EXPECT_EQ(seat.extras.Get("class").Get<std::string>(), "chair");
    EXPECT_EQ(seat.extras.Get("instance_id").Get<int>(), 3);
    EXPECT_NEAR(seat.extras.Get("class_distribution").Get(5).GetNumberAsDouble(), 0.2, 1e-6);
    ASSERT_GE(seat.mesh, 0);
    const tinygltf::Primitive& prim = m.meshes[seat.mesh].primitives.at(0);
    EXPECT_EQ(prim.mode, TINYGLTF_MODE_POINTS);
    EXPECT_EQ(prim.indices, -1);
    const std::vector<Eigen::Vector3f> pos = Vec3s(m, prim.attributes.at("POSITION"));
    ASSERT_EQ(pos.size(), 25u);
    // The seat grid: x 0.2..0.52, y 0.2..0.52, z 0.45; accessor bounds match the data.
    const tinygltf::Accessor& pa = m.accessors[prim.attributes.at("POSITION")];
    ASSERT_EQ(pa.minValues.size(), 3u);
    EXPECT_FLOAT_EQ(static_cast<float>(pa.minValues[0]), 0.2f);
    EXPECT_FLOAT_EQ(static_cast<float>(pa.maxValues[1]), 0.2f + 4 * 0.08f);
    EXPECT_FLOAT_EQ(static_cast<float>(pa.maxValues[2]), 0.45f);
    EXPECT_EQ(Vec3s(m, prim.attributes.at("NORMAL")).size(), 25u);
    EXPECT_EQ(Vec3s(m, prim.attributes.at("COLOR_0")).size(), 25u);
    EXPECT_EQ(m.materials.at(prim.material).name, "chair");

    // One material per class in use: floor, wall, chair, table and unknown (unassigned).
    std::set<std::string> materials;
    for (const tinygltf::Material& mat : m.materials) materials.insert(mat.name);
    EXPECT_EQ(materials, (std::set<std::string>{"floor", "wall", "chair", "table", "unknown"}));
    EXPECT_EQ(m.materials.size(), 5u);

    EXPECT_EQ(Named(m, "camera_trajectory").children.size(), 3u);
    EXPECT_EQ(Named(m, "camera_1").translation, (std::vector<double>{0.1, 0.0, 1.2}));
}

TEST(GltfWriterTest, SceneExtrasCarryTheGraph) {
    const ResultScene scene = Fixture(true);
    const tinygltf::Model m = Load(SceneGlb(scene));
    const tinygltf::Value& x = m.scenes[0].extras;
    EXPECT_EQ(x.Get("model").Get<std::string>(), test::kFixtureModel);
    EXPECT_EQ(x.Get("frames").Get<int>(), 3);
    EXPECT_EQ(x.Get("labels").Get("classes").ArrayLen(), 20u);
    EXPECT_EQ(x.Get("labels").Get("predicates").Get(7).Get<std::string>(), "same part");
    ASSERT_TRUE(x.Get("palette").Has("chair"));
    EXPECT_EQ(x.Get("palette").Get("chair").Get(0).Get<int>(), 188);
    const tinygltf::Value& rel = x.Get("relationships");
    ASSERT_EQ(rel.ArrayLen(), 5u);
    const tinygltf::Value& first = rel.Get(0);
    EXPECT_EQ(first.Get("subject").Get<int>(), 3);
    EXPECT_EQ(first.Get("object").Get<int>(), 1);
    EXPECT_EQ(first.Get("predicate").Get<std::string>(), "standing on");
    EXPECT_NEAR(first.Get("probability").GetNumberAsDouble(), 0.9, 1e-9);
    EXPECT_EQ(first.Get("distribution").ArrayLen(), 8u);
    EXPECT_EQ(rel.Get(2).Get("subject_instance").Get<int>(), 3);
}

TEST(GltfWriterTest, WithoutPredictionsUnknownGreyAndNoRelationships) {
    const ResultScene scene = Fixture(false);
    const tinygltf::Model m = Load(SceneGlb(scene));
    const tinygltf::Node& root = m.nodes[m.scenes[0].nodes[0]];
    std::vector<std::string> names;
    for (int c : root.children) names.push_back(m.nodes[c].name);
    EXPECT_EQ(names, (std::vector<std::string>{"unknown_1", "unknown_2", "unknown_3", "unknown_4",
                                               "unknown_5", "unassigned_surfels"}));
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, "unknown");
    const double grey = m.materials[0].pbrMetallicRoughness.baseColorFactor[0];
    EXPECT_NEAR(grey, m.materials[0].pbrMetallicRoughness.baseColorFactor[2], 1e-12);
    EXPECT_FALSE(m.scenes[0].extras.Has("relationships"));  // empty lists are left out
    EXPECT_FALSE(m.scenes[0].extras.Has("model"));
    EXPECT_FALSE(Named(m, "segment_3").extras.Has("class_distribution"));
}

TEST(GltfWriterTest, DiscsAreOrientedFansOfTheSurfelArea) {
    const ResultScene scene = Fixture(true);
    GlbOptions options;
    options.surfels_as_discs = true;
    options.disc_sides = 6;
    const tinygltf::Model m = Load(SceneGlb(scene, options));
    const tinygltf::Node& floor = Named(m, "segment_1");
    const tinygltf::Primitive& prim = m.meshes.at(floor.mesh).primitives.at(0);
    EXPECT_EQ(prim.mode, TINYGLTF_MODE_TRIANGLES);
    const std::vector<Eigen::Vector3f> pos = Vec3s(m, prim.attributes.at("POSITION"));
    const std::vector<Eigen::Vector3f> nrm = Vec3s(m, prim.attributes.at("NORMAL"));
    const std::vector<std::uint32_t> idx = Indices(m, prim.indices);
    ASSERT_EQ(pos.size(), 100u * 7);
    ASSERT_EQ(idx.size(), 100u * 6 * 3);
    EXPECT_TRUE(m.materials.at(prim.material).doubleSided);
    // Every triangle faces along its normal (+z for the floor); each disc has the area of a
    // circle of the surfel radius (0.02 m).
    double area = 0.0;
    for (std::size_t t = 0; t < idx.size(); t += 3) {
        const Eigen::Vector3f a = pos[idx[t]], b = pos[idx[t + 1]], c = pos[idx[t + 2]];
        const Eigen::Vector3f cross = (b - a).cross(c - a);
        ASSERT_GT(cross.dot(nrm[idx[t]]), 0.0f) << t;
        area += 0.5 * cross.norm();
    }
    EXPECT_NEAR(area / 100.0, std::numbers::pi * 0.02 * 0.02, 1e-7);
    for (const Eigen::Vector3f& n : nrm) ASSERT_NEAR(n.norm(), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace sgf::exporter
