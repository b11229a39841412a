#include "engine/gnn/model.h"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/gnn/network.h"
#include "engine/io/image_io.h"
#include "engine/io/label_set.h"

namespace sgf::gnn {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "sgfusion-model";
constexpr int kFormatVersion = 1;

std::uint64_t Fnv1a(const std::vector<std::uint8_t>& bytes) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::uint8_t b : bytes) h = (h ^ b) * 0x100000001b3ull;
    return h;
}

std::string Hex(std::uint64_t v) {
    std::ostringstream s;
    s << std::hex << v;
    return s.str();
}

std::vector<std::uint8_t> ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, std::nullopt, "cannot open model file");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json LabelsJson() {
    json classes = json::array(), predicates = json::array();
    for (auto n : io::kClassNames) classes.push_back(std::string(n));
    for (auto n : io::kPredicateNames) predicates.push_back(std::string(n));
    return {{"classes", classes}, {"predicates", predicates}};
}

/// Drops LibTorch's warnings (e.g. "scatter_reduce() is in beta"): they are not actionable for
/// users and would break the one-line-per-problem output of the command line.
class QuietWarnings : public c10::WarningHandler {
public:
    void process(const c10::SourceLocation&, const std::string&, bool) override {}
};

void SilenceTorchWarnings() {
    static QuietWarnings handler;
    c10::Warning::set_warning_handler(&handler);
}

}  // namespace

const float* Prediction::ClassRow(std::size_t i) const {
    return class_probs.data() + i * io::kNumClasses;
}
const float* Prediction::PredicateRow(std::size_t k) const {
    return predicate_probs.data() + k * io::kNumPredicates;
}
int Prediction::ArgmaxClass(std::size_t i) const {
    const float* row = ClassRow(i);
    return static_cast<int>(std::max_element(row, row + io::kNumClasses) - row);
}

std::pair<std::string, std::string> ModelFiles(const std::string& path) {
    fs::path p(path);
    if (p.extension() == ".pt" || p.extension() == ".json") p.replace_extension();
    return {p.string() + ".pt", p.string() + ".json"};
}

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model Model::Create(const NetworkConfig& config, std::uint64_t seed) {
    SilenceTorchWarnings();
    torch::manual_seed(seed);
    auto impl = std::make_unique<Impl>();
    impl->config = config;
    impl->net = SceneGraphNet(config);
    return Model(std::move(impl));
}

Model Model::Load(const std::string& path) {
    SilenceTorchWarnings();
    const auto [weights_path, meta_path] = ModelFiles(path);
    const std::vector<std::uint8_t> meta_bytes = ReadAll(meta_path);
    json meta;
    try {
        meta = json::parse(meta_bytes.begin(), meta_bytes.end());
    } catch (const json::exception&) {
        throw InputError(meta_path, std::nullopt, "model metadata is not valid JSON (truncated?)");
    }
    if (!meta.is_object() || meta.value("format", "") != kFormat) {
        throw InputError(meta_path, std::nullopt, "not a SceneGraphFusion model metadata file");
    }
    if (meta.value("format_version", 0) != kFormatVersion) {
        throw InputError(meta_path, std::nullopt,
                         "model format version " + std::to_string(meta.value("format_version", 0)) +
                             ", this build reads " + std::to_string(kFormatVersion));
    }
    if (!meta.contains("labels") || meta.at("labels") != LabelsJson()) {
        throw InputError(meta_path, std::nullopt,
                         "label sets differ from this build's 20 classes and 8 predicates");
    }
    auto impl = std::make_unique<Impl>();
    try {
        impl->config = NetworkConfigFromJson(meta.at("network").dump());
    } catch (const std::exception& e) {
        throw InputError(meta_path, std::nullopt, std::string("bad network section: ") + e.what());
    }
    const std::vector<std::uint8_t> weights = ReadAll(weights_path);
    const json& w = meta.value("weights", json::object());
    if (w.value("bytes", std::int64_t{-1}) != static_cast<std::int64_t>(weights.size())) {
        throw InputError(weights_path, std::nullopt,
                         "weights file has " + std::to_string(weights.size()) +
                             " bytes, metadata says " + std::to_string(w.value("bytes", -1)) +
                             " (truncated or replaced)");
    }
    if (w.value("fnv1a64", "") != Hex(Fnv1a(weights))) {
        throw InputError(weights_path, std::nullopt, "weights checksum mismatch (corrupt file)");
    }
    impl->net = SceneGraphNet(impl->config);
    try {
        std::istringstream in(std::string(weights.begin(), weights.end()));
        torch::serialize::InputArchive archive;
        archive.load_from(in);
        impl->net->load(archive);
        // Loading replaces tensors whatever their shape: compare with the architecture.
        const SceneGraphNet expected(impl->config);
        const auto want = expected->named_parameters();
        const auto got = impl->net->named_parameters();
        if (want.size() != got.size()) {
            throw InputError(weights_path, std::nullopt,
                             "weights do not fit the architecture in the metadata: " +
                                 std::to_string(got.size()) + " tensors, expected " +
                                 std::to_string(want.size()));
        }
        for (const auto& item : want) {
            const torch::Tensor* t = got.find(item.key());
            if (t == nullptr || t->sizes() != item.value().sizes()) {
                throw InputError(weights_path, std::nullopt,
                                 "weights do not fit the architecture in the metadata: tensor " +
                                     item.key() + " has another shape");
            }
        }
    } catch (const c10::Error& e) {
        std::string what = e.what_without_backtrace();
        what = what.substr(0, what.find('\n'));
        throw InputError(weights_path, std::nullopt,
                         "weights do not fit the architecture in the metadata: " + what);
    }
    impl->net->eval();
    impl->id = meta.value("id", "");
    impl->metadata = meta.dump();
    return Model(std::move(impl));
}

