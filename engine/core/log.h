#pragma once
/// Logging to stderr with levels, and de-duplicated per-frame warnings.

#include <map>
#include <mutex>
#include <string>

namespace sgf {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kQuiet = 4 };

/// Messages below this level are dropped (default kInfo).
void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
/// Writes "sgfusion: LEVEL: message" to stderr when `level` passes the threshold.
void Log(LogLevel level, const std::string& message);
inline void LogInfo(const std::string& m) { Log(LogLevel::kInfo, m); }
inline void LogWarning(const std::string& m) { Log(LogLevel::kWarning, m); }
inline void LogError(const std::string& m) { Log(LogLevel::kError, m); }
inline void LogDebug(const std::string& m) { Log(LogLevel::kDebug, m); }

/// Counts repeated warnings by key: the first `print_first` of a key are printed, the rest
/// only counted and summarised by Summary(). Thread-safe.
class WarningCounter {
public:
    explicit WarningCounter(int print_first = 3) : print_first_(print_first) {}
    /// Records one warning of kind `key` with a human-readable `message`.
    void Warn(const std::string& key, const std::string& message);
    /// Total warnings of kind `key`.
    int Count(const std::string& key) const;
    /// Total warnings of all kinds.
    int Total() const;
    /// One line per key with its count, e.g. "bad frame: 12 times".
    std::string Summary() const;

private:
    int print_first_;
    mutable std::mutex mutex_;
    std::map<std::string, int> counts_;
};

}  // namespace sgf
