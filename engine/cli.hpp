#pragma once
// The generic command line: `run`, `validate` (and the hooks for an application's own subcommands).
// Exit codes: 0 all cells ok, 1 some cells failed, 2 usage or config error.
#include "pipeline.hpp"
#include "runner.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace engine {

struct Application {
  std::string name = "umbibatch";
  std::string description;
  Schema schema;                                   // dataset intake and attack schemas
  std::map<std::string, PipelineDecl> pipelines;   // by name
  std::vector<std::string> default_data_roots;     // searched after --data-root and UMBI_DATA
  // Adds the application's own subcommands; each callback returns the exit code through `exit_code`.
  std::function<void(CLI::App& cli, int& exit_code, std::vector<std::string>& data_roots)> add_commands;
};

// Parses argv and runs the chosen command; returns the process exit code.
int run_cli(Application& app, int argc, char** argv);

// Data roots: --data-root values, then UMBI_DATA (':'-separated), then the application's defaults.
std::vector<std::string> data_roots(const std::vector<std::string>& flags, const std::vector<std::string>& defaults);

}  // namespace engine
