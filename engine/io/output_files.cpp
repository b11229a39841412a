#include "engine/io/output_files.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "engine/core/error.h"
#include "engine/core/interrupt.h"
#include "engine/io/image_io.h"

namespace sgf::io {

namespace fs = std::filesystem;

void WriteFilesAtomic(const std::vector<OutputFile>& files) {
    const std::string suffix = ".partial-" + std::to_string(::getpid());
    std::vector<std::string> staged;
    const auto discard = [&staged] {
        std::error_code ec;
        for (const std::string& s : staged) fs::remove(s, ec);
    };
    try {
        for (const auto& [path, bytes] : files) {
            ThrowIfInterrupted("before writing " + path);
            WriteFileAtomic(path + suffix, bytes);
            staged.push_back(path + suffix);
        }
    } catch (...) {
        discard();
        throw;
    }
    // Every file is staged: the renames are quick and are not interrupted, so a stop never
    // leaves an old and new file mix.
    for (std::size_t k = 0; k < files.size(); ++k) {
        std::error_code ec;
        fs::rename(staged[k], files[k].first, ec);
        if (ec) {
            discard();
            throw OutputError(files[k].first, ec.message());
        }
    }
}

void PrepareOutputDir(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) {
        throw OutputError(dir, ec ? ec.message() : std::string("not a folder"));
    }
    const std::string probe =
        (fs::path(dir) / (".sgf-probe-" + std::to_string(::getpid()))).string();
    WriteFileAtomic(probe, std::string());
    fs::remove(probe, ec);
}

}  // namespace sgf::io
