#include "engine/synth/stats.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"
#include "engine/synth/coverage.h"
#include "engine/synth/scene.h"

namespace sgf::synth {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json ReadJson(const fs::path& path) {
    const std::string text = io::ReadTextFile(path.string());
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) throw InputError(path.string(), std::nullopt, "malformed JSON");
    return j;
}

const json& FirstScan(const json& j, const fs::path& path) {
    if (!j.is_object() || !j.contains("scans") || !j["scans"].is_array() || j["scans"].empty()) {
        throw InputError(path.string(), std::nullopt, "expected {\"scans\": [...]}");
    }
    return j["scans"][0];
}

void CountObjects(const fs::path& path, DatasetStats* stats) {
    const json j = ReadJson(path);
    const json& scan = FirstScan(j, path);
    if (!scan.contains("objects") || !scan["objects"].is_array()) {
        throw InputError(path.string(), std::nullopt, "expected an \"objects\" array");
    }
    for (const json& o : scan["objects"]) {
        const int id = o.value("class_id", -1);
        if (id < 0 || id >= io::kNumClasses) {
            throw InputError(path.string(), std::nullopt, "object with a bad class_id");
        }
        ++stats->instances_per_class[static_cast<std::size_t>(id)];
    }
}

void CountRelationships(const fs::path& path, DatasetStats* stats) {
    const json j = ReadJson(path);
    const json& scan = FirstScan(j, path);
    if (!scan.contains("relationships") || !scan["relationships"].is_array()) {
        throw InputError(path.string(), std::nullopt, "expected a \"relationships\" array");
    }
    for (const json& r : scan["relationships"]) {
        if (!r.is_array() || r.size() < 3 || !r[2].is_number_integer()) {
            throw InputError(path.string(), std::nullopt,
                             "relationship is not [subject, object, predicate_id, name]");
        }
        const int p = r[2].get<int>();
        if (p < 0 || p >= io::kNumPredicates) {
            throw InputError(path.string(), std::nullopt, "relationship with a bad predicate_id");
        }
        ++stats->relationships_per_predicate[static_cast<std::size_t>(p)];
    }
}

void CountScene(const fs::path& path, DatasetStats* stats) {
    const json j = ReadJson(path);
    if (j.contains("frames") && !j["frames"].is_number_integer()) {
        throw InputError(path.string(), std::nullopt, "frames is not an integer");
    }
    const long long frames = j.contains("frames") ? j["frames"].get<long long>() : 0;
    stats->frames += frames;
    if (j.contains("room_type")) {
        RoomType type;
        if (!j["room_type"].is_string() ||
            !ParseRoomType(j["room_type"].get<std::string>(), &type)) {
            throw InputError(path.string(), std::nullopt, "room_type is not a room type");
        }
        ++stats->scenes_per_room_type[static_cast<std::size_t>(type)];
    }
    if (frames <= 0 || !j.contains("coverage")) return;
    const json& c = j["coverage"];
    auto bad = [&](const char* what) { return InputError(path.string(), std::nullopt, what); };
    // A number under `key` of `o`, or `fallback` without one; anything else is malformed.
    auto number = [&](const json& o, const char* key, double fallback, const char* what) {
        if (!o.contains(key)) return fallback;
        if (!o[key].is_number()) throw bad(what);
        return o[key].get<double>();
    };
    if (!c.is_object()) throw bad("coverage is not an object");
    stats->mean_coverage += number(c, "mean", 0.0, "coverage.mean is not a number");
    stats->min_coverage =
        std::min(stats->min_coverage, number(c, "min", 1.0, "coverage.min is not a number"));
    ++stats->scenes_with_coverage;
    if (!c.contains("objects")) return;
    const json& objects = c["objects"];
    if (!objects.is_array()) throw bad("coverage.objects is not an array");
    const std::string scene = path.parent_path().filename().string();
    for (const json& o : objects) {
        if (!o.is_object() || !o.contains("fraction") || !o["fraction"].is_number()) {
            throw bad("coverage object without a fraction");
        }
        if (!o.contains("label") || !o["label"].is_string()) {
            throw bad("coverage object without a label");
        }
        const std::optional<int> class_id = io::ClassIdFromName(o["label"].get<std::string>());
        if (!class_id) throw bad("coverage object with an unknown label");
        if (o.contains("id") && !o["id"].is_number_integer()) {
            throw bad("coverage object with a non-integer id");
        }
        ObjectCoverageEntry entry{scene, o.contains("id") ? o["id"].get<int>() : 0, *class_id,
                                  o["fraction"].get<double>()};
        ++stats->objects_with_coverage;
        stats->objects_below_half += entry.fraction < kPoorCoverage;
        stats->coverage_sum_per_class[static_cast<std::size_t>(entry.class_id)] += entry.fraction;
        ++stats->coverage_count_per_class[static_cast<std::size_t>(entry.class_id)];
        // Keep the lowest few, lowest first (ties: the earlier scene and object stay first).
        auto& low = stats->least_covered;
        const auto at =
            std::upper_bound(low.begin(), low.end(), entry.fraction,
                             [](double f, const ObjectCoverageEntry& e) { return f < e.fraction; });
        if (at - low.begin() < DatasetStats::kLeastCovered) {
            low.insert(at, entry);
            if (static_cast<int>(low.size()) > DatasetStats::kLeastCovered) low.pop_back();
        }
    }
}

}  // namespace

