#include "engine/gnn/model_metadata.h"

#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/hash.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "sgfusion-model";
constexpr int kFormatVersion = 1;

json LabelsJson() {
    json classes = json::array(), predicates = json::array();
    for (auto n : io::kClassNames) classes.push_back(std::string(n));
    for (auto n : io::kPredicateNames) predicates.push_back(std::string(n));
    return {{"classes", classes}, {"predicates", predicates}};
}

// Field `key` of object `j` when it has the type `is` checks, else nullptr (json::value would
// throw a type error on a field of another type: a damaged file must give our message instead).
const json* Field(const json& j, const char* key, bool (json::*is)() const noexcept) {
    const auto it = j.find(key);
    return it != j.end() && ((*it).*is)() ? &*it : nullptr;
}

}  // namespace

ModelMetadata ParseModelMetadata(const std::string& text, const std::string& meta_path) {
    const auto bad = [&meta_path](const std::string& reason) {
        return InputError(meta_path, std::nullopt, reason);
    };
    const json meta = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (meta.is_discarded()) throw bad("model metadata is not valid JSON (truncated?)");
    const json* format = meta.is_object() ? Field(meta, "format", &json::is_string) : nullptr;
    if (!format || *format != kFormat) throw bad("not a SceneGraphFusion model metadata file");
    const auto version = meta.find("format_version");
    if (version == meta.end() || !version->is_number_integer() || *version != kFormatVersion) {
        throw bad("model format version " +
                  (version != meta.end() ? version->dump() : std::string("missing")) +
                  ", this build reads " + std::to_string(kFormatVersion));
    }
    const auto labels = meta.find("labels");
    if (labels == meta.end() || *labels != LabelsJson()) {
        throw bad("label sets differ from this build's 20 classes and 8 predicates");
    }
    ModelMetadata out;
    const auto network = meta.find("network");
    if (network == meta.end()) throw bad("bad network section: missing");
    try {
        out.network = NetworkConfigFromJson(network->dump());
    } catch (const std::exception& e) {
        throw bad(std::string("bad network section: ") + e.what());
    }
    const json* weights = Field(meta, "weights", &json::is_object);
    const json* bytes = weights ? Field(*weights, "bytes", &json::is_number_integer) : nullptr;
    const json* checksum = weights ? Field(*weights, "fnv1a64", &json::is_string) : nullptr;
    if (!bytes || !checksum) throw bad("weights section missing or without bytes and fnv1a64");
    out.weights_bytes = bytes->get<std::int64_t>();
    out.weights_fnv1a64 = checksum->get<std::string>();
    if (const json* id = Field(meta, "id", &json::is_string)) out.id = id->get<std::string>();
    out.json = meta.dump();
    return out;
}

std::string WeightsChecksum(const std::vector<std::uint8_t>& weights) {
    std::ostringstream s;
    s << std::hex << Fnv1a64(weights);
    return s.str();
}

std::string ModelMetadataJson(const std::string& extra_json, const NetworkConfig& network,
                              std::int64_t parameters, const std::string& weights_file,
                              const std::vector<std::uint8_t>& weights) {
    json meta = extra_json.empty() ? json::object() : json::parse(extra_json);
    meta["format"] = kFormat;
    meta["format_version"] = kFormatVersion;
    meta["labels"] = LabelsJson();
    meta["network"] = json::parse(NetworkConfigToJson(network));
    meta["parameters"] = parameters;
    meta["weights"] = {
        {"file", weights_file}, {"bytes", weights.size()}, {"fnv1a64", WeightsChecksum(weights)}};
    return meta.dump(2) + "\n";
}

}  // namespace sgf::gnn