void Model::Save(const std::string& path, const std::string& metadata_json) const {
    const auto [weights_path, meta_path] = ModelFiles(path);
    std::ostringstream out;
    {
        torch::serialize::OutputArchive archive;
        impl_->net->save(archive);
        archive.save_to(out);
    }
    const std::string s = out.str();
    const std::vector<std::uint8_t> weights(s.begin(), s.end());
    json meta = metadata_json.empty() ? json::object() : json::parse(metadata_json);
    meta["format"] = kFormat;
    meta["format_version"] = kFormatVersion;
    meta["labels"] = LabelsJson();
    meta["network"] = json::parse(NetworkConfigToJson(impl_->config));
    meta["parameters"] = ParameterCount();
    meta["weights"] = {{"file", fs::path(weights_path).filename().string()},
                       {"bytes", weights.size()},
                       {"fnv1a64", Hex(Fnv1a(weights))}};
    io::WriteFileAtomic(weights_path, weights);
    io::WriteFileAtomic(meta_path, meta.dump(2) + "\n");
}

Prediction Model::Predict(const graph::GraphSample& sample) const {
    Prediction p;
    p.nodes = sample.nodes();
    p.edges = sample.edges();
    if (p.nodes == 0) return p;
    torch::NoGradGuard no_grad;
    impl_->net->eval();
    const GraphTensors g = ToTensors(sample, impl_->config);
    const NetworkOutput out = impl_->net->forward(g);
    const torch::Tensor cls = out.class_log_probs.exp().contiguous();
    const torch::Tensor pred = torch::sigmoid(out.predicate_logits).contiguous();
    p.class_probs.assign(cls.data_ptr<float>(), cls.data_ptr<float>() + cls.numel());
    p.predicate_probs.assign(pred.data_ptr<float>(), pred.data_ptr<float>() + pred.numel());
    return p;
}

const NetworkConfig& Model::config() const { return impl_->config; }
const std::string& Model::id() const { return impl_->id; }
const std::string& Model::metadata() const { return impl_->metadata; }

std::int64_t Model::ParameterCount() const {
    std::int64_t n = 0;
    for (const torch::Tensor& t : impl_->net->parameters()) n += t.numel();
    return n;
}

void Model::SetThreads(int threads) {
    torch::set_num_threads(std::max(1, threads));
    using SetFn = void (*)(int);
    if (auto* fn = reinterpret_cast<SetFn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
        fn(std::max(1, threads));
    }
}

}  // namespace sgf::gnn
