#pragma once
/// A status line ("frame i/N") on a terminal for the long-running commands,
/// rewritten in place; silent when stderr is a file or a pipe.

#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <string>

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
        if (done % 8 != 0 && done != total) return;
        ShowText(std::string(what) + ": frame " + std::to_string(done) + "/" +
                 std::to_string(total));
    }
    /// Shows any one-line status text.
    void ShowText(const std::string& text) {
        if (!enabled_) return;
        std::fprintf(stderr, "\r\033[K%s", text.c_str());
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
