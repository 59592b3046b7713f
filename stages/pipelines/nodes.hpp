#pragma once
// Stage nodes shared by several pipelines (load a dataset, attack it, measure a distance), so that a
// pipeline declaration lists them rather than repeating them.
#include "attacks/attacks.hpp"
#include "engine/pipeline.hpp"
#include "metrics/metrics.hpp"
#include "pipelines/datasets.hpp"

#include <functional>
#include <string>

namespace umbi::app {

// "load": the dataset's mesh (file or synthetic), once per dataset.
engine::NodeDecl load_node();
// "attack": the cell's attack applied to the Mesh held by `input`: a Dataset ("load"), a Mesh, or whatever
// `mesh_of` extracts from the input's artefact (e.g. the watermarked mesh of an embedding).
engine::NodeDecl attack_node(const std::string& input, std::function<const Mesh&(const engine::NodeInputs&)> mesh_of = {});
// "distance": attacked_distance between "load" and "attack" (declares metrics.*).
engine::NodeDecl distance_node();
// Parameter `metrics.samples`: minimum number of surface samples per side of the distance.
engine::ParamSpec metrics_samples_param();
// Distance between the original and an attacked mesh, measured in the original's frame: an RST attack is
// undone first (it is a change of frame, not a distortion), so distortion means shape change only.
metrics::DistanceResult attacked_distance(const Mesh& original, const attacks::AttackResult& attacked, const engine::ParamSet& p);

}  // namespace umbi::app
