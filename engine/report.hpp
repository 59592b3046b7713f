#pragma once
// `report`: a result folder turned into what goes into a paper — per attack, the feature metric
// (repeatability, or ber when present) and the distortion (rms_diag) against attack strength, one line per
// dataset; per swept stage parameter, the embedding's distortion (mrms_diag, hausdorff_diag) against it
// (Fig 8.16); as PNG and SVG drawn by gnuplot; and one HTML page with the robustness tables beside the
// chapter's Figs 8.14 / 8.15, the figures and their numbers.
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

struct ReportOptions {
  std::string output;              // folder for the page and figures; default <dir>/report
  std::string gnuplot = "gnuplot";  // executable (looked up on PATH)
  int width = 1200, height = 460;  // PNG size in pixels (SVG uses the same aspect)
  // Parameter name (the CSV's dotted column) → its meaning, for the titles of the Fig 8.16 figures. The
  // engine knows no parameter; the command line fills this from the application's pipelines.
  std::map<std::string, std::string> parameter_docs;
};

// Thrown when gnuplot cannot be run (the CLI maps it to exit code 2).
struct GnuplotMissing : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ReportSummary {
  std::string html;                  // path of index.html
  std::vector<std::string> figures;  // PNG paths (an SVG lies beside each)
  std::string metric;                // the feature metric plotted: "ber" or "repeatability" (or "" if neither)
};

// Builds <output>/index.html, one <attack>.png/.svg per swept attack type, one distortion_vs_<param>.png/.svg
// per numeric swept parameter when cells.csv has mrms_diag (hausdorff_diag beside it when present), and the
// gnuplot scripts and data that made them (data/<stem>.dat, .gp; kept, so a figure can be restyled by hand). Throws std::runtime_error when <dir>/cells.csv
// is missing, GnuplotMissing when gnuplot cannot be run.
ReportSummary make_report(const std::string& dir, const ReportOptions& o = {});

// make_report with messages on `log`; returns the exit code (0 ok, 2 no gnuplot or unreadable folder).
int report(const std::string& dir, const ReportOptions& o, std::ostream& log);

}  // namespace engine
