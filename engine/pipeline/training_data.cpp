#include "engine/pipeline/training_data.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/hash.h"
#include "engine/eval/graph_labels.h"
#include "engine/eval/gt_scene.h"
#include "engine/io/frame_source.h"
#include "engine/io/image_io.h"
#include "engine/pipeline/pipeline.h"
#include "engine/recon/inseg.h"

namespace sgf::pipeline {
namespace {

namespace fs = std::filesystem;

// Bump when extraction or labelling changes (segmentation changes bump recon::kInSegVersion).
constexpr int kExtractVersion = 3;

std::string CacheKey(const PipelineParams& params, const ExtractParams& extract,
                     const std::string& scene_json) {
    std::ostringstream s;
    s << kExtractVersion << ':' << recon::kInSegVersion << PipelineParamsToJson(params, -1)
      << extract.points_per_node << ':' << extract.seed << ':' << extract.assign_distance_m << ':'
      << Fnv1a64(scene_json);
    for (double f : extract.fractions) s << ':' << f;
    std::ostringstream hex;
    hex << std::hex << Fnv1a64(s.str());
    return hex.str();
}

}  // namespace

void LabelSample(const recon::SurfelMap& map, const eval::GtSurface& gt,
                 const std::vector<eval::GtRelationship>& relationships, float assign_distance_m,
                 graph::GraphSample* sample) {
    std::vector<Eigen::Vector3f> positions;
    std::vector<std::int64_t> segment;
    for (std::size_t i = 0; i < map.size(); ++i) {
        if (!map.stable(i)) continue;
        positions.push_back(map.positions()[i]);
        segment.push_back(map.raw_labels()[i]);
    }
    const std::vector<std::uint32_t> instance =
        eval::AssignInstances(gt, positions, assign_distance_m);
    eval::LabelGraphSample(eval::MatchSegments(segment, instance), gt.instance_class, relationships,
                           sample);
    sample->surfel_segment.assign(segment.begin(), segment.end());
    sample->surfel_instance = instance;
    sample->surfel_position.clear();
    sample->surfel_position.reserve(3 * positions.size());
    for (const Eigen::Vector3f& p : positions) {
        sample->surfel_position.insert(sample->surfel_position.end(), {p.x(), p.y(), p.z()});
    }
    sample->instance_class = gt.instance_class;
}

std::vector<graph::GraphSample> ExtractTrainingGraphs(const std::string& scene_dir,
                                                      const PipelineParams& params,
                                                      const ExtractParams& extract) {
    eval::GtSurfaceParams gt_params;
    gt_params.visibility_frame_step = 1000000;  // visibility is not needed for labels
    const eval::GtSurface gt = eval::LoadGtSurface(scene_dir, gt_params);
    const std::vector<eval::GtRelationship> relationships = eval::LoadGtRelationships(scene_dir);
    auto source = io::OpenFrameSource(scene_dir);
    const std::size_t frames = source->Size();
    if (frames == 0) throw InputError(scene_dir, std::nullopt, "no frames");
    std::vector<std::size_t> snapshot_at;
    for (double f : extract.fractions) {
        const auto at = static_cast<std::size_t>(std::ceil(std::clamp(f, 0.0, 1.0) * frames));
        snapshot_at.push_back(std::clamp<std::size_t>(at, 1, frames));
    }
    const std::string scan_id = fs::path(scene_dir).filename().string();
    Pipeline pipe(params);
    std::vector<graph::GraphSample> out;
    std::size_t next = 0;
    for (std::size_t i = 0; i < frames && next < snapshot_at.size(); ++i) {
        pipe.Step(source->Read(i));
        while (next < snapshot_at.size() && snapshot_at[next] == i + 1) {
            graph::GraphSample s = graph::BuildGraphSample(pipe.map(), pipe.graph(),
                                                           extract.points_per_node, extract.seed);
            s.scan_id = scan_id;
            LabelSample(pipe.map(), gt, relationships, extract.assign_distance_m, &s);
            out.push_back(std::move(s));
            ++next;
        }
    }
    return out;
}

std::string TrainingGraphCacheFile(const std::string& scene_dir, const std::string& cache_dir,
                                   const PipelineParams& params, const ExtractParams& extract) {
    const std::string name = fs::path(scene_dir).filename().string();
    const std::string scene_json = io::ReadTextFile((fs::path(scene_dir) / "scene.json").string());
    return (fs::path(cache_dir) / (name + "-" + CacheKey(params, extract, scene_json) + ".graphs"))
        .string();
}

std::vector<graph::GraphSample> LoadOrExtractTrainingGraphs(const std::string& scene_dir,
                                                            const std::string& cache_dir,
                                                            const PipelineParams& params,
                                                            const ExtractParams& extract,
                                                            bool* from_cache) {
    const fs::path file = TrainingGraphCacheFile(scene_dir, cache_dir, params, extract);
    if (fs::exists(file)) {
        if (from_cache) *from_cache = true;
        return graph::ReadGraphSamples(file.string());
    }
    if (from_cache) *from_cache = false;
    std::vector<graph::GraphSample> graphs = ExtractTrainingGraphs(scene_dir, params, extract);
    std::error_code ec;
    fs::create_directories(cache_dir, ec);
    if (ec) throw OutputError(cache_dir, ec.message());
    graph::WriteGraphSamples(file.string(), graphs);
    return graphs;
}

std::vector<std::string> ListGeneratedScenes(const std::string& dir) {
    const auto is_scene = [](const fs::path& p) {
        return fs::is_directory(p / "gt") && fs::exists(p / "scene.json");
    };
    std::vector<std::string> scenes;
    std::error_code ec;
    if (is_scene(dir)) return {dir};
    if (!fs::is_directory(dir, ec)) throw InputError(dir, std::nullopt, "not a folder");
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        if (entry.is_directory() && is_scene(entry.path())) scenes.push_back(entry.path().string());
    }
    std::sort(scenes.begin(), scenes.end());
    if (scenes.empty()) {
        throw InputError(dir, std::nullopt,
                         "no generated scenes (folders with gt/ and scene.json)");
    }
    return scenes;
}

std::uint64_t SceneSeed(const std::string& scene_dir) {
    const std::string path = scene_dir + "/scene.json";
    std::ifstream in(path);
    if (!in) throw InputError(path, std::nullopt, "cannot open");
    try {
        return nlohmann::json::parse(in).at("scene_seed").get<std::uint64_t>();
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path, std::nullopt, std::string("no scene_seed: ") + e.what());
    }
}

bool InValidationSplit(std::uint64_t scene_seed, double share) {
    std::uint64_t state = scene_seed;
    const std::uint64_t z = SplitMix64(&state);
    return static_cast<double>(z % 10000) < share * 10000.0;
}

}  // namespace sgf::pipeline
