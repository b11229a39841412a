#pragma once
/// Errors: SGF_ASSERT for programmer errors (on in release), InputError for bad input.

#include <optional>
#include <stdexcept>
#include <string>

namespace sgf {

/// Process exit statuses of `sgfusion` (documented in docs/ERRORS.md).
enum class ExitCode : int {
    kOk = 0,
    kFailure = 1,        ///< unexpected internal error
    kUsage = 2,          ///< bad command line
    kBadInput = 3,       ///< unreadable or invalid input data
    kOutputError = 4,    ///< an output could not be written
    kInterrupted = 130,  ///< stopped by SIGINT or SIGTERM (128 + SIGINT, the shell convention)
};

/// Bad input found at an API boundary. `what()` is one line: "FILE: frame N: REASON".
class InputError : public std::runtime_error {
public:
    InputError(std::string file, std::optional<long long> frame, std::string reason);
    const std::string& file() const { return file_; }
    const std::optional<long long>& frame() const { return frame_; }
    const std::string& reason() const { return reason_; }

private:
    std::string file_;
    std::optional<long long> frame_;
    std::string reason_;
};

/// An output could not be written (permissions, full disk). `what()` names the file.
class OutputError : public std::runtime_error {
public:
    OutputError(const std::string& file, const std::string& reason);
};

[[noreturn]] void AssertFailed(const char* expr, const char* file, int line, const char* msg);

}  // namespace sgf

/// Checks a programmer invariant; stays on in release builds.
#define SGF_ASSERT(expr)                                                      \
    do {                                                                      \
        if (!(expr)) ::sgf::AssertFailed(#expr, __FILE__, __LINE__, nullptr); \
    } while (0)

/// Like SGF_ASSERT with an explanatory message.
#define SGF_ASSERT_MSG(expr, msg)                                           \
    do {                                                                    \
        if (!(expr)) ::sgf::AssertFailed(#expr, __FILE__, __LINE__, (msg)); \
    } while (0)
