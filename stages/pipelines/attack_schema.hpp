#pragma once
// The attack types as the engine's config intake sees them: keys, types, ranges and sweep axis per type.
#include "attacks/attacks.hpp"
#include "engine/experiment.hpp"

#include <vector>

namespace umbi::app {

// One schema per attack type; the sweep axis is `strength` (noise, decimation, cropping: %),
// `iterations` (smoothing, subdivision) or `bits` (quantization); rst, reorder and none have none.
const std::vector<engine::AttackSchema>& attack_schemas();
// The stage's options for one expanded attack of the grid.
attacks::AttackOptions to_attack_options(const engine::AttackInstance& a);

}  // namespace umbi::app
