#pragma once
/// Subcommands of `sgfusion`: each registers itself on the CLI11 app and runs when selected.

#include <functional>
#include <string>

#include "engine/io/frame_source.h"

namespace CLI {
class App;
}

namespace sgf::app {

/// What a subcommand's callback returns: the process exit status.
using CommandRun = std::function<int()>;

/// Adds the options every sequence-reading command shares (stride, range, depth limits).
void AddSourceOptions(CLI::App& command, io::SourceOptions& options);

void RegisterInfoCommand(CLI::App& app, CommandRun& run);
void RegisterSnapshotCommand(CLI::App& app, CommandRun& run);

}  // namespace sgf::app
