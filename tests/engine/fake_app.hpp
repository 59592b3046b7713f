#pragma once
// A geometry-free application for engine tests: datasets are numbers, attacks add to them, nodes count runs.
#include "engine/pipeline.hpp"
#include "engine/runner.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

namespace fake {

inline std::atomic<int> load_runs{0}, attack_runs{0}, score_runs{0};
inline void reset_counters() { load_runs = attack_runs = score_runs = 0; }

struct Spec {
  double value;
  bool broken;
};

inline engine::Schema schema(const engine::PipelineDecl& p) {
  engine::Schema s;
  s.dataset_intake = [](const engine::ConfigNode& e, const std::string& name) {
    engine::DatasetEntry d;
    Spec sp{e.required("value").as_double(), e.get<bool>("broken", false)};
    d.identity = "value:" + engine::format_number(sp.value) + (sp.broken ? ":broken" : "");
    d.spec = sp;
    e.report_unused();
    return d;
  };
  engine::ParamSpec amount{"amount", engine::Kind::number, 1.0, "added", 0.0, 100.0, {}};
  engine::ParamSpec mode{"mode", engine::Kind::string, std::string("plain"), "", {}, {}, {"plain", "fancy"}};
  s.attacks = {{"none", "", {}, ""}, {"add", "amount", {amount, mode}, ""}};
  s.pipeline_names = {p.name};
  auto params = std::make_shared<std::vector<engine::ParamSpec>>(p.parameters);
  s.pipeline_parameters = [params](const std::string&) { return params.get(); };
  return s;
}

inline engine::PipelineDecl pipeline(int sleep_ms = 0) {
  using engine::NodeContext;
  using engine::NodeInputs;
  engine::PipelineDecl p;
  p.name = "fake";
  p.parameters = {{"score.scale", engine::Kind::number, 1.0, "multiplier", 0.0, {}, {}},
                  {"reps", engine::Kind::integer, 3LL, "replicas of the per-scale node", 1.0, 10.0, {}}};
  p.nodes = {
      {.name = "load",
       .scope = engine::kDataset,
       .run = engine::typed([](const NodeContext& c, const NodeInputs&) {
         ++load_runs;
         const auto& sp = std::any_cast<const Spec&>(c.dataset->spec);
         if (sp.broken) throw std::runtime_error("dataset is broken on purpose");
         return sp.value;
       })},
      {.name = "scale",
       .inputs = {"load"},
       .scope = engine::kNone,
       .params = {"reps"},
       .replicas = [](const engine::ParamSet& ps) { return static_cast<int>(ps.integer("reps")); },
       .run = engine::typed([](const NodeContext& c, const NodeInputs& in) { return in.get<double>("load") * (c.replica + 1); })},
      {.name = "attack",
       .inputs = {"load"},
       .scope = engine::kAttack,
       .run = engine::typed([sleep_ms](const NodeContext& c, const NodeInputs& in) {
         ++attack_runs;
         if (sleep_ms) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
         const double amount = c.attack->param.empty() ? 0.0 : c.attack->params.number("amount");
         // a seed-dependent value, to check that seeds come from identity
         return in.get<double>("load") + amount + static_cast<double>(c.attack_seed % 1000) * 1e-6;
       })},
      {.name = "score",
       .inputs = {"attack", "scale"},
       .scope = engine::kNone,
       .params = {"score."},
       .run = engine::typed([](const NodeContext& c, const NodeInputs& in) {
         ++score_runs;
         double s = 0;
         for (const double* v : in.all<double>("scale")) s += *v;
         return c.params.number("score.scale") * in.get<double>("attack") + s;
       })}};
  p.result_inputs = {"score"};
  p.columns = {"score"};
  p.row = [](const NodeContext&, const NodeInputs& in) {
    return std::map<std::string, std::string>{{"score", engine::format_number(in.get<double>("score"))}};
  };
  return p;
}

}  // namespace fake
