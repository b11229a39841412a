#pragma once
/// Running the sgfusion executable from tests, and per-test temporary folders.

#include <filesystem>
#include <string>

namespace sgf::testing {

/// Exit status and combined stdout + stderr of one sgfusion run.
struct CliResult {
    int status = -1;  ///< exit status, -1 when the process did not exit normally
    std::string out;  ///< stdout and stderr together
};

/// Runs `sgfusion ARGS` (through the shell) and waits for it.
CliResult RunSgfusion(const std::string& args);

/// An empty folder `sgf-PREFIX-NAME` under the test temporary directory (recreated).
std::filesystem::path FreshTempDir(const std::string& prefix, const std::string& name);

/// Number of '\n' in `text`.
int CountLines(const std::string& text);

/// The real 7-Scenes sample in ../shared.
inline const std::string kRealSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";

}  // namespace sgf::testing
