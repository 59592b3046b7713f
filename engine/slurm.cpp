#include "slurm.hpp"

#include "csv.hpp"
#include "runner.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>

namespace fs = std::filesystem;

namespace engine {

namespace {

// Vertices of a dataset from its identity alone (no geometry in the engine): "…|n=N…" for the synthetic
// surfaces, "file:PATH" sized by its bytes when found in the data roots.
double dataset_vertices(const DatasetEntry& d, const std::vector<std::string>& roots, const CostModel& m) {
  const std::string& id = d.identity;
  const auto n = id.find("|n=");
  if (n != std::string::npos) return std::max(1.0, std::atof(id.c_str() + n + 3));
  if (id.rfind("file:", 0) == 0 && !roots.empty()) {
    try {
      const auto path = resolve_data_path(id.substr(5), roots);
      return static_cast<double>(fs::file_size(path)) / m.bytes_per_vertex;
    } catch (const std::exception&) {
    }
  }
  return m.reference_vertices;
}

// The distinct artefact instances of the grid, keyed exactly as run_experiment keys them (node, replica,
// declared coordinates, declared parameters, inputs' keys), so the count equals the run's "artefact nodes".
struct Plan {
  std::vector<double> cost;                    // per instance: weight × size factor
  std::vector<std::vector<int>> cell_uses;     // per cell: instances it needs
};

Plan plan(const Experiment& x, const PipelineDecl& p, const std::vector<double>& scale) {
  Plan pl;
  std::unordered_map<std::string, int> by_key;
  pl.cell_uses.resize(x.cells.size());
  for (const auto& c : x.cells) {
    std::map<std::string, std::vector<std::string>> keys_of;  // node → keys of its replicas
    std::set<int> uses;
    for (const auto& n : p.nodes) {
      const ParamSet mine = c.parameters.subset(n.params);
      const int reps = n.replicas ? std::max(1, n.replicas(mine)) : 1;
      std::vector<std::string> keys;
      for (int r = 0; r < reps; ++r) {
        std::string k = n.name + "#" + std::to_string(r);
        if (n.scope & kDataset) k += "|d=" + x.datasets[c.dataset].identity;
        if (n.scope & kAttack) k += "|a=" + x.attacks[c.attack].identity() + "|s=" + std::to_string(c.seed);
        k += "|p=" + mine.identity();
        for (const auto& in : n.inputs) {
          const auto& up = keys_of[in];
          if (reps > 1 && static_cast<int>(up.size()) == reps) k += "|i=" + up[r];
          else
            for (const auto& u : up) k += "|i=" + u;
        }
        auto [it, fresh] = by_key.emplace(k, static_cast<int>(pl.cost.size()));
        if (fresh) pl.cost.push_back(n.cost * scale[c.dataset]);
        uses.insert(it->second);
        keys.push_back(std::move(k));
      }
      keys_of[n.name] = std::move(keys);
    }
    pl.cell_uses[c.index].assign(uses.begin(), uses.end());
  }
  return pl;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string absolute(const std::string& p) { return p.empty() ? p : fs::absolute(p).lexically_normal().string(); }

}  // namespace

CostEstimate estimate_cost(const Experiment& x, const PipelineDecl& p, const std::vector<std::string>& roots, const CostModel& m) {
  CostEstimate e;
  for (const auto& d : x.datasets)
    e.dataset_scale.push_back(std::max(m.min_scale, dataset_vertices(d, roots, m) / m.reference_vertices));
  const Plan pl = plan(x, p, e.dataset_scale);
  e.instances = pl.cost.size();
  e.node_units = std::accumulate(pl.cost.begin(), pl.cost.end(), 0.0);
  e.seconds = e.node_units * m.seconds_per_unit;
  // Own vs shared units: an instance used by one cell only is that cell's own work.
  std::vector<int> users(pl.cost.size(), 0);
  for (const auto& u : pl.cell_uses)
    for (int i : u) ++users[i];
  e.cell_own_units.assign(x.cells.size(), 0.0);
  e.dataset_shared_units.assign(x.datasets.size(), 0.0);
  std::vector<char> counted(pl.cost.size(), 0);
  for (const auto& c : x.cells)
    for (int i : pl.cell_uses[c.index]) {
      if (users[i] == 1) e.cell_own_units[c.index] += pl.cost[i];
      else if (!counted[i]) {
        counted[i] = 1;
        e.dataset_shared_units[c.dataset] += pl.cost[i];
      }
    }
  return e;
}

double estimate_cost_seconds(const Experiment& x, const PipelineDecl& p, const std::vector<std::string>& roots) {
  return estimate_cost(x, p, roots).seconds;
}

void print_cost_estimate(std::ostream& os, const Experiment& x, const PipelineDecl& p, const std::vector<std::string>& roots) {
  const auto e = estimate_cost(x, p, roots);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  os << std::fixed << std::setprecision(0) << "estimated cost: ~" << e.node_units << " node-units in " << e.instances
     << " artefact nodes (~" << e.seconds << " s on one core of this machine, ~" << e.seconds / cores << " s on " << cores
     << " cores)\n";
  os.unsetf(std::ios::fixed);
}

std::vector<std::size_t> shard_cells_by_dataset(const Experiment& x, const PipelineDecl& p, int index, int count) {
  std::vector<std::size_t> mine;
  if (count <= 1) {
    for (const auto& c : x.cells) mine.push_back(c.index);
    return mine;
  }
  if (index < 0 || index >= count) throw std::invalid_argument("shard index " + std::to_string(index) + " not in [0, " + std::to_string(count) + ")");
  const auto e = estimate_cost(x, p);  // no data roots: the split must not depend on where the data lies
  double total = 0;
  for (double u : e.dataset_shared_units) total += u;
  for (double u : e.cell_own_units) total += u;
  const double target = total / count;
  struct Chunk {
    std::vector<std::size_t> cells;
    double cost = 0;
  };
  std::vector<std::vector<std::size_t>> by_dataset(x.datasets.size());
  for (const auto& c : x.cells) by_dataset[c.dataset].push_back(c.index);
  // Blocks cut so that no chunk exceeds `cap` (as far as cells allow); each chunk pays the shared part.
  auto chunks_for = [&](double cap) {
    std::vector<Chunk> chunks;
    for (std::size_t d = 0; d < by_dataset.size(); ++d) {
      const auto& cells = by_dataset[d];
      if (cells.empty()) continue;
      double own = 0;
      for (auto i : cells) own += e.cell_own_units[i];
      const double shared = e.dataset_shared_units[d];
      std::size_t k = std::isfinite(cap) ? static_cast<std::size_t>(std::ceil((shared + own) / cap - 1e-9)) : 1;
      k = std::clamp<std::size_t>(k, 1, std::min<std::size_t>(cells.size(), static_cast<std::size_t>(count)));
      const double per = own / static_cast<double>(k);
      Chunk cur;
      double acc = 0, c_own = 0;
      std::size_t made = 0;
      for (std::size_t j = 0; j < cells.size(); ++j) {
        cur.cells.push_back(cells[j]);
        acc += e.cell_own_units[cells[j]];
        c_own += e.cell_own_units[cells[j]];
        const std::size_t left = cells.size() - j - 1;
        const bool cut = made + 1 < k && (acc >= per * static_cast<double>(made + 1) - 1e-12 || left == k - made - 1);
        if (cut || left == 0) {
          cur.cost = shared + c_own;
          chunks.push_back(std::move(cur));
          cur = Chunk{};
          c_own = 0;
          ++made;
        }
      }
    }
    // Longest processing time first; deterministic ties (first cell index, then lower shard).
    std::stable_sort(chunks.begin(), chunks.end(), [](const Chunk& a, const Chunk& b) {
      if (a.cost != b.cost) return a.cost > b.cost;
      return a.cells.front() < b.cells.front();
    });
    return chunks;
  };
  auto deal = [count](const std::vector<Chunk>& chunks, std::vector<int>* where) {
    std::vector<double> load(count, 0.0);
    for (const auto& ch : chunks) {
      const int s = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      load[s] += ch.cost;
      if (where) where->push_back(s);
    }
    return *std::max_element(load.begin(), load.end());
  };
  // Cutting helps balance but repeats the shared work: try a few caps, keep the smallest makespan (ties:
  // fewer chunks, i.e. the larger cap, tried first).
  std::vector<Chunk> best;
  double best_span = 0;
  for (double f : {std::numeric_limits<double>::infinity(), 2.0, 1.5, 1.25, 1.0}) {
    auto ch = chunks_for(f * target);
    const double span = deal(ch, nullptr);
    if (best.empty() || span < best_span * (1 - 1e-9)) {
      best = std::move(ch);
      best_span = span;
    }
  }
  std::vector<int> where;
  deal(best, &where);
  for (std::size_t i = 0; i < best.size(); ++i)
    if (where[i] == index) mine.insert(mine.end(), best[i].cells.begin(), best[i].cells.end());
  std::sort(mine.begin(), mine.end());
  return mine;
}

SlurmScripts write_slurm_scripts(const Experiment& x, const PipelineDecl& p, const SlurmOptions& o) {
  if (o.tasks < 1) throw std::invalid_argument("slurm: --tasks must be at least 1");
  if (o.config.empty()) throw std::invalid_argument("slurm: no config");
  if (o.binary.empty()) throw std::invalid_argument("slurm: no umbibatch binary given");
  SlurmScripts s;
  const std::string output = absolute(o.output.empty() ? x.output : o.output);
  const std::string dir = absolute(o.script_dir.empty() ? output + "/slurm" : o.script_dir);
  s.shard_root = output + "/shards";
  fs::create_directories(dir);
  // Time per task: the heaviest shard's estimate (one core per node-unit stream, spread over the task's
  // cpus), times a safety factor, at least min_minutes.
  const auto e = estimate_cost(x, p, o.data_roots);
  double worst = 0;
  for (int t = 0; t < o.tasks; ++t) {
    const auto cells = shard_cells_by_dataset(x, p, t, o.tasks);
    std::set<std::size_t> ds;
    double u = 0;
    for (auto i : cells) {
      u += e.cell_own_units[i];
      ds.insert(x.cells[i].dataset);
    }
    for (auto d : ds) u += e.dataset_shared_units[d];
    worst = std::max(worst, u * CostModel{}.seconds_per_unit / o.cpus_per_task);
  }
  s.time_minutes = std::max(o.min_minutes, static_cast<int>(std::ceil(o.time_safety * worst / 60.0)));
  std::string common;
  for (const auto& r : o.data_roots) common += " --data-root " + shell_quote(absolute(r));
  std::string sets;
  for (const auto& v : o.overrides) sets += " --set " + shell_quote(v);
  const std::string bin = shell_quote(absolute(o.binary)), cfg = shell_quote(absolute(o.config));
  char tbuf[32];
  std::snprintf(tbuf, sizeof tbuf, "%d:%02d:00", s.time_minutes / 60, s.time_minutes % 60);

  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "# umbibatch shard array for " << x.name << " (" << x.cells.size() << " cells, " << o.tasks << " shards), written by\n"
    << "# `umbibatch slurm`. Time limit: " << o.time_safety << " x the heaviest shard's estimate.\n"
    << "#SBATCH --job-name=" << o.job_name << "-" << x.name << "\n"
    << "#SBATCH --array=0-" << o.tasks - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --mem=" << o.mem_mb << "M\n"
    << "#SBATCH --time=" << tbuf << "\n"
    << "#SBATCH --output=" << dir << "/slurm-%A_%a.out\n";
  if (!o.partition.empty()) a << "#SBATCH --partition=" << o.partition << "\n";
  a << "set -euo pipefail\n"
    << "I=${SLURM_ARRAY_TASK_ID:?not in a job array}\n"
    << "exec " << bin << common << " run " << cfg << sets << " --shard \"$I/" << o.tasks << "\" --threads " << o.cpus_per_task
    << " --no-progress --output " << shell_quote(s.shard_root) << "/shard-\"$I\"\n";
  s.array_script = dir + "/array.sbatch";
  write_file_atomic(s.array_script, a.str());

  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "# Merges the shards of " << x.name << " into " << output << "; submitted with --dependency=afterok:<array job>.\n"
    << "#SBATCH --job-name=" << o.job_name << "-" << x.name << "-merge\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --mem=" << o.mem_mb << "M\n"
    << "#SBATCH --time=" << std::max(5, o.min_minutes) << "\n"  // minutes
    << "#SBATCH --output=" << dir << "/slurm-%j-merge.out\n";
  if (!o.partition.empty()) m << "#SBATCH --partition=" << o.partition << "\n";
  m << "set -euo pipefail\n"
    << "exec " << bin << " merge";
  for (int t = 0; t < o.tasks; ++t) m << " " << shell_quote(s.shard_root + "/shard-" + std::to_string(t));
  m << " --config " << cfg << sets << " --output " << shell_quote(output) << "\n";
  s.merge_script = dir + "/merge.sbatch";
  write_file_atomic(s.merge_script, m.str());
  fs::permissions(s.array_script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  fs::permissions(s.merge_script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  return s;
}

namespace {
int capture(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* f = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return -1;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), f)) out += buf.data();
  const int st = ::pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}
std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}
}  // namespace

int submit_slurm(const SlurmScripts& s, std::ostream& log, const std::string& sbatch) {
  std::string out;
  if (capture(sbatch + " --parsable " + shell_quote(s.array_script), out) != 0) {
    log << "sbatch failed for " << s.array_script << ": " << trim(out) << "\n";
    return 2;
  }
  std::string job = trim(out);
  job = job.substr(0, job.find(';'));  // "id;cluster" on federated setups
  log << "submitted array job " << job << "\n";
  if (capture(sbatch + " --parsable --dependency=afterok:" + job + " " + shell_quote(s.merge_script), out) != 0) {
    log << "sbatch failed for " << s.merge_script << ": " << trim(out) << "\n";
    return 2;
  }
  log << "submitted merge job " << trim(out) << " (after array job " << job << " succeeds)\n";
  return 0;
}

}  // namespace engine
