#pragma once
// The umbibatch application: the engine plus this project's datasets, attacks, pipelines and commands.
#include "engine/cli.hpp"

namespace umbi::app {

// Pipelines, each a short declaration of stage nodes (see engine/pipeline.hpp).
engine::PipelineDecl distortion_pipeline();
engine::PipelineDecl features_pipeline();  // Fig 8.14

// Column label of an attack type in the robustness tables, with its unit.
std::string attack_label(const std::string& type);

// Every pipeline, the config schema and the geometry subcommands (attack, info, ...).
engine::Application make_application();

}  // namespace umbi::app
