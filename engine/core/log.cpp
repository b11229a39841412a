#include "engine/core/log.h"

#include <atomic>
#include <cstdio>

namespace sgf {
namespace {

std::atomic<int> g_level{static_cast<int>(LogLevel::kInfo)};

const char* LevelName(LogLevel level) {
    switch (level) {
        case LogLevel::kDebug:
            return "debug";
        case LogLevel::kInfo:
            return "info";
        case LogLevel::kWarning:
            return "warning";
        case LogLevel::kError:
            return "error";
        case LogLevel::kQuiet:
            break;
    }
    return "";
}

}  // namespace

void SetLogLevel(LogLevel level) { g_level = static_cast<int>(level); }
LogLevel GetLogLevel() { return static_cast<LogLevel>(g_level.load()); }

void Log(LogLevel level, const std::string& message) {
    if (static_cast<int>(level) < g_level.load() || level == LogLevel::kQuiet) return;
    std::fprintf(stderr, "sgfusion: %s: %s\n", LevelName(level), message.c_str());
}

void WarningCounter::Warn(const std::string& key, const std::string& message) {
    int count = 0;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        count = ++counts_[key];
    }
    if (count <= print_first_) {
        LogWarning(message);
        if (count == print_first_) LogWarning("further '" + key + "' warnings are only counted");
    }
}

int WarningCounter::Count(const std::string& key) const {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = counts_.find(key);
    return it == counts_.end() ? 0 : it->second;
}

int WarningCounter::Total() const {
    std::lock_guard<std::mutex> lock(mutex_);
    int total = 0;
    for (const auto& [key, count] : counts_) total += count;
    return total;
}

std::string WarningCounter::Summary() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (const auto& [key, count] : counts_) {
        out += key + ": " + std::to_string(count) + (count == 1 ? " time\n" : " times\n");
    }
    return out;
}

}  // namespace sgf
