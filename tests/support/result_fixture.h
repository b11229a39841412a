#pragma once
/// A small result folder with known content, as `sgfusion run` writes it (segments.ply,
/// graph.json), with or without the prediction fields the network adds, for the export tests.
///
/// Scene: floor (segment 1, 100 surfels), wall (2, 64), chair seat (3, 25) and back (4, 25)
/// joined by "same part" into instance 3, table (5, 36); 7 surfels with label 0 and 3 with
/// label 99 (no graph segment). Directed edges: 3->1, 4->3, 5->1, 2->1, 4->1.

#include <array>
#include <string>
#include <vector>

namespace sgf::test {

/// What the fixture writes.
struct ResultFixtureOptions {
    bool predictions = true;  ///< model, labels, classes, probabilities, instances
    bool trajectory = true;   ///< a 3-pose trajectory (with predictions only)
};

inline constexpr int kFixtureSurfels = 100 + 64 + 25 + 25 + 36 + 7 + 3;
inline constexpr int kFixtureUnassigned = 10;
inline constexpr const char* kFixtureModel = "fixture-model-1";
inline constexpr const char* kFixtureScan = "fixture_scan";

/// Segment ids in the fixture and their surfel counts.
inline constexpr std::array<int, 5> kFixtureSegments = {1, 2, 3, 4, 5};
inline constexpr std::array<int, 5> kFixtureSegmentSurfels = {100, 64, 25, 25, 36};

/// The class distribution (20 classes) the fixture gives segment `id` (1..5).
std::vector<float> FixtureClassProbs(int id);
/// Predicate distribution (8) of fixture edge from -> to.
std::vector<float> FixturePredicateProbs(int from, int to);

/// Writes `dir`/segments.ply and `dir`/graph.json (creating `dir`).
void WriteResultFixture(const std::string& dir, const ResultFixtureOptions& options = {});

}  // namespace sgf::test
