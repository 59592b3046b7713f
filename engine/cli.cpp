#include "cli.hpp"

#include "config.hpp"
#include "merge.hpp"
#include "slurm.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace fs = std::filesystem;

namespace engine {

std::vector<std::string> data_roots(const std::vector<std::string>& flags, const std::vector<std::string>& defaults) {
  std::vector<std::string> roots = flags;
  if (const char* env = std::getenv("UMBI_DATA")) {
    std::string s = env;
    std::size_t a = 0;
    while (a <= s.size()) {
      const auto b = s.find(':', a);
      const std::string part = s.substr(a, b == std::string::npos ? std::string::npos : b - a);
      if (!part.empty()) roots.push_back(part);
      if (b == std::string::npos) break;
      a = b + 1;
    }
  }
  roots.insert(roots.end(), defaults.begin(), defaults.end());
  return roots;
}

int run_cli(Application& app, int argc, char** argv) {
  CLI::App cli{app.description, app.name};
  cli.require_subcommand(1);
  std::string log_level = "info";
  std::vector<std::string> root_flags;
  cli.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->check(
      CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  cli.add_option("--data-root", root_flags, "folder searched for relative dataset paths (repeatable; also UMBI_DATA)");
  int exit_code = 0;

  // run
  RunSettings rs;
  std::vector<std::string> run_configs;
  std::vector<std::string> sets;
  std::string shard;
  auto* run = cli.add_subcommand("run", "run every cell of experiment configs, one after the other (resumes an interrupted run)");
  run->add_option("config", run_configs, "experiment YAML (several: a suite, e.g. configs/nightly*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--threads", rs.threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  run->add_option("--output", rs.output, "output folder (default: the config's output; with several configs, DIR/<last part of each one's output>)");
  run->add_option("--cell", rs.only_cells, "run only this cell (id or index; repeatable)");
  run->add_option("--set", sets, "override a parameter: name=value (repeatable)");
  run->add_option("--shard", shard, "run shard I/N of the cells (0-based I)");
  run->add_flag("!--no-resume", rs.resume, "recompute every cell, ignoring an existing cells.csv");
  run->add_flag("!--no-progress", rs.progress, "no progress line");
  run->add_option("--data-root", root_flags, "folder searched for relative dataset paths (repeatable)");

  // validate
  std::string val_config;
  std::vector<std::string> val_sets;
  bool val_params = false;
  auto* validate = cli.add_subcommand("validate", "check a config strictly and print the grid of cells");
  validate->add_option("config", val_config, "experiment YAML")->required()->check(CLI::ExistingFile);
  validate->add_option("--set", val_sets, "override a parameter: name=value (repeatable)");
  validate->add_flag("--params", val_params, "also list the pipeline's parameters with their defaults");

  if (app.add_commands) app.add_commands(cli, exit_code, root_flags);
  add_ops_commands(cli, app, exit_code, root_flags);  // merge, regress, report, slurm

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = cli.exit(e);
    return rc == 0 ? 0 : 2;
  }
  auto logger = spdlog::stderr_color_mt("umbi");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");

  const Schema schema = application_schema(app);
  try {
    if (*run) {
      if (!shard.empty()) {
        const auto slash = shard.find('/');
        try {
          if (slash == std::string::npos) throw std::invalid_argument("");
          rs.shard_index = std::stoi(shard.substr(0, slash));
          rs.shard_count = std::stoi(shard.substr(slash + 1));
        } catch (const std::exception&) {
          std::cerr << "--shard expects I/N, e.g. 0/4\n";
          return 2;
        }
        if (rs.shard_count < 1 || rs.shard_index < 0 || rs.shard_index >= rs.shard_count) {
          std::cerr << "--shard " << shard << ": need 0 <= I < N\n";
          return 2;
        }
      }
      // A suite (several configs, e.g. the nightly's one per pipeline) is read whole before anything runs, so
      // a typo in the last config costs nothing; then the experiments run one after the other.
      const bool suite = run_configs.size() > 1;
      if (suite && (!rs.only_cells.empty() || rs.shard_count > 1)) {
        std::cerr << "--cell and --shard take one config: cell ids and shards are per experiment\n";
        return 2;
      }
      std::vector<Experiment> xs;
      std::vector<RunSettings> settings;
      for (const auto& config : run_configs) {
        xs.push_back(load_experiment_file(config, schema, sets));
        RunSettings r = rs;
        r.config_path = config;
        r.data_roots = data_roots(root_flags, app.default_data_roots);
        if (suite && !rs.output.empty()) {
          fs::path own = fs::path(xs.back().output).lexically_normal();
          if (own.filename().empty()) own = own.parent_path();  // "results/nightly/features/"
          r.output = (fs::path(rs.output) / own.filename()).string();
        }
        for (std::size_t i = 0; i + 1 < xs.size(); ++i)
          if (fs::path(output_folder(xs[i], settings[i])).lexically_normal() == fs::path(output_folder(xs.back(), r)).lexically_normal()) {
            std::cerr << config << ": writes to " << output_folder(xs.back(), r) << " as " << run_configs[i] << " does\n";
            return 2;
          }
        settings.push_back(std::move(r));
      }
      int rc = 0;
      for (std::size_t i = 0; i < xs.size(); ++i) {
        const auto sum = run_experiment(xs[i], app.pipelines.at(xs[i].pipeline), settings[i]);
        write_manifest(sum.output, xs[i], run_configs[i], sets);
        spdlog::info("{}: {} cells, {} ok, {} failed ({} run now, {} resumed); results in {}/cells.csv", xs[i].name, sum.total,
                     sum.ok, sum.failed, sum.ran, sum.skipped, sum.output);
        if (sum.failed) rc = 1;
      }
      return rc;
    }
    if (*validate) {
      const Experiment x = load_experiment_file(val_config, schema, val_sets);
      std::cout << x.name << ": pipeline " << x.pipeline << ", " << x.datasets.size() << " datasets x " << x.attacks.size()
                << " attack settings";
      std::size_t combos = x.cells.size() / std::max<std::size_t>(1, x.datasets.size() * x.attacks.size());
      if (combos > 1) std::cout << " x " << combos << " parameter combinations";
      std::cout << " = " << x.cells.size() << " cells; output " << x.output << "\n";
      print_cost_estimate(std::cout, x, app.pipelines.at(x.pipeline), data_roots(root_flags, app.default_data_roots));
      if (val_params)
        for (const auto& sp : x.parameter_specs)
          std::cout << "  param " << sp.name << " = " << format_value(sp.fallback) << "  " << sp.doc << "\n";
      std::cout << "cell,cell_id,dataset,attack,param,strength,seed";
      for (const auto& n : x.swept_parameters) std::cout << "," << n;
      std::cout << "\n";
      for (const auto& c : x.cells) {
        const auto& a = x.attacks[c.attack];
        std::cout << c.index << "," << c.id << "," << x.datasets[c.dataset].name << "," << a.type << "," << a.param << ","
                  << a.strength << "," << c.seed;
        for (const auto& n : x.swept_parameters) std::cout << "," << format_value(c.parameters.at(n));
        std::cout << "\n";
      }
      return 0;
    }
  } catch (const ConfigError& e) {
    std::cerr << "config error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return exit_code;
}

}  // namespace engine
