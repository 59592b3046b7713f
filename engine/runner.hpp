#pragma once
// Runs an experiment's cells as one TBB flow graph, writes cells.csv durably as cells finish, resumes.
#include "pipeline.hpp"

#include <string>
#include <vector>

namespace engine {

struct RunSettings {
  int threads = 0;                       // 0 = all cores
  std::string output;                    // overrides the config's output folder when non-empty
  std::vector<std::string> data_roots;   // searched in order for relative dataset paths
  std::vector<std::string> only_cells;   // run just these cells (ids or indices); empty = all
  std::string config_path;               // for the "re-run just this cell" hint
  bool progress = true;                  // progress line on a TTY
  bool resume = true;                    // skip cells already ok in cells.csv
  int shard_index = 0, shard_count = 1;  // run a deterministic subset (see shard_cells)
};

struct RunSummary {
  std::size_t total = 0, skipped = 0, ran = 0, ok = 0, failed = 0;
  std::string output;  // folder written
  std::size_t nodes = 0;  // distinct artefact nodes executed
};

// Column order of cells.csv for a pipeline and experiment.
std::vector<std::string> cells_header(const Experiment& x, const PipelineDecl& p);
std::string output_folder(const Experiment& x, const RunSettings& s);

// Expands, schedules and runs. Never throws for a failing cell (its row records the error); throws for
// unusable settings (output folder not writable, ...).
RunSummary run_experiment(const Experiment& x, const PipelineDecl& p, const RunSettings& s);

// Resolves a relative data path against the roots, in order; throws with the list of places searched.
std::string resolve_data_path(const std::string& rel, const std::vector<std::string>& roots);

// Cells of shard i of n: cells sorted by estimated cost and dealt greedily to the least-loaded shard
// (ties by cell index), so every shard gets a similar load and the split depends only on the grid.
std::vector<std::size_t> shard_cells(const Experiment& x, const PipelineDecl& p, int index, int count);

// Reads records back from a cells.csv (for tables, merge and regress).
std::vector<CellRecord> read_records(const Experiment& x, const PipelineDecl& p, const std::string& csv_path);

}  // namespace engine
