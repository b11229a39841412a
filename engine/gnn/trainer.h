#pragma once
/// Training of the scene graph network on extracted, labelled graphs (no LibTorch in this
/// header). Per step: a subgraph of random seed segments and their k-hop neighbours, a random
/// share of its edges, points resampled; loss = w x class-weighted NLL + weighted BCE; AdamW
/// with amsgrad, learning rate divided by ln(edges). Deterministic for a seed on one thread.

#include <array>
#include <functional>
#include <vector>

#include "engine/gnn/gnn_config.h"
#include "engine/gnn/model.h"
#include "engine/graph/graph_sample.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {

/// Metrics of one epoch (validation on whole graphs).
struct EpochLog {
    int epoch = 0;
    int steps = 0;            ///< steps so far
    double train_loss = 0.0;  ///< mean over the epoch's steps
    double val_loss = 0.0;
    double val_object_r1 = 0.0;     ///< labelled nodes whose top class is right
    double val_predicate_r1 = 0.0;  ///< ground-truth (edge, predicate) pairs ranked first
    double seconds = 0.0;           ///< wall clock since training began
};

/// Label frequencies of a set of graphs (class weights and predicate weights come from them).
struct LabelCounts {
    std::array<std::int64_t, io::kNumClasses> classes{};
    std::array<std::int64_t, io::kNumPredicates> predicates{};
    std::int64_t labelled_edges = 0;  ///< edges with both ends matched
    std::int64_t nodes = 0;
    std::int64_t edges = 0;
};
LabelCounts CountLabels(const std::vector<graph::GraphSample>& graphs);

/// Called after every step with (step, total steps, that step's loss).
using TrainProgress = std::function<void(int, int, double)>;
/// Called after every epoch.
using EpochCallback = std::function<void(const EpochLog&)>;

struct TrainResult {
    Model model;  ///< the weights of the best validation epoch
    std::vector<EpochLog> log;
    std::vector<double> step_loss;  ///< every step's loss
    int best_epoch = 0;
};

/// Trains on `train` (labelled graphs) and picks the epoch with the best validation object plus
/// predicate R@1 on `val` (the last epoch when `val` is empty). With `init`, training starts from
/// its weights (its network configuration is used). Throws std::invalid_argument when `train`
/// has no labelled node.
TrainResult Train(const std::vector<graph::GraphSample>& train,
                  const std::vector<graph::GraphSample>& val, const TrainConfig& config,
                  const TrainProgress& progress = {}, const EpochCallback& on_epoch = {},
                  const Model* init = nullptr);

/// Validation metrics of `model` on whole graphs: fills val_loss, val_object_r1 and
/// val_predicate_r1 of the returned log.
EpochLog Validate(const Model& model, const std::vector<graph::GraphSample>& graphs,
                  const TrainConfig& config, const LabelCounts& train_counts);

}  // namespace sgf::gnn
