// The batch mode of `sgfusion export`: scans of a list file, round-robin sharded, run by J worker
// threads (each scan is one synchronous Pipeline and, unless --no-gnn, one prediction of the
// network, as in `sgfusion run`), each written to its own subfolder and marked finished last, so
// a re-run skips what is done.
#include "app/export_batch.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/core/interrupt.h"
#include "engine/gnn/model.h"
#include "engine/io/image_io.h"
#include "engine/io/output_files.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/pipeline_runner.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/pipeline/sequence_run.h"

namespace sgf::app {
namespace {

namespace fs = std::filesystem;

/// What happened to one scan: a row of the summary.
struct ScanRow {
    std::string scan;
    std::string path;
    std::string status = "failed";  // done | skipped | failed | interrupted
    int frames = 0;
    std::size_t segments = 0;
    std::size_t instances = 0;
    std::size_t edges = 0;
    double time_s = 0.0;
    std::string error;
    int exit_code = 0;
};

std::string Trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

nlohmann::json MarkerJson(const ScanRow& row) {
    return {{"scan", row.scan},         {"path", row.path},           {"frames", row.frames},
            {"segments", row.segments}, {"instances", row.instances}, {"edges", row.edges},
            {"time_s", row.time_s}};
}

// A finished scan's row from its marker; nullopt when there is none or it does not parse (the
// marker is written atomically, so that only happens with a foreign file: the scan is redone).
std::optional<ScanRow> ReadMarker(const fs::path& dir, const ScanEntry& scan) {
    const fs::path marker = dir / kDoneMarker;
    std::error_code ec;
    if (!fs::is_regular_file(marker, ec)) return std::nullopt;
    try {
        const nlohmann::json j = nlohmann::json::parse(io::ReadTextFile(marker.string()));
        ScanRow row;
        row.scan = scan.scan_id;
        row.path = scan.path;
        row.status = "skipped";
        row.frames = j.at("frames").get<int>();
        row.segments = j.at("segments").get<std::size_t>();
        row.instances = j.at("instances").get<std::size_t>();
        row.edges = j.at("edges").get<std::size_t>();
        row.time_s = j.at("time_s").get<double>();
        return row;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

/// The network shared by the worker threads (nullptr: --no-gnn). Each scan runs the online
/// pipeline inline (`run --sync`: the same result as `run --sync` on that scan); updates of
/// different scans take turns on the model, as LibTorch modules are not documented as safe to
/// call from several threads at once.
struct Predictor {
    const gnn::Model* model = nullptr;
    mutable std::mutex mutex;

    pipeline::OnlineParams Online() const {
        pipeline::OnlineParams online;
        online.sync = true;
        online.model_mutex = &mutex;
        return online;
    }
};

// The work of `sgfusion run --sync` on one scan, then the export of its folder, then the
// marker.
ScanRow ProcessScan(const ScanEntry& scan, const BatchArgs& args,
                    const pipeline::PipelineParams& params, const Predictor& predictor,
                    bool show_progress) {
    const auto start = std::chrono::steady_clock::now();
    const fs::path dir = fs::path(args.out) / scan.scan_id;
    auto source = io::OpenFrameSource(scan.path, args.source);
    io::PrepareOutputDir(dir.string());

    pipeline::PipelineRunner runner(params, predictor.model, predictor.Online());
    const pipeline::Pipeline& pipe = runner.pipeline();
    pipeline::SequenceRunResult run;
    {
        FrameProgress progress;
        run = pipeline::RunSequence(*source, runner, [&](std::size_t done, std::size_t n) {
            if (show_progress) progress.Show(scan.scan_id.c_str(), done, n);
        });
    }
    if (run.timings.size() == 0) throw InputError(scan.path, std::nullopt, "no readable frames");
    std::optional<pipeline::GraphPredictions> predictions;
    if (predictor.model != nullptr) predictions = runner.Predictions();
    io::WriteFilesAtomic({
        {(dir / "segments.ply").string(), pipeline::SegmentsPly(pipe.map())},
        {(dir / "graph.json").string(),
         io::TextBytes(pipeline::GraphJson(pipe.graph(), params, scan.scan_id, pipe.frames(), 1,
                                           predictions ? &*predictions : nullptr,
                                           &source->Gravity(), &run.trajectory))},
        {(dir / "timing.json").string(), io::TextBytes(run.timings.ToJson())},
    });
    const exporter::ExportSummary summary =
        exporter::ExportResult(dir.string(), dir.string(), args.exports);

    ScanRow row;
    row.scan = scan.scan_id;
    row.path = scan.path;
    row.status = "done";
    row.frames = summary.frames;
    row.segments = summary.segments;
    row.instances = summary.instances;
    row.edges = summary.edges;
    row.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    io::WriteFileAtomic((dir / kDoneMarker).string(), MarkerJson(row).dump(1) + "\n");
    return row;
}

ScanRow FailedRow(const ScanEntry& scan, const std::string& error, ExitCode code) {
    ScanRow row;
    row.scan = scan.scan_id;
    row.path = scan.path;
    row.error = error;
    row.exit_code = static_cast<int>(code);
    return row;
}

ScanRow ProcessScanCaught(const ScanEntry& scan, const BatchArgs& args,
                          const pipeline::PipelineParams& params, const Predictor& predictor,
                          bool show_progress) {
    try {
        return ProcessScan(scan, args, params, predictor, show_progress);
    } catch (const Interrupted& e) {
        ScanRow row = FailedRow(scan, e.what(), ExitCode::kInterrupted);
        row.status = "interrupted";
        return row;
    } catch (const InputError& e) {
        return FailedRow(scan, e.what(), ExitCode::kBadInput);
    } catch (const OutputError& e) {
        return FailedRow(scan, e.what(), ExitCode::kOutputError);
    } catch (const std::exception& e) {
        return FailedRow(scan, e.what(), ExitCode::kFailure);
    }
}

std::string CsvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string SummaryCsv(const std::vector<ScanRow>& rows) {
    std::string csv = "scan,status,frames,segments,instances,edges,time_s,path,error\n";
    for (const ScanRow& r : rows) {
        csv += fmt::format("{},{},{},{},{},{},{:.3f},{},{}\n", CsvField(r.scan), r.status, r.frames,
                           r.segments, r.instances, r.edges, r.time_s, CsvField(r.path),
                           CsvField(r.error));
    }
    return csv;
}

std::string SummaryTable(const std::vector<ScanRow>& rows) {
    std::size_t w = 4;
    for (const ScanRow& r : rows) w = std::max(w, r.scan.size());
    std::string t = fmt::format("{:<{}}  {:<7}  {:>6}  {:>8}  {:>9}  {:>6}  {:>8}\n", "scan", w,
                                "status", "frames", "segments", "instances", "edges", "time_s");
    for (const ScanRow& r : rows) {
        t += fmt::format("{:<{}}  {:<7}  {:>6}  {:>8}  {:>9}  {:>6}  {:>8.1f}\n", r.scan, w,
                         r.status, r.frames, r.segments, r.instances, r.edges, r.time_s);
    }
    return t;
}

// Runs the scans `todo` (indices into `scans`) on up to args.jobs threads into `rows`, with a
// line per finished scan.
void RunScans(const std::vector<ScanEntry>& scans, const std::vector<std::size_t>& todo,
              const BatchArgs& args, const pipeline::PipelineParams& params,
              const Predictor& predictor, std::vector<ScanRow>* rows) {
    std::mutex print_mutex;
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> finished{0};
    const bool show_progress = args.jobs == 1;
    const auto worker = [&] {
        // After Ctrl-C no new scan starts; the running ones stop at their next frame or write.
        for (std::size_t t = next++; t < todo.size() && !InterruptRequested(); t = next++) {
            const std::size_t k = todo[t];
            (*rows)[k] = ProcessScanCaught(scans[k], args, params, predictor, show_progress);
            const ScanRow& r = (*rows)[k];
            if (r.status == "interrupted") continue;
            std::lock_guard<std::mutex> lock(print_mutex);
            const std::size_t n = ++finished;
            if (r.status == "done") {
                std::cout << fmt::format(
                    "export: [{}/{}] {}: {} frames, {} segments, {} instances, {} edges, "
                    "{:.1f} s\n",
                    n, todo.size(), r.scan, r.frames, r.segments, r.instances, r.edges, r.time_s);
                std::cout.flush();
            } else {
                std::fprintf(stderr, "sgfusion: scan failed: [%zu/%zu] %s: %s\n", n, todo.size(),
                             r.scan.c_str(), r.error.c_str());
            }
        }
    };
    const int threads = static_cast<int>(std::min<std::size_t>(args.jobs, todo.size()));
    std::vector<std::thread> pool;
    for (int j = 1; j < threads; ++j) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

// The summary table and last line; the exit status (of the first failed scan, else 0).
int Report(const std::vector<ScanRow>& rows, const std::string& csv_path) {
    std::size_t failed = 0, skipped = 0;
    const ScanRow* first_failure = nullptr;
    for (const ScanRow& r : rows) {
        skipped += r.status == "skipped";
        if (r.status != "failed") continue;
        ++failed;
        if (!first_failure) first_failure = &r;
    }
    std::cout << SummaryTable(rows)
              << fmt::format("export: {} done, {} skipped, {} failed; summary in {}\n",
                             rows.size() - failed - skipped, skipped, failed, csv_path);
    std::cout.flush();
    if (!first_failure) return 0;
    std::fprintf(stderr, "sgfusion: error: %zu of %zu scans failed (first: %s: %s)\n", failed,
                 rows.size(), first_failure->scan.c_str(), first_failure->error.c_str());
    return first_failure->exit_code;
}

}  // namespace

std::vector<ScanEntry> ReadScanList(const std::string& path) {
    std::istringstream in(io::ReadTextFile(path));
    std::vector<ScanEntry> scans;
    std::map<std::string, int> line_of;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        line = Trim(line);
        if (line.empty() || line[0] == '#') continue;
        ScanEntry e{line, pipeline::ScanIdFromPath(line), number};
        const auto [it, fresh] = line_of.emplace(e.scan_id, number);
        if (!fresh) {
            throw InputError(path, std::nullopt,
                             fmt::format("line {}: scan id '{}' repeats line {} (their outputs "
                                         "would share a folder)",
                                         number, e.scan_id, it->second));
        }
        scans.push_back(std::move(e));
    }
    if (scans.empty()) throw InputError(path, std::nullopt, "the list names no scans");
    return scans;
}

std::vector<ScanEntry> ShardOf(const std::vector<ScanEntry>& scans, int index, int count) {
    SGF_ASSERT(count >= 1 && index >= 0 && index < count);
    std::vector<ScanEntry> out;
    for (std::size_t k = 0; k < scans.size(); ++k) {
        if (static_cast<int>(k % static_cast<std::size_t>(count)) == index) out.push_back(scans[k]);
    }
    return out;
}

void ParseShard(const std::string& text, int* index, int* count) {
    const auto slash = text.find('/');
    try {
        if (slash == std::string::npos) throw std::invalid_argument("no slash");
        std::size_t used_i = 0, used_n = 0;
        const std::string i_text = text.substr(0, slash), n_text = text.substr(slash + 1);
        *index = std::stoi(i_text, &used_i);
        *count = std::stoi(n_text, &used_n);
        if (used_i != i_text.size() || used_n != n_text.size()) throw std::invalid_argument("");
    } catch (const std::exception&) {
        throw UsageError("--shard " + text + ": expected I/N, e.g. 0/4");
    }
    if (*count < 1 || *index < 0 || *index >= *count) {
        throw UsageError("--shard " + text + ": need 0 <= I < N");
    }
}

int RunExportBatch(const BatchArgs& args) {
    const pipeline::PipelineParams params = MakePipelineParams(args.pipeline);
    int shard_index = 0, shard_count = 1;
    ParseShard(args.shard, &shard_index, &shard_count);
    if (args.jobs < 1) throw UsageError("--jobs must be at least 1");

    const std::vector<ScanEntry> all = ReadScanList(args.list);
    const std::vector<ScanEntry> scans = ShardOf(all, shard_index, shard_count);
    io::PrepareOutputDir(args.out);
    // As in `sgfusion run`: the model is loaded before any work, so a missing or broken one is
    // one error, not a batch of empty graphs.
    std::optional<gnn::Model> model;
    if (!args.pipeline.no_gnn) {
        model.emplace(LoadInferenceModel(args.model));
    }

    std::vector<ScanRow> rows(scans.size());
    std::vector<std::size_t> todo;
    for (std::size_t k = 0; k < scans.size(); ++k) {
        if (auto done = ReadMarker(fs::path(args.out) / scans[k].scan_id, scans[k])) {
            rows[k] = *done;
        } else {
            todo.push_back(k);
        }
    }
    std::cout << fmt::format(
        "export: shard {}/{} of {}: {} scans, {} finished earlier (skipped), {} to run with {} "
        "job{}\n",
        shard_index, shard_count, args.list, scans.size(), scans.size() - todo.size(), todo.size(),
        args.jobs, args.jobs == 1 ? "" : "s");
    std::cout.flush();
    RunScans(scans, todo, args, params, Predictor{model ? &*model : nullptr}, &rows);
    if (InterruptRequested()) {
        // Finished scans have their folders and markers (a re-run skips them); no summary is
        // written for a batch that did not run to its end.
        std::size_t finished = 0;
        for (const ScanRow& r : rows) finished += r.status == "done" || r.status == "skipped";
        throw Interrupted(fmt::format("after {} of {} scans had finished (run again to resume)",
                                      finished, rows.size()));
    }

    const std::string csv_name =
        shard_count == 1 ? std::string("summary.csv")
                         : fmt::format("summary-{}-of-{}.csv", shard_index, shard_count);
    const std::string csv_path = (fs::path(args.out) / csv_name).string();
    io::WriteFileAtomic(csv_path, SummaryCsv(rows));
    return Report(rows, csv_path);
}

}  // namespace sgf::app
