// `sgfusion train --data DIR --out MODEL`: extracts labelled graphs from generated sequences
// (cached), trains the scene graph network and writes MODEL.pt, MODEL.json (metadata),
// MODEL.train.csv (loss and validation metrics per epoch) and MODEL.train.png (their plot).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/command.h"
#include "app/frame_progress.h"
#include "engine/core/error.h"
#include "engine/gnn/model.h"
#include "engine/gnn/trainer.h"
#include "engine/io/image_io.h"
#include "engine/io/plot.h"
#include "engine/pipeline/training_data.h"

namespace sgf::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct TrainArgs {
    std::string data;
    std::string val;
    std::string out;
    std::string config;
    std::string cache;
    std::string init;
    double val_share = 0.15;
    int epochs = -1;
    int max_steps = -1;
    long long seed = -1;
    std::string attention;
    std::string network;
    bool no_predicate_loss = false;
    PipelineOptions pipeline;
};

std::string ReadText(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, std::nullopt, "cannot open");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Split {
    std::vector<std::string> scenes;
    std::vector<graph::GraphSample> graphs;
    std::vector<std::uint64_t> seeds;
};

void Extract(const std::string& what, const std::vector<std::string>& scenes,
             const std::string& cache, const pipeline::PipelineParams& params, Split* split) {
    FrameProgress progress;
    int cached = 0;
    for (std::size_t k = 0; k < scenes.size(); ++k) {
        progress.ShowText(
            fmt::format("train: extracting {} graphs, scene {}/{}", what, k + 1, scenes.size()));
        bool hit = false;
        auto graphs = pipeline::LoadOrExtractTrainingGraphs(scenes[k], cache, params,
                                                            pipeline::ExtractParams{}, &hit);
        cached += hit;
        split->scenes.push_back(scenes[k]);
        split->seeds.push_back(pipeline::SceneSeed(scenes[k]));
        for (auto& g : graphs) split->graphs.push_back(std::move(g));
    }
    progress.Clear();
    std::cout << fmt::format("{}: {} scenes ({} from the cache), {} graphs\n", what, scenes.size(),
                             cached, split->graphs.size())
              << std::flush;
}

std::string Csv(const std::vector<gnn::EpochLog>& log) {
    std::string s = "epoch,steps,train_loss,val_loss,val_object_r1,val_predicate_r1,seconds\n";
    for (const auto& e : log) {
        s += fmt::format("{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.1f}\n", e.epoch, e.steps,
                         e.train_loss, e.val_loss, e.val_object_r1, e.val_predicate_r1, e.seconds);
    }
    return s;
}

ColorImage Plot(const std::vector<gnn::EpochLog>& log) {
    io::PlotSeries train{"train loss", {}, {}, {31, 119, 180}};
    io::PlotSeries val{"validation loss", {}, {}, {255, 127, 14}};
    io::PlotSeries obj{"val object R@1", {}, {}, {44, 160, 44}};
    io::PlotSeries pred{"val predicate R@1", {}, {}, {214, 39, 40}};
    for (const auto& e : log) {
        for (io::PlotSeries* s : {&train, &val, &obj, &pred}) s->x.push_back(e.epoch);
        train.y.push_back(e.train_loss);
        val.y.push_back(e.val_loss);
        obj.y.push_back(e.val_object_r1);
        pred.y.push_back(e.val_predicate_r1);
    }
    return io::LinePlot("sgfusion train", "epoch", "loss / recall", {train, val, obj, pred});
}

