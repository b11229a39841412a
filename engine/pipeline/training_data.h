#pragma once
/// Labelled graphs for training and evaluating the network, extracted by running our own
/// reconstruction and segmentation over generated sequences: the final map and partial maps at
/// several points of each sequence (the partial shapes the network meets online), labelled from
/// the scene's ground truth by the paper's matching rule. Extracted graphs are cached.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/eval/graph_labels.h"
#include "engine/eval/gt_scene.h"
#include "engine/graph/graph_sample.h"
#include "engine/pipeline/pipeline_params.h"
#include "engine/recon/surfel_map.h"

namespace sgf::pipeline {

/// What to extract from each sequence.
struct ExtractParams {
    std::vector<double> fractions = {0.25, 0.5, 0.75, 1.0};  ///< of the frames, ascending, (0,1]
    int points_per_node = 512;                               ///< stored points per segment
    std::uint64_t seed = 7;                                  ///< point sampling
    float assign_distance_m = 0.05f;  ///< surfels farther from the GT surface match nothing
};

/// Labels `sample` (a graph of `map`) from the scene's ground truth: node classes and instances
/// by the paper's segment matching, edge predicates, and the surfel-level truth for mIoU / PQ.
void LabelSample(const recon::SurfelMap& map, const eval::GtSurface& gt,
                 const std::vector<eval::GtRelationship>& relationships, float assign_distance_m,
                 graph::GraphSample* sample);

/// Runs the pipeline over the generated scene in `scene_dir` and returns one labelled graph per
/// fraction (the last is the final map). Throws InputError on unreadable input.
std::vector<graph::GraphSample> ExtractTrainingGraphs(const std::string& scene_dir,
                                                      const PipelineParams& params,
                                                      const ExtractParams& extract);

/// The cache file of `scene_dir`'s graphs: `cache_dir`/<scene>-<key>.graphs, where the key
/// hashes the parameters, the extraction settings and the scene's scene.json (generator version,
/// seeds), so changed parameters re-extract, unchanged ones load, and scenes of two datasets that
/// share a folder name and a cache never take each other's graphs. Throws InputError when
/// scene.json cannot be read.
std::string TrainingGraphCacheFile(const std::string& scene_dir, const std::string& cache_dir,
                                   const PipelineParams& params, const ExtractParams& extract);

/// ExtractTrainingGraphs through the cache file above.
std::vector<graph::GraphSample> LoadOrExtractTrainingGraphs(const std::string& scene_dir,
                                                            const std::string& cache_dir,
                                                            const PipelineParams& params,
                                                            const ExtractParams& extract,
                                                            bool* from_cache = nullptr);

/// The generated scenes in `dir` (sub-folders with gt/ and scene.json), sorted; `dir` itself
/// when it is one scene. Throws InputError when there is none.
std::vector<std::string> ListGeneratedScenes(const std::string& dir);

/// The scene seed recorded in `scene_dir`/scene.json. Throws InputError.
std::uint64_t SceneSeed(const std::string& scene_dir);

/// Deterministic split by scene seed: true for about `share` of seeds (validation).
bool InValidationSplit(std::uint64_t scene_seed, double share);

}  // namespace sgf::pipeline
