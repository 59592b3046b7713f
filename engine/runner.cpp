#include "runner.hpp"

#include "csv.hpp"
#include "hash.hpp"
#include "slurm.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <unordered_map>

namespace fs = std::filesystem;

namespace engine {

namespace {

using Clock = std::chrono::steady_clock;

const std::vector<std::string> kLeadColumns = {"cell", "cell_id", "dataset", "attack", "param", "strength", "seed", "status", "error"};

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// One distinct artefact of the run: a node of the flow graph.
struct Instance {
  const NodeDecl* decl = nullptr;
  int replica = 0;
  std::string key;
  const Cell* cell = nullptr;  // representative cell (its declared coordinates are what matters)
  std::vector<std::pair<std::string, std::vector<int>>> inputs;
  std::shared_ptr<const std::any> value;
  std::string error;  // non-empty = failed
  std::atomic<int> consumers{0};
  double seconds = 0;
  std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>> node;
};

// Appends rows durably: one write() per row, then fdatasync, so a kill -9 loses at most the row being written
// (and leaves no partial row that a resume would trust: see csv_parse's incomplete tail).
class RowSink {
 public:
  explicit RowSink(const std::string& path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot append to " + path);
  }
  ~RowSink() {
    if (fd_ >= 0) ::close(fd_);
  }
  void append(const std::string& line) {
    std::lock_guard<std::mutex> lock(mu_);
    std::size_t off = 0;
    while (off < line.size()) {
      const auto n = ::write(fd_, line.data() + off, line.size() - off);
      if (n <= 0) throw std::runtime_error("write to cells.csv failed");
      off += static_cast<std::size_t>(n);
    }
    ::fdatasync(fd_);
  }

