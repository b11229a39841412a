#pragma once
/// The bad-input corpus (issue 9): each case writes a small broken sequence, model or output
/// place into a fresh temporary folder, runs the real `sgfusion` on it and checks the documented
/// answer (docs/ERRORS.md): exit status, one error line naming the file, frame and reason, and
/// no output left behind, or with --skip-bad-frames a counted warning and a complete result.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli.h"

namespace sgf::test::bad_input {

namespace fs = std::filesystem;

/// A fresh folder for case `name`.
inline fs::path CaseDir(const std::string& name) {
    return testing::FreshTempDir("bad-input", name);
}

/// Every regular file under `dir` (relative paths), none when it does not exist.
inline std::vector<std::string> FilesUnder(const fs::path& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
         it.increment(ec)) {
        if (it->is_regular_file()) names.push_back(fs::relative(it->path(), dir).string());
    }
    return names;
}

/// The lines of `text` that start with `sgfusion: error: `.
inline std::vector<std::string> ErrorLines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(pos, end - pos);
        if (line.rfind("sgfusion: error: ", 0) == 0) lines.push_back(line);
        pos = end + 1;
    }
    return lines;
}

/// Runs `sgfusion ARGS`; success when it exits with `status`, prints exactly one error line that
/// contains every one of `parts`, and leaves no file under `out_dir` (when not empty).
inline ::testing::AssertionResult FailsWith(const std::string& args, int status,
                                            const std::vector<std::string>& parts,
                                            const fs::path& out_dir = {}) {
    const testing::CliResult r = testing::RunSgfusion(args);
    if (r.status != status) {
        return ::testing::AssertionFailure()
               << "exit status " << r.status << ", expected " << status << "; output:\n"
               << r.out;
    }
    const std::vector<std::string> lines = ErrorLines(r.out);
    if (lines.size() != 1) {
        return ::testing::AssertionFailure()
               << lines.size() << " error lines, expected 1; output:\n"
               << r.out;
    }
    for (const std::string& p : parts) {
        if (lines[0].find(p) == std::string::npos) {
            return ::testing::AssertionFailure() << "'" << p << "' missing in: " << lines[0];
        }
    }
    if (!out_dir.empty()) {
        const std::vector<std::string> left = FilesUnder(out_dir);
        if (!left.empty()) {
            return ::testing::AssertionFailure()
                   << left.size() << " files left in " << out_dir << ", e.g. " << left[0];
        }
    }
    return ::testing::AssertionSuccess() << lines[0];
}

/// `sgfusion run SEQUENCE --out OUT --no-gnn EXTRA` as an argument string.
inline std::string RunArgs(const fs::path& sequence, const fs::path& out,
                           const std::string& extra = "") {
    return "run " + sequence.string() + " --out " + out.string() + " --no-gnn" +
           (extra.empty() ? "" : " " + extra);
}

}  // namespace sgf::test::bad_input
