#pragma once
// Scale-out, part 2: a cost model of a grid (for `validate`, shard balancing and Slurm time limits), a shard
// split that keeps a dataset's cells together, and sbatch scripts for a job array plus its merge job.
#include "pipeline.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace engine {

// Cost model. One "node-unit" is one run of a node with cost weight 1 on a mesh of `reference_vertices`.
// A node instance costs weight × (dataset vertices / reference_vertices): the stages are near-linear in the
// vertex count. Vertices come from the dataset identity without loading geometry: synthetic "|n=N", or for a
// file the byte size / `bytes_per_vertex` (an ASCII OFF/OBJ holds ~1 vertex + 2 faces ≈ 60 bytes per vertex)
// when the file is found in the data roots, else `reference_vertices`.
struct CostModel {
  double reference_vertices = 10000;  // vertices of a mesh whose nodes cost their bare weight
  double bytes_per_vertex = 60;       // file size per vertex of a mesh file (ASCII OFF / OBJ)
  double min_scale = 0.05;            // floor of the size factor (tiny meshes still pay start-up)
  // Seconds of one core per node-unit, calibrated once on the development machine (2 cores, Release,
  // shared with other builds): configs/nightly.yaml (1607 units, 3:53 on 2 busy cores) gave 0.29, a 2000-vertex features grid 0.08.
  // The estimate is meant to be right within a factor of ~2, enough for shard sizes and time limits.
  double seconds_per_unit = 0.2;
};

struct CostEstimate {
  double node_units = 0;                // sum over distinct artefact instances of weight × size factor
  double seconds = 0;                   // node_units × seconds_per_unit: seconds on ONE core
  std::size_t instances = 0;            // distinct artefact instances (what the run's graph would hold)
  std::vector<double> dataset_scale;    // size factor per dataset
  std::vector<double> cell_own_units;   // per cell: units of instances no other cell of its dataset shares
  std::vector<double> dataset_shared_units;  // per dataset: units of instances shared by several cells
};

CostEstimate estimate_cost(const Experiment& x, const PipelineDecl& p, const std::vector<std::string>& data_roots = {},
                           const CostModel& m = {});
// Single-core seconds of the whole grid (estimate_cost(...).seconds).
double estimate_cost_seconds(const Experiment& x, const PipelineDecl& p, const std::vector<std::string>& data_roots = {});
// The line `validate` prints: "estimated cost: ~N node-units (~M s on this machine, ~K s on T cores)".
void print_cost_estimate(std::ostream& os, const Experiment& x, const PipelineDecl& p,
                         const std::vector<std::string>& data_roots = {});

// Cells of shard `index` of `count`, sorted by index. Each dataset's cells form a block (they share the
// dataset-scoped artefacts: load, the original's curvature and umbilics); a block heavier than total/count
// is cut into contiguous chunks of similar cost (each chunk pays the shared part again); chunks are dealt
// heaviest first to the least-loaded shard (ties: lower shard). Depends only on the grid, never on threads.
std::vector<std::size_t> shard_cells_by_dataset(const Experiment& x, const PipelineDecl& p, int index, int count);

struct SlurmOptions {
  int tasks = 4;                         // array tasks = shards
  std::string config;                    // experiment YAML (made absolute in the scripts)
  std::vector<std::string> overrides;    // --set name=value passed to every task
  std::vector<std::string> data_roots;   // --data-root passed to every task
  std::string binary;                    // umbibatch executable (made absolute)
  std::string output;                    // merged output; default: the config's output
  std::string script_dir;                // where the scripts go; default <output>/slurm
  int cpus_per_task = 2;                 // --cpus-per-task (and --threads of each shard)
  int mem_mb = 4096;                     // --mem per task, MiB
  double time_safety = 3.0;              // time limit = safety × estimated seconds of the heaviest shard
  int min_minutes = 5;                   // lower bound of the time limit, minutes
  std::string partition;                 // --partition, "" = the cluster's default
  std::string job_name = "umbibatch";
};

struct SlurmScripts {
  std::string array_script, merge_script;  // paths
  std::string shard_root;                  // <output>/shards; task I writes <shard_root>/shard-I
  int time_minutes = 0;                    // per task
};

// Writes the array script (task I runs `umbibatch run CONFIG --shard I/N --output <shard_root>/shard-I`,
// logs to slurm-<job>_<task>.out) and the merge script (`umbibatch merge <shards...> --output OUTPUT`).
SlurmScripts write_slurm_scripts(const Experiment& x, const PipelineDecl& p, const SlurmOptions& o);

// Submits the array with `sbatch --parsable`, then the merge job with --dependency=afterok:<array job id>.
// Returns 0 and prints both job ids, or 2 with sbatch's message.
int submit_slurm(const SlurmScripts& s, std::ostream& log, const std::string& sbatch = "sbatch");

}  // namespace engine