std::vector<std::string> ListSceneFolders(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir, std::nullopt, "not a folder");
    std::vector<std::string> scenes;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind("scene_", 0) != 0 || !e.is_directory()) continue;
        if (fs::is_regular_file(e.path() / "scene.json", ec)) scenes.push_back(e.path().string());
    }
    if (ec) throw InputError(dir, std::nullopt, "cannot list folder: " + ec.message());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

DatasetStats CollectStats(const std::string& dir) {
    DatasetStats stats;
    stats.scenes_per_room_type.assign(kNumRoomTypes, 0);
    stats.instances_per_class.assign(io::kNumClasses, 0);
    stats.relationships_per_predicate.assign(io::kNumPredicates, 0);
    stats.coverage_sum_per_class.assign(io::kNumClasses, 0.0);
    stats.coverage_count_per_class.assign(io::kNumClasses, 0);
    for (const std::string& scene : ListSceneFolders(dir)) {
        const fs::path root(scene);
        CountObjects(root / "gt" / "objects.json", &stats);
        CountRelationships(root / "gt" / "relationships.json", &stats);
        CountScene(root / "scene.json", &stats);
        ++stats.scenes;
    }
    if (stats.scenes_with_coverage > 0) stats.mean_coverage /= stats.scenes_with_coverage;
    return stats;
}

std::string FormatStats(const DatasetStats& stats) {
    std::string out;
    char line[160];
    std::snprintf(line, sizeof(line), "scenes: %d\nframes: %lld\n", stats.scenes, stats.frames);
    out += line;
    out += "rooms:";
    for (std::size_t t = 0; t < stats.scenes_per_room_type.size(); ++t) {
        std::snprintf(line, sizeof(line), "%s %s %d", t ? "," : "",
                      RoomTypeName(static_cast<RoomType>(t)), stats.scenes_per_room_type[t]);
        out += line;
    }
    out += "\n";
    if (stats.scenes_with_coverage > 0) {
        std::snprintf(line, sizeof(line),
                      "object coverage: mean %.3f, lowest object %.3f (%d scenes with frames)\n",
                      stats.mean_coverage, stats.min_coverage, stats.scenes_with_coverage);
        out += line;
        std::snprintf(line, sizeof(line), "objects below half coverage: %d of %d\n",
                      stats.objects_below_half, stats.objects_with_coverage);
        out += line;
        for (const ObjectCoverageEntry& e : stats.least_covered) {
            std::snprintf(line, sizeof(line), "  %s object %d (%s): %.3f\n", e.scene.c_str(),
                          e.object_id, std::string(io::kClassNames[e.class_id]).c_str(),
                          e.fraction);
            out += line;
        }
    }
    long long total = 0;
    const bool coverage = stats.objects_with_coverage > 0;
    out += coverage ? "\n| class | instances | mean coverage |\n|---|---:|---:|\n"
                    : "\n| class | instances |\n|---|---:|\n";
    for (std::size_t i = 0; i < stats.instances_per_class.size(); ++i) {
        std::snprintf(line, sizeof(line), "| %s | %lld |", std::string(io::kClassNames[i]).c_str(),
                      stats.instances_per_class[i]);
        out += line;
        const int counted =
            i < stats.coverage_count_per_class.size() ? stats.coverage_count_per_class[i] : 0;
        if (coverage && counted > 0) {
            std::snprintf(line, sizeof(line), " %.3f |", stats.coverage_sum_per_class[i] / counted);
            out += line;
        } else if (coverage) {
            out += " - |";
        }
        out += "\n";
        total += stats.instances_per_class[i];
    }
    std::snprintf(line, sizeof(line), "| **all** | %lld |", total);
    out += line;
    if (coverage) {
        double sum = 0.0;
        for (double v : stats.coverage_sum_per_class) sum += v;
        std::snprintf(line, sizeof(line), " %.3f |", sum / stats.objects_with_coverage);
        out += line;
    }
    out += "\n";
    total = 0;
    out += "\n| predicate | relationships |\n|---|---:|\n";
    for (std::size_t i = 0; i < stats.relationships_per_predicate.size(); ++i) {
        std::snprintf(line, sizeof(line), "| %s | %lld |\n",
                      std::string(io::kPredicateNames[i]).c_str(),
                      stats.relationships_per_predicate[i]);
        out += line;
        total += stats.relationships_per_predicate[i];
    }
    std::snprintf(line, sizeof(line), "| **all** | %lld |\n", total);
    out += line;
    return out;
}

}  // namespace sgf::synth
