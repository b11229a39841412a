#pragma once
/// Counts over a written dataset: instances per class and relationships per predicate, read
/// back from every scene's gt/objects.json and gt/relationships.json, and the trajectory's
/// coverage of each object from scene.json.

#include <string>
#include <vector>

namespace sgf::synth {

/// One object's coverage, for the list of the least covered.
struct ObjectCoverageEntry {
    std::string scene;  ///< scene folder name
    int object_id = 0;
    int class_id = 0;
    double fraction = 0.0;
};

/// Totals over the scenes of a dataset folder.
struct DatasetStats {
    int scenes = 0;
    long long frames = 0;
    std::vector<int> scenes_per_room_type;               ///< indexed by RoomType, from scene.json
    std::vector<long long> instances_per_class;          ///< indexed by class id (io::kClassNames)
    std::vector<long long> relationships_per_predicate;  ///< indexed by predicate id
    double mean_coverage = 0.0;  ///< mean over scenes with frames of scene.json coverage.mean
    double min_coverage = 1.0;   ///< smallest per-object coverage over those scenes
    int scenes_with_coverage = 0;
    int objects_with_coverage = 0;                   ///< objects of those scenes
    int objects_below_half = 0;                      ///< of them, under kPoorCoverage (0.5)
    std::vector<double> coverage_sum_per_class;      ///< sum of object coverage, by class id
    std::vector<int> coverage_count_per_class;       ///< objects counted in it, by class id
    std::vector<ObjectCoverageEntry> least_covered;  ///< the kLeastCovered lowest, lowest first
    static constexpr int kLeastCovered = 5;
};

/// The finished scene folders (scene_* holding scene.json) directly under `dir`, sorted.
/// Throws InputError when `dir` is not a folder.
std::vector<std::string> ListSceneFolders(const std::string& dir);

/// Reads the ground truth of every finished scene under `dir`. Throws InputError naming the
/// file on unreadable or malformed JSON.
DatasetStats CollectStats(const std::string& dir);

/// A Markdown report: scenes, frames and rooms per type, the coverage summary (mean, lowest,
/// objects under half and the least covered ones) when scenes have frames, then a class table (with
/// the mean coverage per class when known) and a predicate table.
std::string FormatStats(const DatasetStats& stats);

}  // namespace sgf::synth
