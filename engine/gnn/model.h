#pragma once
/// The scene graph network as the rest of the engine sees it (no LibTorch in this header): a
/// model is created from a configuration or loaded from a model file with its metadata, and
/// predicts class and predicate probabilities for a GraphSample.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/gnn/gnn_config.h"
#include "engine/graph/graph_sample.h"

namespace sgf::gnn {

/// Probabilities for every node and directed edge of one GraphSample.
struct Prediction {
    std::size_t nodes = 0;
    std::size_t edges = 0;
    std::vector<float> class_probs;      ///< nodes x kNumClasses, rows sum to 1
    std::vector<float> predicate_probs;  ///< edges x kNumPredicates, independent sigmoids
    const float* ClassRow(std::size_t i) const;
    const float* PredicateRow(std::size_t k) const;
    int ArgmaxClass(std::size_t i) const;
};

/// A network with its weights.
class Model {
public:
    /// A freshly initialised network (deterministic in `seed`).
    static Model Create(const NetworkConfig& config, std::uint64_t seed);
    /// Loads `path` (the weights file `X.pt` or its metadata `X.json`; both must exist). Checks
    /// the metadata's format, label sets, weights size and checksum, and that the weights fit
    /// the architecture; throws InputError naming the file and the reason otherwise.
    static Model Load(const std::string& path);

    Model(Model&&) noexcept;
    Model& operator=(Model&&) noexcept;
    ~Model();

    /// Writes `X.pt` and `X.json` (the given metadata object plus format, labels, network and
    /// weights fields) atomically; `path` is either name. Throws OutputError.
    void Save(const std::string& path, const std::string& metadata_json) const;

    /// Inference on one graph (no gradients, dropout off). Nodes with more stored points than
    /// the configured number use the first `points`; with fewer, points repeat.
    Prediction Predict(const graph::GraphSample& sample) const;

    const NetworkConfig& config() const;
    /// The id recorded in the metadata (empty for a created model).
    const std::string& id() const;
    /// The metadata JSON the model was loaded with ("{}" for a created model).
    const std::string& metadata() const;
    std::int64_t ParameterCount() const;

    /// LibTorch intra-op threads for this process (and OpenBLAS, when it is the BLAS).
    static void SetThreads(int threads);

    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    explicit Model(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

/// `X.pt` and `X.json` for a model path given as either (or without extension).
std::pair<std::string, std::string> ModelFiles(const std::string& path);

}  // namespace sgf::gnn
