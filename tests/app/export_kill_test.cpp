// Never lose data: `sgfusion export` killed (SIGKILL) in the middle of writing leaves no truncated
// file at a final path; the previous complete outputs stay as they were.
//
// SGF_TEST_WRITE_PAUSE_MS makes every write stop half-way for that long (engine/io/image_io.cpp),
// so the kill lands mid-write every time: the test waits until a half-written temporary file
// exists before it kills.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <tiny_gltf.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/io/ply.h"
#include "tests/support/cli.h"
#include "tests/support/result_fixture.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kExportSet = {
    "scene.glb",    "graph.dot",          "graph.svg",        "graph.png",
    "objects.json", "relationships.json", "predictions.json", "semantic.ply"};

std::string ReadFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Parses `path` by its kind; "" when complete, else what is wrong.
std::string CheckComplete(const fs::path& path) {
    const std::string bytes = ReadFile(path);
    const std::string name = path.filename().string();
    const auto ends_with = [&bytes](const std::string& tail) {
        return bytes.size() >= tail.size() &&
               bytes.compare(bytes.size() - tail.size(), tail.size(), tail) == 0;
    };
    try {
        if (name.ends_with(".json")) {
            const nlohmann::json parsed = nlohmann::json::parse(bytes);
            if (parsed.is_discarded()) return "json does not parse";
        } else if (name.ends_with(".ply")) {
            sgf::io::PlyFile::Parse({bytes.begin(), bytes.end()}, name);
        } else if (name.ends_with(".glb")) {
            tinygltf::TinyGLTF loader;
            tinygltf::Model model;
            std::string err, warn;
            if (!loader.LoadBinaryFromMemory(&model, &err, &warn,
                                             reinterpret_cast<const unsigned char*>(bytes.data()),
                                             static_cast<unsigned int>(bytes.size()))) {
                return "glb does not load: " + err;
            }
        } else if (name.ends_with(".svg")) {
            if (!ends_with("</svg>\n")) return "svg without its end";
        } else if (name.ends_with(".png")) {
            if (bytes.size() < 12 || bytes.compare(bytes.size() - 8, 4, "IEND") != 0) {
                return "png without IEND";
            }
        } else if (name.ends_with(".dot")) {
            if (!ends_with("}\n")) return "dot without its closing brace";
        }
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// Starts `sgfusion ARGS...` with SGF_TEST_WRITE_PAUSE_MS=`pause_ms`; returns its pid.
pid_t Spawn(const std::vector<std::string>& args, int pause_ms) {
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e) env_text.emplace_back(*e);
    env_text.push_back("SGF_TEST_WRITE_PAUSE_MS=" + std::to_string(pause_ms));
    std::vector<char*> env;
    for (std::string& s : env_text) env.push_back(s.data());
    env.push_back(nullptr);
    std::vector<std::string> argv_text = {SGF_SGFUSION_EXE};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_text) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    EXPECT_EQ(rc, 0);
    return pid;
}

// A temporary file of the atomic writer (NAME.partial-PID.tmp-XXXXXX) with some bytes in it.
std::optional<fs::path> HalfWritten(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name.find(".partial-") != std::string::npos &&
            name.find(".tmp-") != std::string::npos && e.file_size(ec) > 0) {
            return e.path();
        }
    }
    return std::nullopt;
}

// Runs an export into `out`, kills it once a file is half-written; returns that file.
fs::path KillMidWrite(const fs::path& result, const fs::path& out) {
    fs::create_directories(out);
    const pid_t pid = Spawn({"export", result.string(), "--out", out.string()}, 4000);
    std::optional<fs::path> half;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!(half = HalfWritten(out)) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the export ended itself";
    EXPECT_TRUE(half.has_value()) << "no half-written file seen in " << out;
    return half.value_or(fs::path());
}

TEST(ExportKillTest, KilledMidWriteLeavesNoFinalFile) {
    const fs::path dir = sgf::testing::FreshTempDir("export-kill", "fresh");
    sgf::test::WriteResultFixture((dir / "result").string());
    // The complete set, for sizes.
    ASSERT_EQ(sgf::testing::RunSgfusion("export " + (dir / "result").string() + " --out " +
                                        (dir / "complete").string())
                  .status,
              0);

    const fs::path half = KillMidWrite(dir / "result", dir / "killed");
    ASSERT_FALSE(half.empty());
    // The kill landed mid-write: the temporary file is shorter than the file it was to become.
    const std::string final_name =
        half.filename().string().substr(0, half.filename().string().find(".partial-"));
    EXPECT_LT(fs::file_size(half), fs::file_size(dir / "complete" / final_name)) << final_name;
    for (const std::string& name : kExportSet) {
        EXPECT_FALSE(fs::exists(dir / "killed" / name)) << name << " at its final path";
    }
}

TEST(ExportKillTest, KilledRewriteKeepsThePreviousCompleteSet) {
    const fs::path dir = sgf::testing::FreshTempDir("export-kill", "rewrite");
    sgf::test::WriteResultFixture((dir / "result").string());
    ASSERT_EQ(sgf::testing::RunSgfusion("export " + (dir / "result").string()).status, 0);
    std::map<std::string, std::string> before;
    for (const std::string& name : kExportSet) before[name] = ReadFile(dir / "result" / name);

    // A different result (no predictions) rewrites every file; the kill comes mid-write.
    sgf::test::WriteResultFixture((dir / "result").string(), {.predictions = false});
    const fs::path half = KillMidWrite(dir / "result", dir / "result");
    ASSERT_FALSE(half.empty());
    for (const std::string& name : kExportSet) {
        const fs::path path = dir / "result" / name;
        ASSERT_TRUE(fs::exists(path)) << name;
        EXPECT_EQ(CheckComplete(path), "") << name;
        EXPECT_EQ(ReadFile(path), before[name]) << name << " changed although the export died";
    }
    // The killed export's leftovers are only temporaries, never at a final path; a new export
    // completes normally.
    const sgf::testing::CliResult again =
        sgf::testing::RunSgfusion("export " + (dir / "result").string());
    ASSERT_EQ(again.status, 0) << again.out;
    for (const std::string& name : kExportSet) {
        EXPECT_EQ(CheckComplete(dir / "result" / name), "") << name;
    }
    EXPECT_NE(ReadFile(dir / "result" / "scene.glb"), before["scene.glb"]);
}

}  // namespace
