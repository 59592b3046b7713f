#pragma once
// Scale-out, part 1: a run's manifest (run.yaml) and `merge`, which joins shard outputs into exactly the
// cells.csv and summary tables that one single-machine run of the same grid writes.
#include "cli.hpp"
#include "pipeline.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace engine {

// What `merge` (and `report`) need to rebuild a run's experiment without being told the config again.
struct Manifest {
  std::string name;                    // experiment name
  std::string pipeline;                // pipeline name
  std::string config;                  // config path as given to `run` (absolute when it could be resolved)
  std::string config_text;             // the config's full text at run time (so a moved/edited file cannot mislead)
  std::vector<std::string> overrides;  // the run's --set name=value
  std::size_t cells = 0;               // cells of the whole grid (not just this shard)
};

// Writes <outdir>/run.yaml. Called by `run` after the cells are written (also by each shard).
void write_manifest(const std::string& outdir, const Experiment& x, const std::string& config_path,
                    const std::vector<std::string>& overrides = {});
// Reads <dir>/run.yaml; throws std::runtime_error naming the file when it is missing or malformed.
Manifest read_manifest(const std::string& dir);
// Rebuilds the experiment of a manifest (from its stored config text, with its overrides).
Experiment experiment_of_manifest(const Manifest& m, const Schema& schema);

struct MergeSummary {
  std::size_t inputs = 0;      // result folders read
  std::size_t rows = 0;        // rows read in total
  std::size_t cells = 0;       // distinct cells written
  std::size_t duplicates = 0;  // rows dropped because their cell_id was already present
  std::size_t conflicts = 0;   // duplicates whose values (other than seconds) differed from the kept row
  std::size_t missing = 0;     // cells of the grid found in no input
  std::size_t unknown = 0;     // rows whose cell_id is not in the grid (dropped)
};

// Joins the cells.csv of `inputs` into <output>/cells.csv: every header must equal cells_header(x, p) (else
// std::runtime_error naming the file), rows deduplicated by cell_id (an ok row wins over a failed one, else
// the first input wins), the `cell` column re-numbered from the grid, rows sorted by cell index; then the
// pipeline's tables are regenerated from the merged rows and a manifest is written. Missing cells are
// counted, not invented. `output` may be one of the inputs.
MergeSummary merge_results(const std::vector<std::string>& inputs, const std::string& output, const Experiment& x,
                           const PipelineDecl& p, const std::string& config_path = "",
                           const std::vector<std::string>& overrides = {});

// The config schema of an application with its pipelines filled in (what `run` reads configs with).
Schema application_schema(Application& app);

// Registers the operations subcommands on the application's command line: merge, regress, report, slurm.
// Each callback stores its exit code in `exit_code` (0 ok, 1 regression / missing cells, 2 usage error).
void add_ops_commands(CLI::App& cli, Application& app, int& exit_code, std::vector<std::string>& data_root_flags);

}  // namespace engine
