#pragma once
/// Counts over a written dataset: instances per class and relationships per predicate, read
/// back from every scene's gt/objects.json and gt/relationships.json.

#include <string>
#include <vector>

namespace sgf::synth {

/// Totals over the scenes of a dataset folder.
struct DatasetStats {
    int scenes = 0;
    long long frames = 0;
    std::vector<long long> instances_per_class;          ///< indexed by class id (io::kClassNames)
    std::vector<long long> relationships_per_predicate;  ///< indexed by predicate id
    double mean_coverage = 0.0;  ///< mean over scenes with frames of scene.json coverage.mean
    double min_coverage = 1.0;   ///< smallest per-object coverage over those scenes
    int scenes_with_coverage = 0;
};

/// The finished scene folders (scene_* holding scene.json) directly under `dir`, sorted.
/// Throws InputError when `dir` is not a folder.
std::vector<std::string> ListSceneFolders(const std::string& dir);

/// Reads the ground truth of every finished scene under `dir`. Throws InputError naming the
/// file on unreadable or malformed JSON.
DatasetStats CollectStats(const std::string& dir);

/// A Markdown report: scenes and frames, then a class table and a predicate table.
std::string FormatStats(const DatasetStats& stats);

}  // namespace sgf::synth
