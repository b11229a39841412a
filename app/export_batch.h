#pragma once
/// `sgfusion export --list FILE --out DIR [--shard I/N] [--jobs J]`: the pipeline and the export
/// for many sequences, one subfolder per scan, resumable and shardable (docs/FORMATS.md,
/// "Batch export").

#include <cstddef>
#include <string>
#include <vector>

#include "app/command.h"
#include "engine/export/export_set.h"
#include "engine/io/frame_source.h"

namespace sgf::app {

/// One scan of a list file.
struct ScanEntry {
    std::string path;     ///< sequence path as listed
    std::string scan_id;  ///< its subfolder name (pipeline::ScanIdFromPath)
    int line = 0;         ///< 1-based line in the list file
};

/// Reads a list file: one sequence path per line; blank lines and lines starting with '#' are
/// skipped; surrounding whitespace is trimmed. Throws InputError naming the file (missing, no
/// scans, two entries with the same scan id).
std::vector<ScanEntry> ReadScanList(const std::string& path);

/// Shard `index` of `count` (0 <= index < count): round-robin, entry k goes to shard k mod count,
/// so every shard gets an even share and the shards cover the list exactly once.
std::vector<ScanEntry> ShardOf(const std::vector<ScanEntry>& scans, int index, int count);

/// Parses "I/N" with 0 <= I < N; throws UsageError otherwise.
void ParseShard(const std::string& text, int* index, int* count);

/// Name of the completion marker written last into each finished scan's folder.
inline constexpr const char* kDoneMarker = "export.done";

/// Everything a batch run needs.
struct BatchArgs {
    std::string list;
    std::string out;
    std::string shard = "0/1";
    int jobs = 1;
    std::string model;
    io::SourceOptions source;
    PipelineOptions pipeline;
    exporter::ExportOptions exports;
};

/// Runs the batch; returns the exit status (0 when every scan of the shard is done).
int RunExportBatch(const BatchArgs& args);

}  // namespace sgf::app
