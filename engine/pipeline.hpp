#pragma once
// A pipeline is a short declaration of stage nodes and their artefacts; the engine turns it, for every cell,
// into nodes of one TBB flow graph. Two cells that need the same artefact (same node, same inputs, same
// declared parameters) share one node, so e.g. a mesh is loaded once and the curvature of the original is
// computed once per dataset whatever the attacks and the swept watermark strengths.
#include "experiment.hpp"

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

namespace engine {

struct RunSettings;

// What a node may look at. Only what it declared is filled in: `attack` is null unless the node declared
// scope attack, `params` holds only its declared parameters, so sharing can never be silently wrong.
struct NodeContext {
  const Experiment* experiment = nullptr;
  const RunSettings* settings = nullptr;
  const DatasetEntry* dataset = nullptr;  // null unless scope includes the dataset
  const AttackInstance* attack = nullptr;  // null unless scope includes the attack
  std::uint64_t attack_seed = 0;           // the cell's attack seed (0 unless scope includes the attack)
  std::uint64_t node_seed = 0;             // hash(global seed, artefact key): for a node's own randomness
  ParamSet params;                         // the declared parameters only
  int replica = 0;                         // which copy of a replicated node (e.g. which scale)
  std::string key;                         // artefact identity
};

// The artefacts a node receives, by input node name.
class NodeInputs {
 public:
  template <class T>
  const T& get(const std::string& node) const {
    const auto& v = all_of(node);
    if (v.size() != 1) throw std::logic_error("input '" + node + "' is replicated; use all<T>()");
    return cast<T>(node, v.front());
  }
  template <class T>
  std::vector<const T*> all(const std::string& node) const {
    std::vector<const T*> out;
    for (const auto& a : all_of(node)) out.push_back(&cast<T>(node, a));
    return out;
  }
  std::map<std::string, std::vector<std::shared_ptr<const std::any>>> slots;

 private:
  const std::vector<std::shared_ptr<const std::any>>& all_of(const std::string& node) const {
    auto it = slots.find(node);
    if (it == slots.end()) throw std::logic_error("node has no input '" + node + "'");
    return it->second;
  }
  template <class T>
  static const T& cast(const std::string& node, const std::shared_ptr<const std::any>& a) {
    const T* p = std::any_cast<T>(a.get());
    if (!p) throw std::logic_error("input '" + node + "' holds " + std::string(a->type().name()) + ", not the requested type");
    return *p;
  }
};

enum Scope : unsigned { kNone = 0, kDataset = 1, kAttack = 2 };

struct NodeDecl {
  std::string name;
  std::vector<std::string> inputs;   // earlier nodes of the pipeline
  unsigned scope = kDataset;         // which cell coordinates the node itself reads
  std::vector<std::string> params;   // parameter names it reads ("prefix." matches a group)
  // Number of copies of this node per distinct key (e.g. one per curvature scale); null = 1.
  std::function<int(const ParamSet& params)> replicas;
  std::function<std::any(const NodeContext&, const NodeInputs&)> run;
  // Relative cost weight of one run, for progress/shard balancing (arbitrary units).
  double cost = 1.0;
};

// A finished cell, as the results writer and table builders see it.
struct CellRecord {
  const Cell* cell = nullptr;
  std::string status;                       // ok | failed
  std::string error;
  std::map<std::string, std::string> values;  // pipeline columns
  double seconds = 0;
};

struct PipelineDecl {
  std::string name;
  std::string doc;
  std::vector<ParamSpec> parameters;
  std::vector<NodeDecl> nodes;       // topologically ordered
  std::vector<std::string> result_inputs;  // nodes the cell's row is built from
  std::vector<std::string> columns;  // pipeline-specific CSV columns, in order
  // Builds the row's values from the cell's final artefacts (one string per column).
  std::function<std::map<std::string, std::string>(const NodeContext&, const NodeInputs&)> row;
  // Writes summary tables from all records (sorted by cell index) into the output folder.
  std::function<void(const Experiment&, const std::vector<CellRecord>&, const std::string& outdir)> tables;
};

// Wraps a typed stage call: run = typed<Out>([](ctx, in) { return Out{...}; }).
template <class F>
std::function<std::any(const NodeContext&, const NodeInputs&)> typed(F f) {
  return [f](const NodeContext& c, const NodeInputs& i) -> std::any { return std::any(f(c, i)); };
}

}  // namespace engine
