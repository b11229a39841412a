#include "engine/export/export_set.h"

#include <filesystem>

#include <fmt/format.h>

#include "engine/export/graph_picture.h"
#include "engine/export/scene_files.h"
#include "engine/io/image_io.h"

namespace sgf::exporter {

namespace fs = std::filesystem;

std::string ExportSummary::Describe() const {
    return fmt::format(
        "wrote {}: scene.glb ({} surfels, {} segments in {} instances), graph.dot/.svg/.png "
        "({} edges, {} relationships), objects.json, relationships.json, predictions.json, "
        "semantic.ply{}",
        out_dir, surfels, segments, instances, edges, relationships,
        predictions ? "" : " (no predictions in graph.json: classes unknown)");
}

std::vector<io::OutputFile> ExportFiles(const ResultScene& scene, const std::string& out_dir,
                                        const ExportOptions& options) {
    const auto path = [&out_dir](std::string_view name) {
        return (fs::path(out_dir) / std::string(name)).string();
    };
    GraphPictures pictures = DrawGraph(scene, options.graph);
    std::vector<io::OutputFile> files;
    files.emplace_back(path("scene.glb"), SceneGlb(scene, options.glb));
    files.emplace_back(path("graph.dot"), io::TextBytes(pictures.dot));
    files.emplace_back(path("graph.svg"), io::TextBytes(pictures.svg));
    files.emplace_back(path("graph.png"), std::move(pictures.png));
    files.emplace_back(path("objects.json"), io::TextBytes(ObjectsJson(scene)));
    files.emplace_back(path("relationships.json"), io::TextBytes(RelationshipsJson(scene)));
    files.emplace_back(path("predictions.json"), io::TextBytes(PredictionsJson(scene)));
    files.emplace_back(path("semantic.ply"), SemanticPly(scene));
    return files;
}

ExportSummary Summarise(const ResultScene& scene, const std::string& out_dir) {
    ExportSummary s;
    s.out_dir = out_dir;
    s.surfels = scene.surfels.size();
    s.segments = scene.segments.size();
    s.instances = scene.instances.size();
    s.edges = scene.edges.size();
    s.relationships = scene.Relationships().size();
    s.predictions = scene.HasPredictions();
    s.frames = scene.frames;
    return s;
}

ExportSummary ExportResult(const std::string& result_dir, const std::string& out_dir,
                           const ExportOptions& options) {
    const ResultScene scene = ReadResultDir(result_dir);
    io::PrepareOutputDir(out_dir);
    io::WriteFilesAtomic(ExportFiles(scene, out_dir, options));
    return Summarise(scene, out_dir);
}

ExportSummary ExportGlb(const std::string& result_dir, const std::string& glb_path,
                        const GlbOptions& options) {
    const ResultScene scene = ReadResultDir(result_dir);
    const fs::path parent = fs::path(glb_path).parent_path();
    if (!parent.empty()) io::PrepareOutputDir(parent.string());
    io::WriteFileAtomic(glb_path, SceneGlb(scene, options));
    return Summarise(scene, glb_path);
}

}  // namespace sgf::exporter
