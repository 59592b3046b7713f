#include "experiment.hpp"
#include "hash.hpp"

#include <cstdio>
#include <set>
#include <stdexcept>

namespace engine {

namespace {
using engine::hash_string;
constexpr auto fnv = [](const std::string& s) { return hash_string(s); };
constexpr auto mix = mix_seed;

// Looks a dotted name up in a nested map, accepting both `a: {b: 1}` and `a.b: 1`.
ConfigNode lookup(const ConfigNode& root, const std::string& dotted) {
  if (!root.valid()) return root;
  if (root.has(dotted)) return root[dotted];
  const auto dot = dotted.find('.');
  if (dot == std::string::npos) return ConfigNode();
  const std::string head = dotted.substr(0, dot);
  if (!root.has(head)) return ConfigNode();
  auto child = root[head];
  if (!child.is_map()) return ConfigNode();
  return lookup(child, dotted.substr(dot + 1));
}
}  // namespace

std::string hex64(std::uint64_t x) {
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(x));
  return b;
}

std::string AttackInstance::identity() const { return type + (params.values().empty() ? "" : "|" + params.identity()); }

Experiment load_experiment_file(const std::string& path, const Schema& schema, const std::vector<std::string>& overrides) {
  return load_experiment(ConfigNode::load_file(path), schema, overrides);
}

