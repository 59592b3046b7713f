#include "merge.hpp"

#include "csv.hpp"
#include "regress.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "slurm.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <unordered_map>

namespace fs = std::filesystem;

namespace engine {

void write_manifest(const std::string& outdir, const Experiment& x, const std::string& config_path,
                    const std::vector<std::string>& overrides) {
  const std::string cfg = config_path.empty() ? x.file : config_path;
  std::string text;
  std::string abs = cfg;
  try {
    text = read_file(cfg);
    abs = fs::absolute(cfg).lexically_normal().string();
  } catch (const std::exception&) {
    // A config given as a string (tests, `attack`) has no file: merge then needs --config.
  }
  YAML::Emitter e;
  e << YAML::Comment("written by umbibatch run: what merge and report need to rebuild this run's grid") << YAML::Newline;
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << x.name;
  e << YAML::Key << "pipeline" << YAML::Value << x.pipeline;
  e << YAML::Key << "config" << YAML::Value << abs;
  e << YAML::Key << "overrides" << YAML::Value << YAML::Flow << overrides;
  e << YAML::Key << "cells" << YAML::Value << x.cells.size();
  e << YAML::Key << "config_text" << YAML::Value << YAML::Literal << text;
  e << YAML::EndMap;
  fs::create_directories(outdir);
  write_file_atomic((fs::path(outdir) / "run.yaml").string(), std::string(e.c_str()) + "\n");
}

Manifest read_manifest(const std::string& dir) {
  const std::string path = (fs::path(dir) / "run.yaml").string();
  if (!fs::exists(path))
    throw std::runtime_error(path + ": no manifest (written by `umbibatch run`); pass the config with --config");
  Manifest m;
  try {
    const YAML::Node n = YAML::LoadFile(path);
    m.name = n["name"].as<std::string>("");
    m.pipeline = n["pipeline"].as<std::string>("");
    m.config = n["config"].as<std::string>("");
    m.config_text = n["config_text"].as<std::string>("");
    if (n["overrides"]) m.overrides = n["overrides"].as<std::vector<std::string>>();
    m.cells = n["cells"].as<std::size_t>(0);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": malformed manifest: " + e.what());
  }
  if (m.config_text.empty() && m.config.empty()) throw std::runtime_error(path + ": manifest names no config");
  return m;
}

Experiment experiment_of_manifest(const Manifest& m, const Schema& schema) {
  if (!m.config_text.empty())
    return load_experiment(ConfigNode::load_string(m.config_text, m.config.empty() ? "run.yaml" : m.config), schema, m.overrides);
  return load_experiment_file(m.config, schema, m.overrides);
}

MergeSummary merge_results(const std::vector<std::string>& inputs, const std::string& output, const Experiment& x,
                           const PipelineDecl& p, const std::string& config_path, const std::vector<std::string>& overrides) {
  if (inputs.empty()) throw std::invalid_argument("merge: no input folders");
  MergeSummary s;
  const auto header = cells_header(x, p);
  const int kCell = 0, kId = 1, kStatus = 7;
  int seconds_col = -1;
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == "seconds") seconds_col = static_cast<int>(i);
  std::unordered_map<std::string, const Cell*> by_id;
  for (const auto& c : x.cells) by_id[c.id] = &c;
  auto same_except_seconds = [&](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (static_cast<int>(i) != seconds_col && a[i] != b[i]) return false;
    return true;
  };
  std::map<std::size_t, std::vector<std::string>> rows;  // cell index → row
  for (const auto& dir : inputs) {
    const std::string path = (fs::path(dir) / "cells.csv").string();
    if (!fs::exists(path)) throw std::runtime_error("merge: " + path + " does not exist");
    std::size_t tail = std::string::npos;
    auto parsed = csv_parse(read_file(path), &tail);
    if (parsed.empty()) throw std::runtime_error("merge: " + path + " is empty");
    if (parsed.front() != header) {
      std::string want, got;
      for (const auto& h : header) want += (want.empty() ? "" : ",") + h;
      for (const auto& h : parsed.front()) got += (got.empty() ? "" : ",") + h;
      throw std::runtime_error("merge: " + path + " has other columns than this grid's cells.csv (another pipeline, "
                               "or other swept parameters?)\n  expected: " + want + "\n  found:    " + got);
    }
    ++s.inputs;
    for (std::size_t r = 1; r < parsed.size(); ++r) {
      auto& row = parsed[r];
      if (row.size() != header.size()) continue;
      ++s.rows;
      auto it = by_id.find(row[kId]);
      if (it == by_id.end()) {
        ++s.unknown;
        continue;
      }
      row[kCell] = std::to_string(it->second->index);  // indices move when a config grows; ids do not
      auto [pos, fresh] = rows.emplace(it->second->index, row);
      if (fresh) continue;
      ++s.duplicates;
      if (!same_except_seconds(pos->second, row)) {
        ++s.conflicts;
        if (pos->second[kStatus] != "ok" && row[kStatus] == "ok") pos->second = row;  // a success supersedes a failure
      }
    }
  }
  s.cells = rows.size();
  s.missing = x.cells.size() - rows.size();
  fs::create_directories(output);
  const std::string out_csv = (fs::path(output) / "cells.csv").string();
  std::string content = csv_line(header);
  for (const auto& [i, row] : rows) content += csv_line(row);
  write_file_atomic(out_csv, content);
  const auto records = read_records(x, p, out_csv);
  if (p.tables) p.tables(x, records, output);
  write_manifest(output, x, config_path.empty() ? x.file : config_path, overrides);
  return s;
}