int RunTrain(const TrainArgs& args) {
    gnn::TrainConfig config;
    if (!args.config.empty()) {
        try {
            config = gnn::TrainConfigFromJson(ReadText(args.config));
        } catch (const std::exception& e) {
            throw InputError(args.config, std::nullopt, e.what());
        }
    }
    if (args.network == "paper") config.network = gnn::PaperConfig();
    if (args.network == "compact") config.network = gnn::CompactConfig();
    if (!args.attention.empty()) config.network.attention = gnn::ParseAttention(args.attention);
    if (args.epochs >= 0) config.epochs = args.epochs;
    if (args.max_steps >= 0) config.max_steps = args.max_steps;
    if (args.seed >= 0) config.seed = static_cast<std::uint64_t>(args.seed);
    if (args.no_predicate_loss) config.predicate_loss = false;
    const pipeline::PipelineParams params = MakePipelineParams(args.pipeline);

    const fs::path out(args.out);
    if (out.has_parent_path()) {
        std::error_code ec;
        fs::create_directories(out.parent_path(), ec);
        if (ec) throw OutputError(out.parent_path().string(), ec.message());
    }
    const std::string cache =
        args.cache.empty() ? (fs::path(args.data) / "graph-cache").string() : args.cache;
    std::vector<std::string> train_scenes, val_scenes;
    for (const std::string& s : pipeline::ListGeneratedScenes(args.data)) {
        const bool val =
            args.val.empty() && pipeline::InValidationSplit(pipeline::SceneSeed(s), args.val_share);
        (val ? val_scenes : train_scenes).push_back(s);
    }
    if (!args.val.empty()) val_scenes = pipeline::ListGeneratedScenes(args.val);
    if (train_scenes.empty()) throw InputError(args.data, std::nullopt, "no training scenes left");

    const auto start = std::chrono::steady_clock::now();
    Split train, val;
    Extract("train", train_scenes, cache, params, &train);
    Extract("validation", val_scenes,
            args.val.empty() ? cache : (fs::path(args.val) / "graph-cache").string(), params, &val);
    const gnn::LabelCounts counts = gnn::CountLabels(train.graphs);
    std::cout << fmt::format("training graphs: {} nodes, {} directed edges ({} labelled)\n",
                             counts.nodes, counts.edges, counts.labelled_edges);

    std::optional<gnn::Model> init;
    if (!args.init.empty()) {
        init.emplace(gnn::Model::Load(args.init));
        config.network = init->config();
    }
    std::optional<gnn::TrainResult> trained;
    {
        FrameProgress progress;
        double smooth = -1.0;
        trained.emplace(gnn::Train(
            train.graphs, val.graphs, config,
            [&](int step, int total, double loss) {
                smooth = smooth < 0 ? loss : 0.98 * smooth + 0.02 * loss;
                if (step % 10 == 0 || step == total) {
                    progress.ShowText(
                        fmt::format("train: step {}/{} loss {:.4f}", step, total, smooth));
                }
            },
            [&](const gnn::EpochLog& e) {
                progress.Clear();
                std::cout << fmt::format(
                                 "epoch {:3d}  steps {:6d}  train loss {:.4f}  val loss {:.4f}  "
                                 "object R@1 "
                                 "{:.3f}  predicate R@1 {:.3f}  {:.0f} s\n",
                                 e.epoch, e.steps, e.train_loss, e.val_loss, e.val_object_r1,
                                 e.val_predicate_r1, e.seconds)
                          << std::flush;
            },
            init ? &*init : nullptr));
    }
    gnn::TrainResult& result = *trained;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const gnn::EpochLog& best = result.log.at(static_cast<std::size_t>(result.best_epoch - 1));

    json seeds_train = train.seeds, seeds_val = val.seeds;
    const std::string id =
        fmt::format("sgf-{}-{}-s{}-{}", config.network.name,
                    gnn::AttentionName(config.network.attention), config.seed, best.steps);
    const json meta = {{"id", id},
                       {"training",
                        {{"command_line", Invocation()},
                         {"config", json::parse(gnn::TrainConfigToJson(config))},
                         {"pipeline", json::parse(pipeline::PipelineParamsToJson(params))},
                         {"data", args.data},
                         {"init", init ? json(init->id()) : json(nullptr)},
                         {"train_scenes", train.scenes.size()},
                         {"val_scenes", val.scenes.size()},
                         {"train_scene_seeds", seeds_train},
                         {"val_scene_seeds", seeds_val},
                         {"train_graphs", train.graphs.size()},
                         {"train_nodes", counts.nodes},
                         {"train_edges", counts.edges},
                         {"steps", result.step_loss.size()},
                         {"best_epoch", result.best_epoch},
                         {"seconds", seconds},
                         {"machine", "2-core Debian 12, LibTorch 1.13 CPU, 1 thread"}}},
                       {"validation",
                        {{"object_r1", best.val_object_r1},
                         {"predicate_r1", best.val_predicate_r1},
                         {"loss", best.val_loss}}}};
    result.model.Save(args.out, meta.dump());
    const auto [weights, metadata] = gnn::ModelFiles(args.out);
    const std::string stem = weights.substr(0, weights.size() - 3);
    io::WriteFileAtomic(stem + ".train.csv", Csv(result.log));
    io::WritePng(stem + ".train.png", Plot(result.log));
    std::cout << fmt::format(
        "wrote {} ({} parameters, {:.1f} MB) and {}: best epoch {} (object R@1 {:.3f}, predicate "
        "R@1 {:.3f}); {}.train.csv, {}.train.png; {:.0f} s\n",
        weights, result.model.ParameterCount(), static_cast<double>(fs::file_size(weights)) / 1e6,
        metadata, result.best_epoch, best.val_object_r1, best.val_predicate_r1, stem, stem,
        seconds);
    return 0;
}

}  // namespace

void RegisterTrainCommand(CLI::App& app, CommandRun& run) {
    auto args = std::make_shared<TrainArgs>();
    CLI::App* cmd = app.add_subcommand(
        "train", "Train the scene graph network on generated scenes (docs/NETWORK.md)");
    cmd->add_option("--data", args->data, "folder of generated scenes (sgfusion synth)")
        ->required();
    cmd->add_option("--out", args->out, "model path: writes OUT.pt, OUT.json, OUT.train.csv/png")
        ->required();
    cmd->add_option("--config", args->config, "training configuration JSON (TrainConfig keys)");
    cmd->add_option("--val", args->val,
                    "validation scenes (default: a seed-based share of --data)");
    cmd->add_option("--val-share", args->val_share, "share of --data scenes held out by seed")
        ->check(CLI::Range(0.0, 0.9));
    cmd->add_option("--cache", args->cache, "graph cache folder (default DATA/graph-cache)");
    cmd->add_option("--init", args->init,
                    "start from this model's weights (and network configuration)");
    cmd->add_option("--epochs", args->epochs, "epochs (one step per training graph each)");
    cmd->add_option("--max-steps", args->max_steps, "stop after this many steps");
    cmd->add_option("--seed", args->seed, "seed of initialisation and sampling");
    cmd->add_option("--attention", args->attention, "fat, none, sdpa or gat")
        ->check(CLI::IsMember({"fat", "none", "sdpa", "gat"}));
    cmd->add_option("--network", args->network, "compact (256-d, 4 heads) or paper")
        ->check(CLI::IsMember({"compact", "paper"}));
    cmd->add_flag("--no-predicate-loss", args->no_predicate_loss, "train the class head only");
    AddParamsOption(*cmd, args->pipeline);
    cmd->add_option("--working-level", args->pipeline.working_level,
                    "segmentation pyramid level used to extract the graphs")
        ->check(CLI::Range(0, 5));
    cmd->callback([args, &run] { run = [args] { return RunTrain(*args); }; });
}

}  // namespace sgf::app