 private:
  int fd_ = -1;
  std::mutex mu_;
};

class Progress {
 public:
  Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled && ::isatty(2)), start_(Clock::now()) {}
  void cell_done(bool ok) {
    std::lock_guard<std::mutex> lock(mu_);
    ++done_;
    if (!ok) ++failed_;
    if (!enabled_) return;
    const auto now = Clock::now();
    if (done_ < total_ && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double eta = done_ ? el / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0;
    std::fprintf(stderr, "\r[%zu/%zu] %zu failed  elapsed %.0fs  eta %.0fs   ", done_, total_, failed_, el, eta);
    if (done_ == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::size_t total_, done_ = 0, failed_ = 0;
  bool enabled_;
  Clock::time_point start_, last_{};
  std::mutex mu_;
};

std::string format_seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", s);
  return b;
}

}  // namespace

std::vector<std::string> cells_header(const Experiment& x, const PipelineDecl& p) {
  std::vector<std::string> h = kLeadColumns;
  h.insert(h.end(), p.columns.begin(), p.columns.end());
  for (const auto& s : x.swept_parameters) h.push_back(s);
  h.push_back("seconds");
  // A pipeline column named like a lead column (e.g. the attack's `strength`) would be read back as the other.
  for (std::size_t i = 0; i < h.size(); ++i)
    if (std::find(h.begin() + static_cast<std::ptrdiff_t>(i) + 1, h.end(), h[i]) != h.end())
      throw std::logic_error("pipeline " + p.name + ": column '" + h[i] + "' twice in cells.csv");
  return h;
}

std::string output_folder(const Experiment& x, const RunSettings& s) { return s.output.empty() ? x.output : s.output; }

std::string resolve_data_path(const std::string& rel, const std::vector<std::string>& roots) {
  if (fs::path(rel).is_absolute()) {
    if (fs::exists(rel)) return rel;
    throw std::runtime_error(rel + ": no such file");
  }
  std::string tried;
  for (const auto& r : roots) {
    const fs::path p = fs::path(r) / rel;
    if (fs::exists(p)) return p.string();
    tried += (tried.empty() ? "" : ", ") + r;
  }
  throw std::runtime_error(rel + ": not found in the data roots (" + (tried.empty() ? "none set" : tried) +
                           "); set --data-root DIR or UMBI_DATA");
}

std::vector<std::size_t> shard_cells(const Experiment& x, const PipelineDecl& p, int index, int count) {
  return shard_cells_by_dataset(x, p, index, count);
}

std::vector<CellRecord> read_records(const Experiment& x, const PipelineDecl& p, const std::string& path) {
  std::vector<CellRecord> out;
  if (!fs::exists(path)) return out;
  const auto rows = csv_parse(read_file(path));
  if (rows.empty()) return out;
  const auto& h = rows.front();
  auto col = [&h](const std::string& n) {
    for (std::size_t i = 0; i < h.size(); ++i)
      if (h[i] == n) return static_cast<int>(i);
    return -1;
  };
  const int cid = col("cell_id"), cst = col("status"), cer = col("error"), csec = col("seconds");
  if (cid < 0 || cst < 0) return out;
  std::unordered_map<std::string, const Cell*> by_id;
  for (const auto& c : x.cells) by_id[c.id] = &c;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    if (row.size() != h.size()) continue;
    auto it = by_id.find(row[cid]);
    if (it == by_id.end()) continue;
    CellRecord rec;
    rec.cell = it->second;
    rec.status = row[cst];
    rec.error = cer >= 0 ? row[cer] : "";
    rec.seconds = csec >= 0 ? std::atof(row[csec].c_str()) : 0;
    for (const auto& c : p.columns)
      if (int i = col(c); i >= 0) rec.values[c] = row[i];
    out.push_back(std::move(rec));
  }
  return out;
}

RunSummary run_experiment(const Experiment& x, const PipelineDecl& p, const RunSettings& s) {
  RunSummary sum;
  sum.output = output_folder(x, s);
  fs::create_directories(sum.output);
  const std::string csv_path = (fs::path(sum.output) / "cells.csv").string();
  const auto header = cells_header(x, p);

  // Which cells: filter and shard, then drop those already done (resume).
  std::vector<const Cell*> wanted;
  {
    const auto shard = shard_cells(x, p, s.shard_index, s.shard_count);
    std::set<std::string> only(s.only_cells.begin(), s.only_cells.end());
    for (std::size_t i : shard) {
      const Cell& c = x.cells[i];
      if (!only.empty() && !only.count(c.id) && !only.count(std::to_string(c.index))) continue;
      wanted.push_back(&c);
    }
  }
  sum.total = wanted.size();

  // Resume: keep the ok rows of cells still in the grid; failed rows and a torn last line are dropped.
  std::map<std::size_t, std::vector<std::string>> kept;  // cell index → row
  if (fs::exists(csv_path) && s.resume) {
    std::size_t tail = std::string::npos;
    auto rows = csv_parse(read_file(csv_path), &tail);
    if (!rows.empty() && rows.front() == header) {
      std::unordered_map<std::string, const Cell*> by_id;
      for (const auto& c : x.cells) by_id[c.id] = &c;
      const auto col = [&header](const char* n) { return std::find(header.begin(), header.end(), n) - header.begin(); };
      const auto cst = col("status"), cid = col("cell_id");
      for (std::size_t r = 1; r < rows.size(); ++r) {
        auto& row = rows[r];
        if (row.size() != header.size() || row[cst] != "ok") continue;
        auto it = by_id.find(row[cid]);
        if (it == by_id.end()) continue;
        row[0] = std::to_string(it->second->index);  // the index may have moved if the config grew
        kept[it->second->index] = row;
      }
    } else if (!rows.empty()) {
      const std::string aside = csv_path + ".old";
      spdlog::warn("{} has other columns than this run writes; moved it to {}", csv_path, aside);
      fs::rename(csv_path, aside);
    }
  }
  {
    std::string content = csv_line(header);
    for (const auto& [i, row] : kept) content += csv_line(row);
    write_file_atomic(csv_path, content);
  }
  std::vector<const Cell*> todo;
  for (const Cell* c : wanted)
    if (!kept.count(c->index)) todo.push_back(c);
  sum.skipped = wanted.size() - todo.size();
  if (sum.skipped) spdlog::info("resuming: {} of {} cells already done in {}", sum.skipped, wanted.size(), csv_path);

  // Build the artefact graph: one instance per distinct (node, replica, key).
  std::vector<std::unique_ptr<Instance>> inst;
  std::unordered_map<std::string, int> by_key;
  struct CellPlan {
    const Cell* cell;
    std::vector<std::pair<std::string, std::vector<int>>> inputs;
  };
  std::vector<CellPlan> plans;
  std::map<std::string, const NodeDecl*> decls;
  for (const auto& n : p.nodes) decls[n.name] = &n;
  for (const Cell* c : todo) {
    std::map<std::string, std::vector<int>> of;  // node name → instance ids for this cell
    for (const auto& n : p.nodes) {
      const ParamSet mine = c->parameters.subset(n.params);
      const int reps = n.replicas ? n.replicas(mine) : 1;
      std::vector<int> ids;
      for (int r = 0; r < reps; ++r) {
        std::vector<std::pair<std::string, std::vector<int>>> ins;
        std::string k = n.name + "#" + std::to_string(r);
        if (n.scope & kDataset) k += "|d=" + x.datasets[c->dataset].identity;
        if (n.scope & kAttack) k += "|a=" + x.attacks[c->attack].identity() + "|s=" + std::to_string(c->seed);
        k += "|p=" + mine.identity();
        for (const auto& in : n.inputs) {
          auto it = of.find(in);
          if (it == of.end()) throw std::logic_error("pipeline " + p.name + ": node " + n.name + " reads " + in + " before it is declared");
          std::vector<int> use = it->second;
          if (reps > 1 && static_cast<int>(use.size()) == reps) use = {it->second[r]};  // pair replica with replica
          for (int u : use) k += "|i=" + inst[u]->key;
          ins.emplace_back(in, std::move(use));
        }
        const std::string key = hex64(hash_string(k));
        auto [pos, fresh] = by_key.emplace(key, static_cast<int>(inst.size()));
        if (fresh) {
          auto in = std::make_unique<Instance>();
          in->decl = &n;
          in->replica = r;
          in->key = key;
          in->cell = c;
          in->inputs = std::move(ins);
          for (const auto& [name, ids2] : in->inputs)
            for (int u : ids2) inst[u]->consumers++;
          inst.push_back(std::move(in));
        }
        ids.push_back(pos->second);
      }
      of[n.name] = std::move(ids);
    }
    CellPlan plan{c, {}};
    for (const auto& rname : p.result_inputs) {
      plan.inputs.emplace_back(rname, of.at(rname));
      for (int u : of.at(rname)) inst[u]->consumers++;
    }
    plans.push_back(std::move(plan));
  }
  sum.nodes = inst.size();
  spdlog::info("{}: {} cells to run ({} done before), {} artefact nodes, output {}", x.name, todo.size(), sum.skipped,
               inst.size(), sum.output);

  RowSink sink(csv_path);
  Progress progress(todo.size(), s.progress);
  std::atomic<std::size_t> n_ok{0}, n_failed{0};

  auto gather = [&inst](const std::vector<std::pair<std::string, std::vector<int>>>& ins, NodeInputs& out) -> std::string {
    for (const auto& [name, ids] : ins) {
      auto& slot = out.slots[name];
      for (int u : ids) {
        if (!inst[u]->error.empty()) return inst[u]->error;
        slot.push_back(inst[u]->value);
      }
    }
    return "";
  };
  auto release = [&inst](const std::vector<std::pair<std::string, std::vector<int>>>& ins) {
    for (const auto& [name, ids] : ins)
      for (int u : ids)
        if (--inst[u]->consumers == 0) inst[u]->value.reset();  // last consumer done: free the artefact
  };
  auto make_ctx = [&x, &s](const Cell& c, unsigned scope, const ParamSet& params, int replica, const std::string& key) {
    NodeContext ctx;
    ctx.experiment = &x;
    ctx.settings = &s;
    if (scope & kDataset) ctx.dataset = &x.datasets[c.dataset];
    if (scope & kAttack) {
      ctx.attack = &x.attacks[c.attack];
      ctx.attack_seed = c.seed;
    }
    ctx.node_seed = mix_seed(x.seed, hash_string(key));
    ctx.params = params;
    ctx.replica = replica;
    ctx.key = key;
    return ctx;
  };

  {
    std::unique_ptr<tbb::global_control> limit;
    if (s.threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, s.threads);
    tbb::flow::graph g;
    tbb::flow::broadcast_node<tbb::flow::continue_msg> start(g);
    for (auto& up : inst) {
      Instance* in = up.get();
      in->node = std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          g, [&, in](const tbb::flow::continue_msg&) {
            NodeInputs inputs;
            const std::string upstream = gather(in->inputs, inputs);
            if (!upstream.empty()) {
              in->error = upstream;
            } else {
              const auto t0 = Clock::now();
              try {
                const ParamSet mine = in->cell->parameters.subset(in->decl->params);
                auto ctx = make_ctx(*in->cell, in->decl->scope, mine, in->replica, in->key);
                in->value = std::make_shared<const std::any>(in->decl->run(ctx, inputs));
              } catch (const std::exception& e) {
                in->error = in->decl->name + ": " + one_line(e.what());
              } catch (...) {
                in->error = in->decl->name + ": unknown exception";
              }
              in->seconds = std::chrono::duration<double>(Clock::now() - t0).count();
            }
            inputs.slots.clear();
            release(in->inputs);
          });
    }
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> results;
    for (auto& plan : plans) {
      CellPlan* pl = &plan;
      results.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
          g, [&, pl](const tbb::flow::continue_msg&) {
            const Cell& c = *pl->cell;
            NodeInputs inputs;
            std::string error = gather(pl->inputs, inputs);
            std::map<std::string, std::string> values;
            if (error.empty()) {
              try {
                auto ctx = make_ctx(c, kDataset | kAttack, c.parameters, 0, c.id);
                values = p.row(ctx, inputs);
              } catch (const std::exception& e) {
                error = "row: " + one_line(e.what());
              }
            }
            inputs.slots.clear();
            // Seconds: the run time of every node this cell used (shared nodes counted in full).
            double secs = 0;
            {
              std::set<int> seen;
              std::vector<int> stack;
              for (const auto& [n, ids] : pl->inputs) stack.insert(stack.end(), ids.begin(), ids.end());
              while (!stack.empty()) {
                const int u = stack.back();
                stack.pop_back();
                if (!seen.insert(u).second) continue;
                secs += inst[u]->seconds;
                for (const auto& [n, ids] : inst[u]->inputs) stack.insert(stack.end(), ids.begin(), ids.end());
              }
            }
            release(pl->inputs);
            const auto& a = x.attacks[c.attack];
            std::vector<std::string> row = {std::to_string(c.index), c.id, x.datasets[c.dataset].name, a.type, a.param, a.strength,
                                            std::to_string(c.seed), error.empty() ? "ok" : "failed", error};
            for (const auto& col : p.columns) row.push_back(error.empty() && values.count(col) ? values[col] : "");
            for (const auto& sp : x.swept_parameters) row.push_back(format_value(c.parameters.at(sp)));
            row.push_back(format_seconds(secs));
            sink.append(csv_line(row));
            if (error.empty()) {
              ++n_ok;
            } else {
              ++n_failed;
              spdlog::error("cell {} ({} / {}{}) failed: {}  — re-run just this cell: umbibatch run {} --cell {}", c.index,
                            x.datasets[c.dataset].name, a.type, a.param.empty() ? "" : " " + a.param + "=" + a.strength, error,
                            s.config_path.empty() ? x.file : s.config_path, c.id);
            }
            progress.cell_done(error.empty());
          }));
    }
    for (auto& up : inst) {
      bool has_input = false;
      for (const auto& [n, ids] : up->inputs)
        for (int u : ids) {
          tbb::flow::make_edge(*inst[u]->node, *up->node);
          has_input = true;
        }
      if (!has_input) tbb::flow::make_edge(start, *up->node);
    }
    for (std::size_t i = 0; i < plans.size(); ++i) {
      bool has_input = false;
      for (const auto& [n, ids] : plans[i].inputs)
        for (int u : ids) {
          tbb::flow::make_edge(*inst[u]->node, *results[i]);
          has_input = true;
        }
      if (!has_input) tbb::flow::make_edge(start, *results[i]);
    }
    start.try_put(tbb::flow::continue_msg());
    g.wait_for_all();
  }
  sum.ran = todo.size();

  // Final file: every row of this grid sorted by cell index, so that the bytes do not depend on the order
  // in which cells finished (nor on the thread count, nor on interruptions).
  {
    std::size_t tail = std::string::npos;
    auto rows = csv_parse(read_file(csv_path), &tail);
    std::map<std::size_t, std::vector<std::string>> sorted;
    for (std::size_t r = 1; r < rows.size(); ++r)
      if (rows[r].size() == header.size()) sorted[std::stoul(rows[r][0])] = rows[r];
    std::string content = csv_line(header);
    for (const auto& [i, row] : sorted) content += csv_line(row);
    write_file_atomic(csv_path, content);
  }
  auto records = read_records(x, p, csv_path);
  for (const auto& r : records) (r.status == "ok" ? sum.ok : sum.failed)++;
  if (p.tables) p.tables(x, records, sum.output);
  return sum;
}

}  // namespace engine