Schema application_schema(Application& app) {
  Schema s = app.schema;
  s.pipeline_names.clear();
  for (const auto& [n, p] : app.pipelines) s.pipeline_names.push_back(n);
  s.pipeline_parameters = [&app](const std::string& name) -> const std::vector<ParamSpec>* {
    auto it = app.pipelines.find(name);
    return it == app.pipelines.end() ? nullptr : &it->second.parameters;
  };
  return s;
}

namespace {

// Runs a command body, mapping exceptions to exit code 2 with a plain message.
template <class F>
void guarded(int& exit_code, F f) {
  try {
    exit_code = f();
  } catch (const ConfigError& e) {
    std::cerr << "config error: " << e.what() << "\n";
    exit_code = 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    exit_code = 2;
  }
}

const PipelineDecl& pipeline_of(Application& app, const Experiment& x) {
  auto it = app.pipelines.find(x.pipeline);
  if (it == app.pipelines.end()) throw std::runtime_error("this build has no pipeline '" + x.pipeline + "'");
  return it->second;
}

}  // namespace

void add_ops_commands(CLI::App& cli, Application& app, int& exit_code, std::vector<std::string>& root_flags) {
  // merge
  struct MergeArgs {
    std::vector<std::string> dirs, sets;
    std::string output, config;
  };
  auto ma = std::make_shared<MergeArgs>();
  auto* merge = cli.add_subcommand("merge", "join shard outputs into the cells.csv and tables of one single run");
  merge->add_option("dirs", ma->dirs, "result folders (each with cells.csv; run.yaml names the config)")->required();
  merge->add_option("--output", ma->output, "merged folder (may be one of the inputs)")->required();
  merge->add_option("--config", ma->config, "experiment YAML (default: the run.yaml manifest of the first folder)");
  merge->add_option("--set", ma->sets, "parameter override name=value, as given to run (with --config)");
  merge->callback([ma, &app, &exit_code] {
    guarded(exit_code, [&] {
      const Schema schema = application_schema(app);
      Experiment x;
      std::string config = ma->config;
      std::vector<std::string> sets = ma->sets;
      if (!config.empty()) {
        x = load_experiment_file(config, schema, sets);
      } else {
        const Manifest m = read_manifest(ma->dirs.front());
        x = experiment_of_manifest(m, schema);
        config = m.config;
        sets = m.overrides;
      }
      const auto s = merge_results(ma->dirs, ma->output, x, pipeline_of(app, x), config, sets);
      std::cout << "merged " << s.inputs << " folders, " << s.rows << " rows: " << s.cells << " of " << x.cells.size()
                << " cells";
      if (s.duplicates) std::cout << ", " << s.duplicates << " duplicate rows dropped (" << s.conflicts << " differing)";
      if (s.unknown) std::cout << ", " << s.unknown << " rows of cells not in this grid dropped";
      std::cout << " -> " << ma->output << "/cells.csv\n";
      if (s.missing) {
        std::cerr << "merge: " << s.missing << " cells of the grid are in none of the folders\n";
        return 1;
      }
      return 0;
    });
  });

  // regress
  struct RegressArgs {
    std::string baseline, current;
    RegressOptions o;
    std::vector<std::string> per_column, per_column_absolute;
  };
  auto ra = std::make_shared<RegressArgs>();
  auto* reg = cli.add_subcommand("regress", "compare a result folder with a baseline; exit 1 on a regression");
  reg->add_option("--baseline", ra->baseline, "baseline result folder")->required()->check(CLI::ExistingDirectory);
  reg->add_option("--current", ra->current, "current result folder")->required()->check(CLI::ExistingDirectory);
  reg->add_option("--tolerance", ra->o.tolerance, "relative tolerance of numeric columns (default 1e-6: reproducibility)")
      ->check(CLI::NonNegativeNumber);
  reg->add_option("--absolute", ra->o.absolute, "absolute tolerance floor (default 1e-12)")->check(CLI::NonNegativeNumber);
  reg->add_option("--tolerance-column", ra->per_column, "per-column relative tolerance column=value (repeatable)");
  reg->add_option("--absolute-column", ra->per_column_absolute, "per-column absolute tolerance column=value, e.g. ber=0.02 (repeatable)");
  reg->add_flag("--strict", ra->o.strict, "also fail on changes of columns without a known better direction");
  reg->add_option("--show", ra->o.show, "entries listed per section (default 15)");
  reg->callback([ra, &exit_code] {
    guarded(exit_code, [&] {
      auto per_column = [](const char* flag, const std::vector<std::string>& given, std::map<std::string, double>& to) {
        for (const auto& pc : given) {
          const auto eq = pc.find('=');
          if (eq == std::string::npos || eq == 0) throw std::invalid_argument(std::string(flag) + " expects column=value, got '" + pc + "'");
          to[pc.substr(0, eq)] = std::stod(pc.substr(eq + 1));
        }
      };
      per_column("--tolerance-column", ra->per_column, ra->o.column_tolerance);
      per_column("--absolute-column", ra->per_column_absolute, ra->o.column_absolute);
      return regress(ra->baseline, ra->current, ra->o, std::cout);
    });
  });

  // report
  struct ReportArgs {
    std::string dir;
    ReportOptions o;
  };
  auto pa = std::make_shared<ReportArgs>();
  auto* rep = cli.add_subcommand("report", "figures (PNG, SVG via gnuplot) and an HTML page of a result folder");
  rep->add_option("dir", pa->dir, "result folder (with cells.csv)")->required()->check(CLI::ExistingDirectory);
  rep->add_option("--output", pa->o.output, "page folder (default DIR/report)");
  rep->add_option("--gnuplot", pa->o.gnuplot, "gnuplot executable");
  rep->callback([pa, &app, &exit_code] {
    guarded(exit_code, [&] {
      for (const auto& [name, p] : app.pipelines)
        for (const auto& sp : p.parameters) pa->o.parameter_docs.emplace(sp.name, sp.doc);
      return report(pa->dir, pa->o, std::cout);
    });
  });

  // slurm
  struct SlurmArgs {
    SlurmOptions o;
    bool submit = false;
  };
  auto sa = std::make_shared<SlurmArgs>();
  auto* sl = cli.add_subcommand("slurm", "write sbatch scripts: a job array of shards and a merge job after it");
  sl->add_option("config", sa->o.config, "experiment YAML")->required()->check(CLI::ExistingFile);
  sl->add_option("--tasks", sa->o.tasks, "array tasks (= shards)")->required()->check(CLI::PositiveNumber);
  sl->add_option("--set", sa->o.overrides, "parameter override name=value (repeatable)");
  sl->add_option("--output", sa->o.output, "merged output folder (default: the config's output)");
  sl->add_option("--scripts", sa->o.script_dir, "folder for the scripts (default OUTPUT/slurm)");
  sl->add_option("--cpus", sa->o.cpus_per_task, "cpus per task (and --threads of each shard)")->check(CLI::PositiveNumber);
  sl->add_option("--mem", sa->o.mem_mb, "memory per task, MiB")->check(CLI::PositiveNumber);
  sl->add_option("--partition", sa->o.partition, "Slurm partition");
  sl->add_option("--binary", sa->o.binary, "umbibatch executable the jobs run (default: this one)");
  sl->add_flag("--submit", sa->submit, "submit with sbatch (array, then merge with --dependency=afterok)");
  sl->callback([sa, &app, &exit_code, &root_flags] {
    guarded(exit_code, [&] {
      const Experiment x = load_experiment_file(sa->o.config, application_schema(app), sa->o.overrides);
      sa->o.data_roots = root_flags;
      if (sa->o.binary.empty()) sa->o.binary = fs::read_symlink("/proc/self/exe").string();
      const auto s = write_slurm_scripts(x, pipeline_of(app, x), sa->o);
      std::cout << "array script " << s.array_script << " (" << sa->o.tasks << " tasks, " << s.time_minutes
                << " min each)\nmerge script " << s.merge_script << "\n";
      if (!sa->submit) {
        std::cout << "submit: jid=$(sbatch --parsable " << s.array_script << ") && sbatch --dependency=afterok:${jid%%;*} "
                  << s.merge_script << "\n";
        return 0;
      }
      return submit_slurm(s, std::cout);
    });
  });
}

}  // namespace engine
