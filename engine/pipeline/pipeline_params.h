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
/// InputError (file `source`) on malformed JSON, an unknown key, a value of the wrong type or
/// one outside its documented range (ValidatePipelineParams).
PipelineParams PipelineParamsFromJson(const std::string& text,
                                      const std::string& source = "params");
/// Reads a parameter file (`sgfusion ... --params FILE`): PipelineParamsFromJson of its text,
/// errors naming `path`.
PipelineParams LoadPipelineParams(const std::string& path);
/// Throws InputError (file `source`) naming the first parameter outside its range, e.g.
/// "recon.segmentation.min_region_px must be at least 1, not 0".
void ValidatePipelineParams(const PipelineParams& params, const std::string& source);

}  // namespace sgf::pipeline
