#include "engine/core/error.h"

#include <cstdio>
#include <cstdlib>

namespace sgf {
namespace {

std::string FormatInputError(const std::string& file, const std::optional<long long>& frame,
                             const std::string& reason) {
    std::string text = file;
    if (frame) text += ": frame " + std::to_string(*frame);
    text += ": " + reason;
    // One line, always: a reason taken from a file must not break the message up.
    for (char& c : text) {
        if (c == '\n' || c == '\r') c = ' ';
    }
    return text;
}

}  // namespace

InputError::InputError(std::string file, std::optional<long long> frame, std::string reason)
    : std::runtime_error(FormatInputError(file, frame, reason)),
      file_(std::move(file)),
      frame_(frame),
      reason_(std::move(reason)) {}

OutputError::OutputError(const std::string& file, const std::string& reason)
    : std::runtime_error(file + ": cannot write: " + reason) {}

void AssertFailed(const char* expr, const char* file, int line, const char* msg) {
    std::fprintf(stderr, "sgfusion: internal error: assertion '%s' failed at %s:%d%s%s\n", expr,
                 file, line, msg ? ": " : "", msg ? msg : "");
    std::fflush(stderr);
    std::abort();
}

}  // namespace sgf
