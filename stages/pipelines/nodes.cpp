#include "pipelines/nodes.hpp"

#include "engine/runner.hpp"
#include "pipelines/attack_schema.hpp"

namespace umbi::app {

using engine::NodeContext;
using engine::NodeInputs;

engine::NodeDecl load_node() {
  return {.name = "load",
          .scope = engine::kDataset,
          .run = engine::typed([](const NodeContext& c, const NodeInputs&) {
            return load_dataset(std::any_cast<const DatasetSpec&>(c.dataset->spec), c.settings->data_roots);
          })};
}

engine::NodeDecl attack_node(const std::string& input, std::function<const Mesh&(const NodeInputs&)> mesh_of) {
  return {.name = "attack",
          .inputs = {input},
          .scope = engine::kAttack,
          .run = engine::typed([input, mesh_of](const NodeContext& c, const NodeInputs& in) {
            const Mesh& m = mesh_of ? mesh_of(in) : input == "load" ? in.get<Dataset>(input).mesh : in.get<Mesh>(input);
            return attacks::apply_attack(m, to_attack_options(*c.attack), c.attack_seed);
          })};
}

engine::NodeDecl distance_node() {
  return {.name = "distance",
          .inputs = {"load", "attack"},
          .scope = engine::kNone,
          .params = {"metrics."},
          .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
            return attacked_distance(in.get<Dataset>("load").mesh, in.get<attacks::AttackResult>("attack"), c.params);
          }),
          .cost = 2.0};
}

engine::ParamSpec metrics_samples_param() {
  engine::ParamSpec s;
  s.name = "metrics.samples";
  s.kind = engine::Kind::integer;
  s.fallback = 200000LL;
  s.min = 1000;
  s.doc = "minimum surface samples per side of the distance (METRO-style sampling; more = more converged)";
  return s;
}

metrics::DistanceResult attacked_distance(const Mesh& original, const attacks::AttackResult& a, const engine::ParamSet& p) {
  metrics::DistanceOptions o;
  o.min_samples = static_cast<std::size_t>(p.integer("metrics.samples"));
  if (a.transform) {
    Mesh back = a.mesh;
    for (auto& v : back.V) v = a.transform->inverse(v);
    return metrics::surface_distance(original, back, o);
  }
  return metrics::surface_distance(original, a.mesh, o);
}

}  // namespace umbi::app
