#pragma once
// The umbibatch application: the engine plus this project's datasets, attacks, pipelines and commands.
#include "engine/cli.hpp"

namespace umbi::app {

// Pipelines, each a short declaration of stage nodes (see engine/pipeline.hpp).
engine::PipelineDecl distortion_pipeline();
engine::PipelineDecl features_pipeline();   // Fig 8.14
engine::PipelineDecl watermark_pipeline();  // Fig 8.15
engine::PipelineDecl watermark_cho_pipeline();  // the Cho et al. peer under the same attacks

// fig8_15-style tables of a watermark pipeline: <stem>.csv (payload recovered exactly) and <stem>_ber10.csv
// (BER <= watermark.ber_threshold), from the cells' `recovered` and `ber` columns.
void add_robustness_tables(engine::PipelineDecl& p, const std::string& stem);
engine::ParamSpec ber_threshold_param();
// The embedding-distortion and vertex-count cells shared by the watermark pipelines' rows (inputs load, attack).
void add_distortion_cells(std::map<std::string, std::string>& row, const engine::NodeInputs& in, double mrms, double hausdorff,
                          double max_displacement);

// Column label of an attack type in the robustness tables, with its unit.
std::string attack_label(const std::string& type);

// Every pipeline, the config schema and the geometry subcommands (attack, info, ...).
engine::Application make_application();

}  // namespace umbi::app
