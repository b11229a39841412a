#pragma once
/// Subcommands of `sgfusion`: each registers itself on the CLI11 app and runs when selected.

#include <functional>
#include <stdexcept>
#include <string>

#include "engine/gnn/model.h"
#include "engine/graph/fusion.h"
#include "engine/graph/instances.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline_params.h"

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI

namespace sgf::app {

/// A command line that parses but cannot be served (e.g. a mode not available yet); main turns
/// it into a one-line error with exit status 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// What a subcommand's callback returns: the process exit status.
using CommandRun = std::function<int()>;

/// Pipeline options shared by the commands that run it (run, bench).
struct PipelineOptions {
    bool no_gnn = false;      ///< reconstruction and graph only
    int working_level = -1;   ///< segmentation pyramid level, -1: the ReconParams default
    std::string params_file;  ///< --params: PipelineParams JSON, empty: the defaults
};

/// Adds --no-gnn, --working-level and --params; returns the --no-gnn option (for excludes()).
CLI::Option* AddPipelineOptions(CLI::App& command, PipelineOptions& options,
                                const std::string& no_gnn_help);
/// Adds --params FILE alone (commands without --no-gnn).
void AddParamsOption(CLI::App& command, PipelineOptions& options);

/// The pipeline parameters the options ask for: the --params file (checked; InputError naming
/// it otherwise) or the defaults, then --working-level.
pipeline::PipelineParams MakePipelineParams(const PipelineOptions& options);

/// Checks for numeric options whose message states the rule ("--stride: must be greater than
/// 0, not 0"); CLI11's PositiveNumber and NonNegativeNumber print a range up to DBL_MAX.
CLI::Validator PositiveCheck();
CLI::Validator NonNegativeCheck();

/// How predictions are fused (run, eval): --fusion-weight count|size and --fusion-cap W.
struct FusionOptions {
    std::string weight = "count";
    float cap = graph::FusionParams{}.weight_cap;
    /// Sets `fusion`'s weighting and cap from the options.
    void ApplyTo(graph::FusionParams* fusion) const;
};

/// Adds --fusion-weight and --fusion-cap; returns the --fusion-cap option (for excludes()).
CLI::Option* AddFusionOptions(CLI::App& command, FusionOptions& options);

/// Adds --instances average|components (how `same part` edges join segments into instances).
CLI::Option* AddInstanceOption(CLI::App& command, graph::InstanceRule& rule);
/// --completion-radius M (label completion of segments the network did not see).
CLI::Option* AddCompletionOption(CLI::App& command, float& radius_m);

/// Adds the options every sequence-reading command shares (stride, range, depth limits).
void AddSourceOptions(CLI::App& command, io::SourceOptions& options);

void RegisterInfoCommand(CLI::App& app, CommandRun& run);
void RegisterSnapshotCommand(CLI::App& app, CommandRun& run);
void RegisterRunCommand(CLI::App& app, CommandRun& run);
void RegisterBenchCommand(CLI::App& app, CommandRun& run);
void RegisterSynthCommand(CLI::App& app, CommandRun& run);
void RegisterEvalCommand(CLI::App& app, CommandRun& run);
void RegisterTrainCommand(CLI::App& app, CommandRun& run);
void RegisterExportCommand(CLI::App& app, CommandRun& run);
void RegisterViewCommand(CLI::App& app, CommandRun& run);

/// Records the process's command line (main does, before parsing) for metadata files.
void SetInvocation(int argc, char** argv);
/// The recorded command line, arguments separated by spaces.
const std::string& Invocation();

/// The model at `path` (DefaultModelPath() when empty), with LibTorch pinned to one thread (the
/// other core reconstructs). Throws InputError naming the file on a missing or broken model.
gnn::Model LoadInferenceModel(const std::string& path);

/// The shipped model: `SGF_MODEL` when set, else assets/models/sgfusion (beside the source
/// tree the binary was built from, or `share/sgfusion/models` next to an installed binary).
std::string DefaultModelPath();

}  // namespace sgf::app
