#pragma once
/// `run --frame-log FILE`: one CSV row per frame with its wall time, the map size and the
/// process's memory, for the long-run check (docs/BENCHMARKS.md, `make long-run`).

#include <chrono>
#include <cstddef>
#include <string>

namespace sgf::pipeline {
class Pipeline;
}

namespace sgf::app {

/// Collects the rows in memory (a few dozen bytes a frame) and writes them atomically at the end.
class FrameLog {
public:
    /// `path` empty: the log is off and Record does nothing.
    explicit FrameLog(std::string path);
    /// Records frame `done` (1-based count of frames handled) after `pipe` stepped over it: the
    /// wall time and this thread's CPU time since the previous call (read, decode and
    /// processing; CPU time does not count waiting for a busy machine's cores), map and graph
    /// sizes, resident and peak resident memory.
    void Record(std::size_t done, const pipeline::Pipeline& pipe);
    /// Writes the CSV (header `frame,frame_ms,frame_cpu_ms,surfels,stable_surfels,segments,
    /// graph_nodes,graph_edges,rss_mb,peak_rss_mb`). Throws OutputError.
    void Write() const;

private:
    std::string path_;
    std::string csv_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
    double last_cpu_ms_ = 0.0;
};

}  // namespace sgf::app
