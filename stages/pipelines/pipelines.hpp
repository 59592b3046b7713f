#pragma once
// The umbibatch application: the engine plus this project's datasets, attacks, pipelines and commands.
#include "engine/cli.hpp"

namespace umbi::app {

// Pipelines, each a short declaration of stage nodes (see engine/pipeline.hpp).
engine::PipelineDecl distortion_pipeline();

// Every pipeline, the config schema and the geometry subcommands (attack, info, ...).
engine::Application make_application();

}  // namespace umbi::app
