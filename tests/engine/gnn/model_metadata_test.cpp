// The model metadata parser on text: valid metadata, and damaged files that must be one
// InputError each (never a JSON type error, which would be an internal error).
#include "engine/gnn/model_metadata.h"

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/input_error_matchers.h"

namespace sgf::gnn {
namespace {

using nlohmann::json;

std::string ShippedMetadata() {
    std::ifstream in(std::string(SGF_SOURCE_DIR) + "/assets/models/sgfusion.json");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(ModelMetadataTest, ReadsTheShippedMetadata) {
    const ModelMetadata m = ParseModelMetadata(ShippedMetadata(), "sgfusion.json");
    const json j = json::parse(ShippedMetadata());
    EXPECT_EQ(m.weights_bytes, j["weights"]["bytes"].get<std::int64_t>());
    EXPECT_EQ(m.weights_fnv1a64, j["weights"]["fnv1a64"].get<std::string>());
    EXPECT_EQ(m.id, j["id"].get<std::string>());
    EXPECT_EQ(m.network.hidden_dim, j["network"]["hidden_dim"].get<int>());
}

TEST(ModelMetadataTest, RoundTripsWhatItWrites) {
    const NetworkConfig config = CompactConfig();
    const std::vector<std::uint8_t> weights = {1, 2, 3, 4, 5};
    const std::string text = ModelMetadataJson("{\"id\": \"m-1\"}", config, 42, "m.pt", weights);
    const ModelMetadata m = ParseModelMetadata(text, "m.json");
    EXPECT_EQ(m.weights_bytes, 5);
    EXPECT_EQ(m.weights_fnv1a64, WeightsChecksum(weights));
    EXPECT_EQ(m.id, "m-1");
    EXPECT_EQ(NetworkConfigToJson(m.network), NetworkConfigToJson(config));
}

TEST(ModelMetadataTest, DamagedFilesAreInputErrors) {
    const json good = json::parse(ShippedMetadata());
    const auto with = [&good](const char* key, const json& value) {
        json j = good;
        j[key] = value;
        return j.dump();
    };
    const auto fails = [](const std::string& text, const std::string& reason) {
        return test::ThrowsInputError([&] { ParseModelMetadata(text, "m.json"); }, "m.json",
                                      test::kNoFrame, reason);
    };
    EXPECT_TRUE(fails(ShippedMetadata().substr(0, 100), "not valid JSON (truncated?)"));
    EXPECT_TRUE(fails("[1, 2]", "not a SceneGraphFusion model metadata file"));
    EXPECT_TRUE(fails(with("format", 7), "not a SceneGraphFusion model metadata file"));
    EXPECT_TRUE(fails(with("format_version", "1"), "model format version \"1\""));
    EXPECT_TRUE(fails(with("format_version", 2), "model format version 2, this build reads 1"));
    EXPECT_TRUE(fails(with("labels", json::array()), "label sets differ"));
    EXPECT_TRUE(fails(with("network", "compact"), "bad network section"));
    EXPECT_TRUE(fails(with("weights", 5), "weights section"));
    json no_bytes = good;
    no_bytes["weights"]["bytes"] = "11640868";
    EXPECT_TRUE(fails(no_bytes.dump(), "weights section"));
    json id_number = good;
    id_number["id"] = 3;  // an id of another type is ignored, not an error
    EXPECT_EQ(ParseModelMetadata(id_number.dump(), "m.json").id, "");
}

}  // namespace
}  // namespace sgf::gnn
