#include "app/frame_log.h"

#include <fmt/format.h>

#include <time.h>

#include <fstream>
#include <sstream>
#include <utility>

#include "engine/io/image_io.h"
#include "engine/pipeline/pipeline.h"

namespace sgf::app {
namespace {

// VmRSS and VmHWM of this process, MiB (0 where /proc is unavailable).
std::pair<double, double> RssMb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    double rss_kb = 0.0, hwm_kb = 0.0;
    while (std::getline(in, line)) {
        double* target = line.rfind("VmRSS:", 0) == 0   ? &rss_kb
                         : line.rfind("VmHWM:", 0) == 0 ? &hwm_kb
                                                        : nullptr;
        if (target) std::istringstream(line.substr(6)) >> *target;
    }
    return {rss_kb / 1024.0, hwm_kb / 1024.0};
}

// CPU time of the calling thread, milliseconds.
double ThreadCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace

FrameLog::FrameLog(std::string path) : path_(std::move(path)) {
    if (!path_.empty()) {
        last_cpu_ms_ = ThreadCpuMs();
        csv_ =
            "frame,frame_ms,frame_cpu_ms,surfels,stable_surfels,segments,graph_nodes,graph_edges,"
            "rss_mb,peak_rss_mb\n";
    }
}

void FrameLog::Record(std::size_t done, const pipeline::Pipeline& pipe) {
    if (path_.empty()) return;
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    const double cpu_ms = ThreadCpuMs();
    const double frame_cpu_ms = cpu_ms - last_cpu_ms_;
    last_cpu_ms_ = cpu_ms;
    const auto [rss, hwm] = RssMb();
    csv_ +=
        fmt::format("{},{:.2f},{:.2f},{},{},{},{},{},{:.1f},{:.1f}\n", done, ms, frame_cpu_ms,
                    pipe.map().size(), pipe.map().StableCount(), pipe.map().SegmentCount(),
                    pipe.graph().nodes().size(), pipe.graph().neighbours().EdgeCount(), rss, hwm);
}

void FrameLog::Write() const {
    if (!path_.empty()) io::WriteFileAtomic(path_, csv_);
}

}  // namespace sgf::app
