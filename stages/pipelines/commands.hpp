#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace umbi::app {
// attack, info (and, as the stages land, umbilics, partition, embed, detect).
void add_geometry_commands(CLI::App& cli, int& exit_code, std::vector<std::string>& data_roots);
}  // namespace umbi::app
