#pragma once
// The experiment: a config expanded into a deterministic list of cells (datasets × attacks × parameter sweeps).
#include "config.hpp"
#include "params.hpp"

#include <any>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace engine {

// One dataset of the config. The engine reads `name`; the application reads the rest of the entry
// (a file path, a synthetic surface, ...) into `spec` and gives it a canonical `identity`.
struct DatasetEntry {
  std::string name;
  std::string identity;  // canonical description: equal identity ⇔ equal data
  std::any spec;         // application's typed description
  std::string where;     // config location, for messages
};
using DatasetIntake = std::function<DatasetEntry(const ConfigNode& entry, const std::string& name)>;

// What an attack type accepts: its keys (besides `type`) and which one is the sweep axis
// (the value reported in the CSV's `param`/`strength` columns; "" when the attack has none, e.g. rst).
struct AttackSchema {
  std::string type;
  std::string sweep_key;
  std::vector<ParamSpec> params;
  std::string doc;
};

// One attack of the grid, with the sweep axis resolved to a single value.
struct AttackInstance {
  std::string type;
  std::string param;   // sweep key name, "" if none
  std::string strength;  // canonical sweep value, "" if none
  ParamSet params;     // every key of the schema (defaults filled in)
  std::string identity() const;  // "type|key=value|..." (all params)
};

struct Cell {
  std::size_t index = 0;           // position in the expanded grid
  std::size_t dataset = 0;         // index into Experiment::datasets
  std::size_t attack = 0;          // index into Experiment::attacks
  ParamSet parameters;             // every pipeline parameter (defaults + this cell's sweep values)
  std::uint64_t seed = 0;          // attack seed: hash(global seed, dataset name, attack identity incl. strength)
  std::string id;                  // 16 hex digits of hash(identity): stable across config edits that keep the cell
  std::string identity;            // human-readable identity the id is hashed from
};

struct Experiment {
  std::string name;
  std::string file;                // config path
  std::uint64_t seed = 0;
  std::string output;              // output folder (relative paths are relative to the working directory)
  std::string pipeline;
  std::vector<DatasetEntry> datasets;
  std::vector<AttackInstance> attacks;       // expanded: one per sweep value
  std::vector<std::string> swept_parameters;  // parameters with more than one value, in declaration order
  std::vector<Cell> cells;
  std::vector<ParamSpec> parameter_specs;     // the pipeline's declared parameters
};

// Everything the application declares so the engine can read a config strictly.
struct Schema {
  DatasetIntake dataset_intake;
  std::vector<AttackSchema> attacks;
  // pipeline name → its parameter specs
  std::function<const std::vector<ParamSpec>*(const std::string& pipeline)> pipeline_parameters;
  std::vector<std::string> pipeline_names;
  // Optional cross-field check of one expanded attack (e.g. scale_min <= scale_max); throws
  // std::invalid_argument with a plain message, reported at the attack entry's location.
  std::function<void(const AttackInstance&)> validate_attack;
};

// Reads and expands a config. Throws ConfigError (file:line:col and key path) on any unknown key, wrong type,
// impossible value or unknown pipeline — before anything runs. `overrides` ("name=value") replace parameters.
Experiment load_experiment(const ConfigNode& root, const Schema& schema, const std::vector<std::string>& overrides = {});
Experiment load_experiment_file(const std::string& path, const Schema& schema, const std::vector<std::string>& overrides = {});

std::string hex64(std::uint64_t x);

}  // namespace engine
