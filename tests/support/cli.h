#pragma once
/// Running the sgfusion executable from tests, and per-test temporary folders.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace sgf::testing {

/// Exit status and combined stdout + stderr of one sgfusion run.
struct CliResult {
    int status = -1;  ///< exit status, -1 when the process did not exit normally
    std::string out;  ///< stdout and stderr together
};

/// Runs `sgfusion ARGS` (through the shell) and waits for it.
CliResult RunSgfusion(const std::string& args);

/// Runs the shell command line `command` (stderr joined to stdout) and waits for it.
CliResult RunShell(const std::string& command);

/// Starts `sgfusion ARGS...` without waiting: stdout to /dev/null, stderr to `stderr_path`,
/// the environment plus `extra_env` ("NAME=VALUE" entries). Returns the pid (-1 on failure).
pid_t SpawnSgfusion(const std::vector<std::string>& args, const std::string& stderr_path,
                    const std::vector<std::string>& extra_env = {});

/// How a spawned process ended.
struct ProcessEnd {
    bool exited = false;  ///< false: still running at the deadline (then killed) or signalled
    int status = -1;      ///< exit status when it exited
    int signal = 0;       ///< the signal that ended it, 0 when none
    double seconds = 0;   ///< from the call to the end (or the deadline)
};

/// Waits up to `timeout_s` for `pid` to end; kills it with SIGKILL at the deadline.
ProcessEnd WaitForExit(pid_t pid, double timeout_s);

/// An empty folder `sgf-PREFIX-NAME` under the test temporary directory (recreated).
std::filesystem::path FreshTempDir(const std::string& prefix, const std::string& name);

/// Number of '\n' in `text`.
int CountLines(const std::string& text);

/// The real 7-Scenes sample in ../shared.
inline const std::string kRealSample = std::string(SGF_SHARED_DIR) + "/data/7scenes-redkitchen-50";

}  // namespace sgf::testing
