// Reading a result folder back: prediction fields, instance grouping, and errors on bad input.
#include "engine/export/result_scene.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/ply.h"
#include "tests/support/fixtures.h"
#include "tests/support/result_fixture.h"

namespace sgf::exporter {
namespace {

using nlohmann::json;

std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ResultSceneTest, ReadsPredictionsAndInstances) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path());
    const ResultScene scene = ReadResultDir(dir.path());

    EXPECT_EQ(scene.scan_id, test::kFixtureScan);
    EXPECT_EQ(scene.model, test::kFixtureModel);
    EXPECT_EQ(scene.frames, 3);
    EXPECT_TRUE(scene.HasPredictions());
    ASSERT_EQ(scene.segments.size(), 5u);
    EXPECT_EQ(scene.surfels.size(), static_cast<std::size_t>(test::kFixtureSurfels));
    EXPECT_EQ(scene.trajectory.size(), 3u);

    const SegmentRecord& back = *scene.FindSegment(4);
    EXPECT_EQ(back.class_name, "chair");
    EXPECT_EQ(back.class_id, 4);
    EXPECT_EQ(back.instance, 3);
    EXPECT_FLOAT_EQ(back.fusion_weight, 7.0f);
    EXPECT_FLOAT_EQ(back.class_probs[4], 0.6f);

    ASSERT_EQ(scene.instances.size(), 4u);
    const InstanceRecord& chair = *scene.FindInstance(3);
    EXPECT_EQ(chair.class_name, "chair");
    EXPECT_EQ(chair.segments, (std::vector<int>{3, 4}));
    EXPECT_EQ(scene.FindInstance(4), nullptr);

    // Edge 4 -> 3 predicts "attached to" (0.6) and "same part" (0.8).
    const std::vector<Relationship> rel = scene.Relationships();
    ASSERT_EQ(rel.size(), 5u);
    EXPECT_EQ(rel[1].subject, 4);
    EXPECT_EQ(rel[1].object, 3);
    EXPECT_EQ(scene.predicate_names[rel[1].predicate], "attached to");
    EXPECT_FLOAT_EQ(rel[1].probability, 0.6f);
    EXPECT_EQ(scene.predicate_names[rel[2].predicate], "same part");

    const ResultScene::SurfelGroups groups = scene.GroupSurfels();
    EXPECT_EQ(groups.unassigned.size(), static_cast<std::size_t>(test::kFixtureUnassigned));
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(groups.by_segment[k].size(),
                  static_cast<std::size_t>(test::kFixtureSegmentSurfels[k]));
    }
}

TEST(ResultSceneTest, WithoutPredictionsEverySegmentIsItsOwnUnknownInstance) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path(), {.predictions = false});
    const ResultScene scene = ReadResultDir(dir.path());
    EXPECT_FALSE(scene.HasPredictions());
    EXPECT_TRUE(scene.model.empty());
    EXPECT_TRUE(scene.trajectory.empty());
    ASSERT_EQ(scene.instances.size(), 5u);
    for (const InstanceRecord& inst : scene.instances) {
        ASSERT_EQ(inst.segments.size(), 1u);
        EXPECT_EQ(inst.segments[0], inst.id);
        EXPECT_EQ(inst.class_name, "unknown");
        EXPECT_EQ(inst.class_id, -1);
    }
    EXPECT_TRUE(scene.Relationships().empty());
    EXPECT_EQ(scene.ClassColor(-1), kUnknownColor);
}

TEST(ResultSceneTest, InstancesFromSegmentFieldsWhenNoListIsGiven) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path());
    json graph = json::parse(Slurp(dir / "graph.json"));
    graph.erase("instances");
    std::ofstream(dir / "graph.json") << graph.dump();
    const ResultScene scene = ReadResultDir(dir.path());
    ASSERT_EQ(scene.instances.size(), 4u);
    EXPECT_EQ(scene.FindInstance(3)->segments, (std::vector<int>{3, 4}));
    EXPECT_EQ(scene.FindInstance(3)->class_name, "chair");
}

// Each case edits the fixture's graph.json and expects InputError naming graph.json with `reason`.
void ExpectGraphError(const std::function<void(json&)>& edit, const std::string& reason) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path());
    json graph = json::parse(Slurp(dir / "graph.json"));
    edit(graph);
    std::ofstream(dir / "graph.json") << graph.dump();
    try {
        ReadResultDir(dir.path());
        ADD_FAILURE() << "no error, expected: " << reason;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("graph.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
}

TEST(ResultSceneTest, BadGraphJsonNamesFileAndReason) {
    ExpectGraphError([](json& g) { g.erase("segments"); }, "missing 'segments'");
    ExpectGraphError(
        [](json& g) {
            g["segments"][2]["class_probs"] = {0.5, 0.5};
        },
        "segments[2].class_probs: expected 20 numbers");
    ExpectGraphError([](json& g) { g["segments"][0]["class_probs"][3] = 1.5; },
                     "probability outside [0, 1]");
    ExpectGraphError([](json& g) { g["segments"][0]["class"] = "spaceship"; },
                     "'spaceship' is not in labels.classes");
    ExpectGraphError([](json& g) { g["edges"][0]["to"] = 42; }, "not in 'segments'");
    ExpectGraphError([](json& g) { g["edges"][1]["predicates"] = {"levitating above"}; },
                     "'levitating above' is not in labels.predicates");
    ExpectGraphError(
        [](json& g) {
            g["instances"][0]["segments"] = {1, 3};
        },
        "segment 3 is also in instance");
    ExpectGraphError([](json& g) { g["segments"][1]["centroid_m"] = "here"; },
                     "segments[1].centroid_m: expected 3 numbers");
    ExpectGraphError([](json& g) { g["trajectory"][1] = {1, 2, 3}; }, "trajectory[1]");
}

TEST(ResultSceneTest, MalformedOrMissingFiles) {
    test::TempDir dir;
    test::WriteResultFixture(dir.path());
    std::ofstream(dir / "graph.json") << "{\"scan_id\": ";
    EXPECT_THROW(
        {
            try {
                ReadResultDir(dir.path());
            } catch (const InputError& e) {
                EXPECT_NE(std::string(e.what()).find("malformed JSON"), std::string::npos);
                throw;
            }
        },
        InputError);
    test::WriteResultFixture(dir.path());
    std::filesystem::remove(dir / "segments.ply");
    try {
        ReadResultDir(dir.path());
        ADD_FAILURE() << "no error without segments.ply";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("segments.ply"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sgf::exporter
