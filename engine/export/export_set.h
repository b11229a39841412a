#pragma once
/// `sgfusion export`: from a result folder (segments.ply + graph.json) to the whole set of
/// exported files, each written all-or-nothing (io::WriteFilesAtomic).

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "engine/export/gltf_writer.h"
#include "engine/export/graph_picture.h"
#include "engine/export/result_scene.h"
#include "engine/io/output_files.h"

namespace sgf::exporter {

/// The files ExportFiles makes, in this order (formats in docs/FORMATS.md).
inline constexpr std::array<std::string_view, 8> kExportFileNames = {
    "scene.glb",    "graph.dot",          "graph.svg",        "graph.png",
    "objects.json", "relationships.json", "predictions.json", "semantic.ply"};

/// What to export and how.
struct ExportOptions {
    GlbOptions glb;             ///< geometry of scene.glb
    GraphPictureOptions graph;  ///< what graph.dot/.svg/.png draw
};

/// Counts of one export, for messages and batch summaries.
struct ExportSummary {
    std::string out_dir;
    std::size_t surfels = 0;
    std::size_t segments = 0;
    std::size_t instances = 0;
    std::size_t edges = 0;
    std::size_t relationships = 0;  ///< predicted (edge, predicate) pairs
    bool predictions = false;       ///< graph.json carried predictions
    int frames = 0;
    /// One line: "wrote DIR: scene.glb (N segments in M instances), graph.svg, ...".
    std::string Describe() const;
};

/// Every exported file of `scene` with its final path in `out_dir`. Throws OutputError when a
/// file cannot be made (Graphviz failure, scene too large for GLB).
std::vector<io::OutputFile> ExportFiles(const ResultScene& scene, const std::string& out_dir,
                                        const ExportOptions& options = {});

/// Counts of `scene` as ExportResult reports them.
ExportSummary Summarise(const ResultScene& scene, const std::string& out_dir);

/// Reads `result_dir` and writes the whole set into `out_dir` (created; may be the same
/// folder). Throws InputError for a bad result folder, OutputError when writing fails.
ExportSummary ExportResult(const std::string& result_dir, const std::string& out_dir,
                           const ExportOptions& options = {});

/// Reads `result_dir` and writes only the glTF binary to `glb_path` (its folder is created).
ExportSummary ExportGlb(const std::string& result_dir, const std::string& glb_path,
                        const GlbOptions& options = {});

}  // namespace sgf::exporter
