#pragma once
/// Shared by the libFuzzer harnesses: the input as text, and a per-process scratch folder for
/// the readers that open files. A harness lets only InputError pass (the documented answer to
/// bad input); any other exception escapes and libFuzzer reports it as a crash.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sgf::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

/// `TMPDIR`/sgf-fuzz-PID-NAME, created once per process.
inline const std::filesystem::path& ScratchDir(const std::string& name) {
    static const std::filesystem::path dir = [&name] {
        const char* tmp = std::getenv("TMPDIR");
        std::filesystem::path d = std::filesystem::path(tmp ? tmp : "/tmp") /
                                  ("sgf-fuzz-" + std::to_string(::getpid()) + "-" + name);
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes `bytes` to `path` (replacing it).
inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::filesystem::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

/// `text` split at NUL bytes into exactly `n` parts (missing parts empty, extra bytes in the
/// last): how harnesses of multi-file formats take their files from one input.
inline std::vector<std::string> SplitParts(const std::string& text, std::size_t n) {
    std::vector<std::string> parts(n);
    std::size_t k = 0, start = 0;
    for (std::size_t i = 0; i < text.size() && k + 1 < n; ++i) {
        if (text[i] == '\0') {
            parts[k++] = text.substr(start, i - start);
            start = i + 1;
        }
    }
    parts[k] = text.substr(std::min(start, text.size()));
    return parts;
}

}  // namespace sgf::fuzz
