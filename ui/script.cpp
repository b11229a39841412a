#include "ui/script.h"

#include <fstream>
#include <map>
#include <sstream>

#include "engine/core/error.h"
#include "ui/scene_view.h"

namespace sgf::ui {
namespace {

bool IsInt(const std::string& s) {
    if (s.empty()) return false;
    std::size_t used = 0;
    try {
        (void)std::stoll(s, &used);
    } catch (...) {
        return false;
    }
    return used == s.size();
}

bool IsNumber(const std::string& s) {
    if (s.empty()) return false;
    std::size_t used = 0;
    try {
        (void)std::stod(s, &used);
    } catch (...) {
        return false;
    }
    return used == s.size();
}

// An empty string when `c` is well-formed, else the reason.
std::string Check(const ScriptCommand& c) {
    const auto& a = c.args;
    const auto count = [&](std::size_t lo, std::size_t hi) {
        return a.size() >= lo && a.size() <= hi;
    };
    const std::string& n = c.name;
    if (n == "play" || n == "pause" || n == "quit") return a.empty() ? "" : "takes no arguments";
    if (n == "step" || n == "seek") {
        return a.size() == 1 && IsInt(a[0]) && std::stoll(a[0]) >= 0 ? ""
                                                                     : "expects one frame count";
    }
    if (n == "wait") {
        if (a.size() != 1) return "expects N, Nms or idle";
        if (a[0] == "idle" || IsInt(a[0])) return "";
        if (a[0].size() > 2 && a[0].substr(a[0].size() - 2) == "ms" &&
            IsInt(a[0].substr(0, a[0].size() - 2))) {
            return "";
        }
        return "expects N, Nms or idle, not '" + a[0] + "'";
    }
    if (n == "mode") {
        return a.size() == 1 && ParseColorMode(a[0]) ? "" : "expects a colour mode";
    }
    if (n == "select") {
        if (a.size() == 2 && a[0] == "node" && (IsInt(a[1]))) return "";
        if (a.size() == 1 && (a[0] == "largest" || a[0] == "none")) return "";
        if (a.size() == 3 && a[0] == "edge" && IsInt(a[1]) && IsInt(a[2])) return "";
        return "expects 'node ID', 'largest', 'none' or 'edge FROM TO'";
    }
    if (n == "threshold") return a.size() == 1 && IsNumber(a[0]) ? "" : "expects a probability";
    if (n == "same-part") {
        return a.size() == 1 && (a[0] == "on" || a[0] == "off") ? "" : "expects on or off";
    }
    if (n == "back-faces") {
        return a.size() == 1 && (a[0] == "show" || a[0] == "hide") ? "" : "expects show or hide";
    }
    if (n == "camera") {
        if (a.size() == 1 && (a[0] == "reset" || a[0] == "follow")) return "";
        if (a.size() == 2 && a[0] == "zoom" && IsNumber(a[1])) return "";
        if (a.size() == 3 && a[0] == "orbit" && IsNumber(a[1]) && IsNumber(a[2])) return "";
        return "expects reset, follow, 'zoom F' or 'orbit DYAW DPITCH'";
    }
    if (n == "screenshot") {
        if (!count(1, 2)) return "expects FILE.png [window|view]";
        if (a.size() == 2 && a[1] != "window" && a[1] != "view") {
            return "expects window or view, not '" + a[1] + "'";
        }
        return "";
    }
    if (n == "export") {
        return a.size() == 1 &&
                       (a[0] == "gltf" || a[0] == "json" || a[0] == "view" || a[0] == "window")
                   ? ""
                   : "expects gltf, json, view or window";
    }
    if (n == "dump-selection" || n == "dump-stats") return a.size() == 1 ? "" : "expects FILE.json";
    return "unknown command '" + n + "'";
}

}  // namespace

std::vector<ScriptCommand> ParseScript(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, std::nullopt, "cannot read the script");
    std::vector<ScriptCommand> out;
    std::string text;
    int line = 0;
    while (std::getline(in, text)) {
        ++line;
        if (const auto hash = text.find('#'); hash != std::string::npos) text.resize(hash);
        std::istringstream words(text);
        ScriptCommand c;
        c.line = line;
        if (!(words >> c.name)) continue;
        for (std::string w; words >> w;) c.args.push_back(w);
        if (const std::string reason = Check(c); !reason.empty()) {
            const bool unknown = reason.rfind("unknown command", 0) == 0;
            throw InputError(path + ":" + std::to_string(line), std::nullopt,
                             unknown ? reason : c.name + ": " + reason);
        }
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace sgf::ui
