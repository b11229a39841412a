#pragma once
/// All parameters of the pipeline, nested by module, with a JSON round trip.

#include <string>

#include "engine/graph/graph_params.h"
#include "engine/recon/recon_params.h"

namespace sgf::pipeline {

/// Every parameter of Pipeline. Defaults are the documented ones (docs/PIPELINE.md).
struct PipelineParams {
    recon::ReconParams recon;  ///< reconstruction and segmentation (InSeg)
    graph::GraphParams graph;  ///< properties, neighbour graph, scheduler
};

/// JSON text of `params` ({"recon": {...}, "graph": {...}}), keys as the member names.
std::string PipelineParamsToJson(const PipelineParams& params, int indent = 2);
/// Parses JSON text written by PipelineParamsToJson; missing keys keep their defaults. Throws
/// InputError (file "params") on malformed JSON or values of the wrong type.
PipelineParams PipelineParamsFromJson(const std::string& text);

}  // namespace sgf::pipeline