Experiment load_experiment(const ConfigNode& root, const Schema& schema, const std::vector<std::string>& overrides) {
  if (!root.is_map()) root.fail("the config must be a map with keys name, seed, output, datasets, attacks, pipeline, parameters");
  Experiment x;
  x.file = root.where().substr(0, root.where().find(':'));
  x.name = root.required("name").as_string();
  x.seed = static_cast<std::uint64_t>(root.get<long long>("seed", 1));
  x.output = root.get<std::string>("output", "results/" + x.name);
  {
    auto p = root.required("pipeline");
    x.pipeline = p.as_string();
    bool known = false;
    for (const auto& n : schema.pipeline_names) known |= n == x.pipeline;
    if (!known) {
      std::string m = "unknown pipeline '" + x.pipeline + "'; known:";
      for (const auto& n : schema.pipeline_names) m += " " + n;
      p.fail(m);
    }
  }

  // Datasets: names unique; the application reads the rest of each entry.
  std::set<std::string> names;
  for (const auto& e : root.required("datasets").elements()) {
    if (!e.is_map()) e.fail("a dataset is a map like {name: bunny, path: bunny00.off}");
    const std::string name = e.required("name").as_string();
    if (!names.insert(name).second) e["name"].fail("duplicate dataset name '" + name + "'");
    DatasetEntry d = schema.dataset_intake(e, name);
    d.name = name;
    d.where = e.where();
    x.datasets.push_back(std::move(d));
  }
  if (x.datasets.empty()) root["datasets"].fail("no datasets");

  // Attacks: each entry expands along its (single) sweep axis.
  for (const auto& e : root.required("attacks").elements()) {
    if (!e.is_map()) e.fail("an attack is a map like {type: noise, strength: [0.1, 0.2]}");
    auto tnode = e.required("type");
    const std::string type = tnode.as_string();
    const AttackSchema* as = nullptr;
    for (const auto& a : schema.attacks)
      if (a.type == type) as = &a;
    if (!as) {
      std::string m = "unknown attack type '" + type + "'; known:";
      for (const auto& a : schema.attacks) m += " " + a.type;
      tnode.fail(m);
    }
    ParamSet fixed;
    std::vector<Value> sweep{Value{std::string()}};
    for (const auto& spec : as->params) {
      auto n = e[spec.name];
      if (!n.valid()) {
        if (spec.name == as->sweep_key) e.fail("attack '" + type + "' needs '" + spec.name + "' (its sweep axis)");
        fixed.set(spec.name, spec.fallback);
        continue;
      }
      if (spec.name == as->sweep_key) {
        sweep = read_sweep(n, spec);
      } else {
        if (n.is_list() && spec.kind != Kind::number_list)
          n.fail("only '" + as->sweep_key + "' can be swept in a '" + type + "' attack; use several attack entries");
        fixed.set(spec.name, read_value(n, spec));
      }
    }
    e.report_unused();
    for (const auto& v : sweep) {
      AttackInstance a;
      a.type = type;
      a.params = fixed;
      if (!as->sweep_key.empty()) {
        a.param = as->sweep_key;
        a.strength = format_value(v);
        a.params.set(as->sweep_key, v);
      }
      if (schema.validate_attack) {
        try {
          schema.validate_attack(a);
        } catch (const std::invalid_argument& err) {
          e.fail(err.what());
        }
      }
      x.attacks.push_back(std::move(a));
    }
  }
  if (x.attacks.empty()) root["attacks"].fail("no attacks (use {type: none} for the unattacked baseline)");

  // Parameters declared by the pipeline; lists / ranges are sweep axes.
  const auto* specs = schema.pipeline_parameters(x.pipeline);
  x.parameter_specs = specs ? *specs : std::vector<ParamSpec>{};
  auto pnode = root["parameters"];
  if (pnode.valid() && !pnode.is_map()) pnode.fail("parameters must be a map");
  std::vector<std::pair<std::string, std::vector<Value>>> axes;
  for (const auto& spec : x.parameter_specs) {
    std::vector<Value> vals{spec.fallback};
    auto n = lookup(pnode, spec.name);
    if (n.valid()) vals = read_sweep(n, spec);
    for (const auto& o : overrides) {
      const auto eq = o.find('=');
      if (eq == std::string::npos) throw ConfigError("--set", o, "expected name=value");
      if (o.substr(0, eq) == spec.name) {
        try {
          vals = {parse_value(o.substr(eq + 1), spec)};
        } catch (const ConfigError& err) {
          throw ConfigError("--set", o, err.what());
        }
      }
    }
    if (vals.size() > 1) x.swept_parameters.push_back(spec.name);
    axes.emplace_back(spec.name, std::move(vals));
  }
  for (const auto& o : overrides) {
    const std::string name = o.substr(0, o.find('='));
    bool known = false;
    for (const auto& spec : x.parameter_specs) known |= spec.name == name;
    if (!known) throw ConfigError("--set", name, "unknown parameter for pipeline '" + x.pipeline + "'");
  }
  if (pnode.valid()) pnode.report_unused();
  root.report_unused();

  // Expansion: datasets (outer) × attacks × parameter combinations (last axis fastest). Deterministic.
  std::vector<ParamSet> combos{ParamSet{}};
  for (const auto& [name, vals] : axes) {
    std::vector<ParamSet> next;
    for (const auto& ps : combos)
      for (const auto& v : vals) {
        ParamSet q = ps;
        q.set(name, v);
        next.push_back(std::move(q));
      }
    combos = std::move(next);
  }
  for (std::size_t d = 0; d < x.datasets.size(); ++d)
    for (std::size_t a = 0; a < x.attacks.size(); ++a)
      for (const auto& ps : combos) {
        Cell c;
        c.index = x.cells.size();
        c.dataset = d;
        c.attack = a;
        c.parameters = ps;
        c.identity = "dataset=" + x.datasets[d].identity + "|attack=" + x.attacks[a].identity() + "|params=" + ps.identity() +
                     "|seed=" + std::to_string(x.seed) + "|pipeline=" + x.pipeline;
        c.id = hex64(fnv(c.identity));
        // The attack seed depends on who the cell is, never on when it runs (STYLE habit 4). Swept stage
        // parameters are left out on purpose: every parameter value then meets the same attack realisation,
        // so differences between them are the parameter's, not the noise draw's.
        c.seed = mix(mix(x.seed, fnv(x.datasets[d].name)), fnv(x.attacks[a].identity()));
        x.cells.push_back(std::move(c));
      }
  return x;
}

}  // namespace engine
