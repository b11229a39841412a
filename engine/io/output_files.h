#pragma once
/// Writing a set of output files all-or-nothing, and checking an output folder before long work.
/// Every command that writes results goes through these (docs/ERRORS.md: no half-written output).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sgf::io {

/// One output: final path and its complete contents.
using OutputFile = std::pair<std::string, std::vector<std::uint8_t>>;

/// Writes every (path, bytes) pair or none: all go to temporary names in their own folders first
/// (`PATH.partial-PID`, each written with WriteFileAtomic) and are renamed into place only when
/// all were written, so a final path only ever holds a complete file (old or new). Throws
/// OutputError naming the file; staged files are removed on failure. A stop request
/// (engine/core/interrupt.h) before the renames throws Interrupted, likewise removing them.
void WriteFilesAtomic(const std::vector<OutputFile>& files);

/// Creates `dir` (and parents) and checks that a file can be created in it. Throws OutputError.
void PrepareOutputDir(const std::string& dir);

/// Bytes of a text.
inline std::vector<std::uint8_t> TextBytes(const std::string& text) {
    return {text.begin(), text.end()};
}

}  // namespace sgf::io
