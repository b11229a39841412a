#include <CLI/CLI.hpp>

#include "app/command.h"

#include <cstdlib>
#include <filesystem>
#include <map>

namespace sgf::app {
namespace {

CLI::Validator NumberCheck(bool allow_zero) {
    return CLI::Validator(
        [allow_zero](std::string& text) -> std::string {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            if (end == text.c_str() || *end != '\0') return "not a number: " + text;
            if (allow_zero ? value >= 0.0 : value > 0.0) return {};
            return std::string(allow_zero ? "must be 0 or more" : "must be greater than 0") +
                   ", not " + text;
        },
        allow_zero ? "NONNEGATIVE" : "POSITIVE");
}

}  // namespace

CLI::Validator PositiveCheck() { return NumberCheck(false); }
CLI::Validator NonNegativeCheck() { return NumberCheck(true); }

void FusionOptions::ApplyTo(graph::FusionParams* fusion) const {
    fusion->weight_by_size = weight == "size";
    fusion->weight_cap = cap;
}

CLI::Option* AddFusionOptions(CLI::App& command, FusionOptions& o) {
    command
        .add_option("--fusion-weight", o.weight,
                    "weight of one prediction in the fusion: count (1 each, the paper) or size "
                    "(the segment's surfels over 512)")
        ->check(CLI::IsMember({"count", "size"}));
    return command.add_option("--fusion-cap", o.cap, "fusion weight cap w_max")
        ->check(PositiveCheck());
}

CLI::Option* AddInstanceOption(CLI::App& command, graph::InstanceRule& rule) {
    return command
        .add_option_function<std::string>(
            "--instances",
            [&rule](const std::string& name) { graph::ParseInstanceRule(name, &rule); },
            "how same part edges join segments into instances: average (default; two "
            "groups join while the mean probability of the edges between them reaches "
            "the threshold) or components (union-find: every edge that reaches it joins "
            "its ends, the paper's rule)")
        ->check(CLI::IsMember({graph::InstanceRuleName(graph::InstanceRule::kAverageLinkage),
                               graph::InstanceRuleName(graph::InstanceRule::kComponents)}));
}

CLI::Option* AddCompletionOption(CLI::App& command, float& radius_m) {
    return command
        .add_option("--completion-radius", radius_m,
                    "label completion: a segment too small for the network takes the class and "
                    "instance most of its surfels find on a predicted segment within this many "
                    "metres (default 0.1; 0: off, such segments stay unknown)")
        ->check(CLI::Range(0.0, 1.0));
}

void AddSourceOptions(CLI::App& command, io::SourceOptions& o) {
    command.add_option("--stride", o.stride, "use every N-th frame")->check(PositiveCheck());
    command.add_option("--first", o.first, "first frame index used")->check(NonNegativeCheck());
    command.add_option("--last", o.last, "last frame index used, inclusive (-1: to the end)");
    command.add_option("--depth-min", o.depth_min_m, "depth below this is invalid, metres");
    command.add_option("--depth-max", o.depth_max_m,
                       "depth beyond this is invalid, metres (0: none)");
    command.add_flag("--skip-bad-frames", o.skip_bad_frames,
                     "warn about and skip unreadable frames instead of failing");
    command.add_flag("!--no-rotate-3rscan", o.rotate_3rscan,
                     "keep 3RScan frames in their raw sideways orientation");
    command
        .add_option("--gravity", o.gravity,
                    "auto: turn the world so that +z is up when its estimated up is more than "
                    "10 deg off (generated scenes are kept); estimate: always turn; keep: use "
                    "the poses as they are")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, io::GravityMode>{{"auto", io::GravityMode::kAuto},
                                                   {"estimate", io::GravityMode::kEstimate},
                                                   {"keep", io::GravityMode::kKeep}}));
    command.add_option("--tum-max-dt", o.tum_max_dt_s,
                       "TUM association tolerance between rgb, depth and pose, seconds");
}

CLI::Option* AddPipelineOptions(CLI::App& command, PipelineOptions& options,
                                const std::string& no_gnn_help) {
    CLI::Option* no_gnn = command.add_flag("--no-gnn", options.no_gnn, no_gnn_help);
    command
        .add_option("--working-level", options.working_level,
                    "pyramid level of the segmentation (default 2: 640x480 -> 160x120)")
        ->check(CLI::Range(0, 5));
    AddParamsOption(command, options);
    return no_gnn;
}

void AddParamsOption(CLI::App& command, PipelineOptions& options) {
    command.add_option("--params", options.params_file,
                       "pipeline parameters as JSON (keys as in graph.json's params, "
                       "docs/PIPELINE.md; missing keys keep their defaults)");
}

pipeline::PipelineParams MakePipelineParams(const PipelineOptions& options) {
    pipeline::PipelineParams params = options.params_file.empty()
                                          ? pipeline::PipelineParams{}
                                          : pipeline::LoadPipelineParams(options.params_file);
    if (options.working_level >= 0) params.recon.pyramid.working_level = options.working_level;
    return params;
}

namespace {
std::string& InvocationStorage() {
    static std::string line;
    return line;
}
}  // namespace

void SetInvocation(int argc, char** argv) {
    std::string& line = InvocationStorage();
    line.clear();
    for (int k = 0; k < argc; ++k) {
        if (k > 0) line += ' ';
        line += k == 0 ? std::string("sgfusion") : std::string(argv[k]);
    }
}

const std::string& Invocation() { return InvocationStorage(); }

gnn::Model LoadInferenceModel(const std::string& path) {
    gnn::Model model = gnn::Model::Load(path.empty() ? DefaultModelPath() : path);
    gnn::Model::SetThreads(1);
    return model;
}

std::string DefaultModelPath() {
    if (const char* env = std::getenv("SGF_MODEL"); env != nullptr && *env != '\0') return env;
    return std::string(SGF_ASSET_DIR) + "/models/sgfusion";
}

}  // namespace sgf::app
