#pragma once
// Robustness tables in the shape of the chapter's Figs 8.14 / 8.15: one row per dataset (and per value of
// the swept stage parameters), one column per attack type, each entry the largest attack strength up to
// which a cell predicate holds without interruption.
#include "csv.hpp"
#include "pipeline.hpp"

#include <functional>
#include <string>
#include <vector>

namespace engine {

struct ThresholdTableOptions {
  // Does this (ok) cell pass? Failed cells never pass.
  std::function<bool(const CellRecord&)> passes;
  // Column label for an attack type (e.g. "noise (% diag)"); default: the type.
  std::function<std::string(const std::string& type)> label;
  // Attack types left out of the table (e.g. "none", which is the baseline, not a column).
  std::vector<std::string> skip = {"none"};
  // Types whose attack grows as the sweep value falls (quantization: fewer bits is stronger). For them the
  // scan runs from the largest value down, the entry is the smallest value that still passes, and ">s0"
  // says the weakest tested setting already failed.
  std::function<bool(const std::string& type)> descending;
};

// Entry per (row, attack type): strengths sorted ascending; the entry is the last strength before the first
// one that fails ("stays above the threshold"), "<s0" when the smallest tested s0 already fails, and for
// attacks without a sweep axis (rst, reorder) "OK" or "fail". Rows: datasets in config order × combinations
// of swept parameters (one column each, before the attack columns).
Table threshold_table(const Experiment& x, const std::vector<CellRecord>& records, const ThresholdTableOptions& o);

}  // namespace engine
