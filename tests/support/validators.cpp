#include "tests/support/validators.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>

namespace sgf::testing {
namespace {

const std::string kScripts = std::string(SGF_SOURCE_DIR) + "/scripts/validators";

std::string Quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'') {
            out.append("'\\''");
        } else {
            out.push_back(c);
        }
    }
    out.push_back('\'');
    return out;
}

ValidatorResult Run(const std::string& script, const std::vector<std::string>& args) {
    // Appended piece by piece: `" " + std::string&&` trips GCC 12's -Wrestrict false positive.
    std::string command = Quote(SGF_NODE_EXE);
    command.append(" ").append(Quote(kScripts + "/" + script));
    for (const std::string& a : args) command.append(" ").append(Quote(a));
    command.append(" 2>&1");
    ValidatorResult r;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
    const int raw = pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

}  // namespace

std::string ValidatorsMissing() {
    namespace fs = std::filesystem;
    for (const char* module : {"gltf-validator", "ajv"}) {
        if (!fs::exists(fs::path(kScripts) / "node_modules" / module / "package.json")) {
            return std::string("scripts/validators/node_modules/") + module +
                   " is missing: run scripts/install-deps.sh (npm ci into scripts/validators)";
        }
    }
    const ValidatorResult node = Run("validate-gltf.mjs", {});  // usage error: exit 2
    if (node.status != 2) return "cannot run Node (" + std::string(SGF_NODE_EXE) + "): " + node.out;
    return "";
}

ValidatorResult ValidateGltf(const std::vector<std::string>& files) {
    return Run("validate-gltf.mjs", files);
}

ValidatorResult ValidateJsonSchema(const std::string& schema,
                                   const std::vector<std::string>& files) {
    std::vector<std::string> args = {schema};
    args.insert(args.end(), files.begin(), files.end());
    return Run("validate-json-schema.mjs", args);
}

std::string GraphSchemaPath() { return std::string(SGF_SOURCE_DIR) + "/docs/graph.schema.json"; }

}  // namespace sgf::testing
