// objects.json, relationships.json (3DSSG), predictions.json (ln p) and semantic.ply.
#include "engine/export/scene_files.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/io/ply.h"
#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace sgf::exporter {
namespace {

using nlohmann::json;

ResultScene Fixture(bool predictions) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path(), {.predictions = predictions});
    return ReadResultDir(dir.path());
}

TEST(SceneFilesTest, PredictionsJsonHoldsLnP) {
    const json j = json::parse(PredictionsJson(Fixture(true)));
    ASSERT_TRUE(j.contains(test::kFixtureScan));
    const json& scan = j[test::kFixtureScan];
    ASSERT_EQ(scan["nodes"].size(), 5u);
    EXPECT_EQ(scan["nodes"]["3"].size(), 20u);
    EXPECT_NEAR(scan["nodes"]["3"]["chair"].get<double>(), std::log(0.7), 1e-6);
    EXPECT_NEAR(scan["nodes"]["3"]["sofa"].get<double>(), std::log(0.2), 1e-6);
    EXPECT_NEAR(scan["nodes"]["1"]["floor"].get<double>(), std::log(0.9), 1e-6);
    // p = 0 has no logarithm: clamped to ln(1e-30).
    EXPECT_NEAR(scan["nodes"]["5"]["bathtub"].get<double>(), std::log(1e-30), 1e-3);
    // Edges keyed "from_to", predicates by name.
    ASSERT_EQ(scan["edges"].size(), 5u);
    EXPECT_NEAR(scan["edges"]["3_1"]["standing on"].get<double>(), std::log(0.9), 1e-6);
    EXPECT_NEAR(scan["edges"]["4_3"]["same part"].get<double>(), std::log(0.8), 1e-6);
    EXPECT_FALSE(scan["edges"].contains("1_3"));

    const json none = json::parse(PredictionsJson(Fixture(false)));
    EXPECT_TRUE(none[test::kFixtureScan]["nodes"].empty());
    EXPECT_TRUE(none[test::kFixtureScan]["edges"].empty());
}

TEST(SceneFilesTest, ObjectsAndRelationshipsAreInstanceLevel) {
    const ResultScene scene = Fixture(true);
    const json objects = json::parse(ObjectsJson(scene));
    const json& objs = objects["scans"][0]["objects"];
    EXPECT_EQ(objects["scans"][0]["scan"], test::kFixtureScan);
    ASSERT_EQ(objs.size(), 4u);
    EXPECT_EQ(objs[2]["id"], "3");
    EXPECT_EQ(objs[2]["label"], "chair");
    EXPECT_EQ(objs[2]["nyu40"], "5");
    EXPECT_EQ(objs[2]["segments"], json({3, 4}));
    EXPECT_EQ(objs[2]["surfels"], 50);

    const json rel = json::parse(RelationshipsJson(scene));
    const json& scan = rel["scans"][0];
    EXPECT_EQ(scan["objects"]["3"], "chair");
    // 3->1 (0.9) and 4->1 (0.7) merge into chair 3 standing on floor 1 at 0.9; 4->3 is inside
    // the chair and gone; 5->1 stays.
    const json expected =
        json::array({json::array({3, 1, 2, "standing on"}), json::array({5, 1, 2, "standing on"})});
    EXPECT_EQ(scan["relationships"], expected);
    ASSERT_EQ(scan["probabilities"].size(), 2u);
    EXPECT_NEAR(scan["probabilities"][0].get<double>(), 0.9, 1e-6);
    EXPECT_NEAR(scan["probabilities"][1].get<double>(), 0.85, 1e-6);

    const json empty = json::parse(RelationshipsJson(Fixture(false)));
    EXPECT_TRUE(empty["scans"][0]["relationships"].empty());
    EXPECT_EQ(empty["scans"][0]["objects"].size(), 5u);
}

TEST(SceneFilesTest, SemanticPlyLabelsEveryPoint) {
    const ResultScene scene = Fixture(true);
    const std::vector<std::uint8_t> bytes = SemanticPly(scene);
    const io::PlyFile ply = io::PlyFile::Parse(bytes, "semantic.ply");
    ASSERT_EQ(ply.Element("vertex")->count, static_cast<std::size_t>(test::kFixtureSurfels));
    const std::vector<double> segment = ply.Column("vertex", "segment");
    const std::vector<double> cls = ply.Column("vertex", "class_id");
    const std::vector<double> inst = ply.Column("vertex", "instance");
    const std::vector<double> nyu = ply.Column("vertex", "label");
    const std::vector<double> red = ply.Column("vertex", "red");
    std::map<int, int> per_instance;
    for (std::size_t i = 0; i < segment.size(); ++i) {
        if (segment[i] == 0) {  // label 0 and 99 in segments.ply: no segment
            EXPECT_EQ(cls[i], -1);
            EXPECT_EQ(inst[i], -1);
            EXPECT_EQ(nyu[i], 0);
            EXPECT_EQ(red[i], 160);  // unknown grey
            continue;
        }
        ++per_instance[static_cast<int>(inst[i])];
        if (segment[i] == 4) {
            EXPECT_EQ(cls[i], 4);
            EXPECT_EQ(inst[i], 3);
            EXPECT_EQ(nyu[i], 5);
            EXPECT_EQ(red[i], 188);
        }
    }
    EXPECT_EQ(per_instance, (std::map<int, int>{{1, 100}, {2, 64}, {3, 50}, {5, 36}}));
    EXPECT_EQ(bytes.size() - (bytes.size() - kSemanticPlyVertexBytes * segment.size()),
              kSemanticPlyVertexBytes * segment.size());
}

TEST(SceneFilesTest, Nyu40IdsOfTheBuiltInClasses) {
    EXPECT_EQ(Nyu40Id("wall"), 1);
    EXPECT_EQ(Nyu40Id("desk"), 14);
    EXPECT_EQ(Nyu40Id("refrigerator"), 24);
    EXPECT_EQ(Nyu40Id("otherfurniture"), 39);
    EXPECT_EQ(Nyu40Id("unknown"), 0);
}

}  // namespace
}  // namespace sgf::exporter
