#pragma once
/// A "frame i/N" status line on a terminal for the sequence-processing commands (run, bench),
/// rewritten in place; silent when stderr is a file or a pipe.

#include <unistd.h>

#include <cstddef>
#include <cstdio>

namespace sgf::app {

/// Progress of a frame loop on stderr.
class FrameProgress {
public:
    FrameProgress() : enabled_(isatty(STDERR_FILENO) == 1) {}
    ~FrameProgress() { Clear(); }
    FrameProgress(const FrameProgress&) = delete;
    FrameProgress& operator=(const FrameProgress&) = delete;

    /// Shows "`what` frame done/total" (at most every 8th frame, and the last).
    void Show(const char* what, std::size_t done, std::size_t total) {
        if (!enabled_ || (done % 8 != 0 && done != total)) return;
        std::fprintf(stderr, "\r\033[K%s: frame %zu/%zu", what, done, total);
        std::fflush(stderr);
        shown_ = true;
    }
    /// Removes the line.
    void Clear() {
        if (!shown_) return;
        std::fprintf(stderr, "\r\033[K");
        std::fflush(stderr);
        shown_ = false;
    }

private:
    bool enabled_;
    bool shown_ = false;
};

}  // namespace sgf::app
