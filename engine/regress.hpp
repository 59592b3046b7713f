#pragma once
// Nightly regression: two result folders compared cell by cell (cells.csv, matched by cell_id) and table by
// table (every other *.csv, e.g. fig8_14.csv), with a readable report of what got worse and what got better.
#include <cstddef>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace engine {

// Which way a column is better. The one table of column directions: add a pipeline's new metric here.
enum class Direction {
  higher_better,  // repeatability, recovered, detected, agreement, patches_exact
  lower_better,   // ber, embed_ber, rms_diag, mrms_diag, hausdorff_diag, max_displacement_diag, ph_residual_*
  ignored,        // seconds (wall time is not a result)
  identity,       // cell, dataset, attack, param, strength, seed, ...: must match, else "changed"
  unknown,        // any other column: a change is reported, and is a regression only with `strict`
};
Direction column_direction(const std::string& column);

struct RegressOptions {
  // A numeric value counts as changed when |new - old| > max(absolute, tolerance * |old|). The default is
  // reproducibility: the same code and config give the same digits (format_number keeps 10 of them).
  double tolerance = 1e-6;                    // relative, e.g. 0.05 = 5 %
  double absolute = 1e-12;                    // absolute floor, in the column's own unit
  std::map<std::string, double> column_tolerance;  // per-column relative tolerance (overrides `tolerance`)
  // Per-column absolute floor (overrides `absolute`), for quantized metrics: a BER moves in steps of one bit
  // of the payload (1/64), where a relative tolerance means nothing near 0.
  std::map<std::string, double> column_absolute;
  bool strict = false;                        // changes in unknown columns and tables count as regressions
  std::size_t show = 15;                      // worst entries listed per section of the report
};

struct RegressFinding {
  std::string where;   // "cell 12 (ellipsoid / noise strength=0.1)" or "fig8_14.csv Bunny / noise (% diag)"
  std::string column;  // column or table entry
  std::string before, after;
  double severity = 0;  // relative size of the change, for ordering (larger first)
};

struct RegressResult {
  std::size_t baseline_cells = 0, current_cells = 0, matched = 0, missing = 0, added = 0;
  std::size_t by_coordinates = 0;  // matched cells whose cell_id differs (a parameter changed)
  std::size_t tables = 0;  // tables compared
  std::vector<RegressFinding> worse, better, changed;
  bool regression() const { return !worse.empty(); }
};

// Compares folder `current` against folder `baseline` (each holding cells.csv and maybe tables; or a suite:
// subfolders that do, e.g. nightly/features and nightly/watermark, compared by name, a missing one a regression). Regressions:
// a known column worse beyond tolerance, ok → failed, a baseline cell or table row missing in current, a
// table entry weaker ("OK" → "fail", a smaller largest-passing strength; "<s0" is the weakest), and with
// `strict` any change. Throws std::runtime_error when a folder has no readable cells.csv.
RegressResult compare_results(const std::string& baseline, const std::string& current, const RegressOptions& o);

// compare_results plus a readable report (counts, then the worst entries with old → new). Returns the exit
// code: 1 on a regression beyond tolerance, 0 otherwise, 2 when a folder cannot be read.
int regress(const std::string& baseline, const std::string& current, const RegressOptions& o, std::ostream& report);

}  // namespace engine
