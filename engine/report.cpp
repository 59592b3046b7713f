#include "report.hpp"

#include "csv.hpp"
#include "params.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace engine {

namespace {

// How an attack type's sweep axis is drawn: its label with the unit, and whether the axis runs downwards
// (fewer quantization bits is the stronger attack, so the axis is reversed to keep "stronger" rightwards).
struct Axis {
  std::string label;
  bool reverse = false;
  bool zero_is_none = false;  // strength 0 is the unattacked mesh: the `none` cell anchors the curve there
};
Axis attack_axis(const std::string& type, const std::string& param) {
  if (type == "noise") return {"noise amplitude (% of the bounding-box diagonal)", false, true};
  if (type == "smoothing") return {"Laplacian smoothing (iterations)", false, true};
  if (type == "decimation") return {"decimation (% of the vertices removed)", false, true};
  if (type == "subdivision") return {"subdivision (iterations)", false, true};
  if (type == "cropping") return {"cropping (% of the surface area removed)", false, true};
  if (type == "quantization") return {"quantization (bits per coordinate; fewer = stronger)", true};
  return {type + " (" + param + ")"};
}

struct Metric {
  std::string column, label, yrange;
  std::string key = "bottom left";  // legend corner: where the curves are not (metrics fall, distortion rises)
};
Metric metric_of(const std::string& c) {
  // BER: up to at least chance (0.5); further when a cell reads worse than chance (0.56 happens today).
  if (c == "ber") return {c, "bit error rate", "[0:0.55<*]"};
  if (c == "repeatability") return {c, "repeatability (fraction of umbilics re-found)", "[0:1.05]"};
  if (c == "rms_diag") return {c, "RMS distance (% of bbox diagonal)", "[0:*]", "top left"};
  if (c == "mrms_diag") return {c, "MRMS distance (% of bbox diagonal)", "[0:*]", "top left"};
  if (c == "hausdorff_diag") return {c, "Hausdorff distance (% of bbox diagonal)", "[0:*]", "top left"};
  return {c, c, "[*:*]"};
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '<') o += "&lt;";
    else if (ch == '>') o += "&gt;";
    else if (ch == '&') o += "&amp;";
    else if (ch == '"') o += "&quot;";
    else o += ch;
  }
  return o;
}

// gnuplot string literal (single quotes; a quote is doubled).
std::string gq(const std::string& s) {
  std::string o = "'";
  for (char ch : s) o += ch == '\'' ? std::string("''") : std::string(1, ch);
  return o + "'";
}

std::string sh(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

int run_shell(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  if (st == -1) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string html_table(const Table& t, const std::string& caption) {
  std::ostringstream os;
  os << "<table><caption>" << html_escape(caption) << "</caption><tr>";
  for (const auto& h : t.header) os << "<th>" << html_escape(h) << "</th>";
  os << "</tr>\n";
  for (const auto& r : t.rows) {
    os << "<tr>";
    for (std::size_t i = 0; i < t.header.size(); ++i) os << "<td>" << html_escape(i < r.size() ? r[i] : "") << "</td>";
    os << "</tr>\n";
  }
  os << "</table>\n";
  return os.str();
}

// The chapter's own robustness tables, to set beside ours.
Table paper_fig8_14() {
  Table t;
  t.header = {"model", "noise", "smoothing", "decimation", "RST", "subdivision"};
  t.rows = {{"Bunny", "0.25 %", "130", "15 %", "OK", "1"},
            {"Horse", "0.1 %", "100", "13 %", "OK", "1"},
            {"Head", "0.15 %", "20", "20 %", "OK", "1"}};
  return t;
}
Table paper_fig8_15() {
  Table t;
  t.header = {"model", "noise", "smoothing", "decimation", "subdivision"};
  t.rows = {{"Bunny", "0.15 %", "20", "14 %", "1"}, {"Horse", "0.05 %", "20", "10 %", "1"}, {"Head", "0.05 %", "10", "15 %", "1"}};
  return t;
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

std::string safe_name(const std::string& s) {
  std::string o;
  for (char ch : s) o += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return o;
}

// A parameter's meaning cut to an axis label: up to the first ':' or ';', and before an unclosed '(' (the
// docs read "first watermarked eigenvector (the lowest carry the shape; ...)", "margin: the median ...").
std::string short_meaning(const std::string& doc) {
  std::string m = doc.substr(0, doc.find_first_of(":;"));
  if (const auto open = m.rfind('('); open != std::string::npos && m.find(')', open) == std::string::npos) m = m.substr(0, open);
  while (!m.empty() && m.back() == ' ') m.pop_back();
  return m.size() > 45 ? "" : m;
}

// Points of one line: x → the panels' values of every cell at that x (a point is their mean, e.g. over two
// attack schemes sharing a strength, or over the attacks of one embedding).
using Points = std::map<double, std::vector<std::vector<double>>>;
double mean_of(const std::vector<std::vector<double>>& cells, std::size_t panel) {
  double sum = 0;
  for (const auto& v : cells) sum += v[panel];
  return sum / static_cast<double>(cells.size());
}

// One figure: a panel per metric side by side, a line per series, all against one x axis.
struct Figure {
  std::string stem;     // file name without extension
  std::string title;    // above the panels
  std::string xcolumn;  // name of x in the data file's header
  Axis x;
  std::string key;      // gnuplot key settings for every panel; "" = a boxed legend in each metric's own corner
  std::vector<Metric> panels;
  std::vector<std::pair<std::string, const Points*>> series;  // legend title, points (in legend order)
};

// Writes <out>/data/<stem>.dat and .gp (kept, so a figure can be restyled by hand) and draws <out>/<stem>.png
// and .svg with gnuplot; returns the PNG's path. Throws std::runtime_error with gnuplot's log when it fails.
std::string draw(const Figure& f, const std::string& out, const ReportOptions& o, bool cairo) {
  const std::string dat = (fs::path(out) / "data" / (f.stem + ".dat")).string();
  std::ostringstream d;
  for (const auto& [name, pts] : f.series) {
    d << "# " << name << "\n# " << f.xcolumn;
    for (const auto& m : f.panels) d << " " << m.column;
    d << "\n";
    for (const auto& [x, cells] : *pts) {
      d << x;
      for (std::size_t k = 0; k < f.panels.size(); ++k) d << " " << mean_of(cells, k);
      d << "\n";
    }
    d << "\n\n";
  }
  write_file_atomic(dat, d.str());
  std::ostringstream body;
  std::string title, comment;  // lines of the title joined by gnuplot's string concatenation with "\n"
  for (std::size_t a = 0; a <= f.title.size();) {
    const std::size_t b = std::min(f.title.find('\n', a), f.title.size());
    title += (a ? ".\"\\n\"." : "") + gq(f.title.substr(a, b - a));
    comment += (a ? " - " : "") + f.title.substr(a, b - a);
    a = b + 1;
  }
  body << "set multiplot layout 1," << f.panels.size() << " title " << title << " font ',14'\n";
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    const auto& m = f.panels[k];
    body << "set xlabel " << gq(f.x.label) << "\nset ylabel " << gq(m.label) << "\n"
         << "set yrange " << m.yrange << "\nset xrange [*:*]" << (f.x.reverse ? " reverse" : " noreverse") << "\n"
         << "set grid\nset key " << (f.key.empty() ? m.key + " Left reverse box opaque" : f.key) << "\n"
         << "set offsets graph 0.03, graph 0.03, 0, 0\nplot ";
    for (std::size_t i = 0; i < f.series.size(); ++i)
      body << (i ? ", \\\n     " : "") << gq(dat) << " index " << i << " using 1:" << k + 2 << " with linespoints lw 2 pt "
           << 5 + 2 * static_cast<int>(i % 4) << " ps 1.2 title " << gq(f.series[i].first);
    body << "\n";
  }
  body << "unset multiplot\n";
  const std::string png = (fs::path(out) / (f.stem + ".png")).string(), svg = (fs::path(out) / (f.stem + ".svg")).string();
  std::ostringstream gp;
  gp << "# " << comment << "; written by umbibatch report from " << dat << "\n";
  gp << "set encoding utf8\n";
  gp << "set terminal " << (cairo ? "pngcairo enhanced font 'Sans,11'" : "png") << " size " << o.width << "," << o.height << "\n";
  gp << "set output " << gq(png) << "\n" << body.str() << "set output\n";
  gp << "set terminal svg enhanced font 'Sans,11' size " << o.width << "," << o.height << " background rgb 'white'\n";
  gp << "set output " << gq(svg) << "\n" << body.str() << "set output\n";
  const std::string script = (fs::path(out) / "data" / (f.stem + ".gp")).string();
  write_file_atomic(script, gp.str());
  const std::string log = (fs::path(out) / "data" / (f.stem + ".log")).string();
  if (run_shell(sh(o.gnuplot) + " " + sh(script) + " >" + sh(log) + " 2>&1") != 0)
    throw std::runtime_error("gnuplot failed on " + script + ": " + read_file(log));
  return png;
}

// A mean as the page shows it: 4 significant digits (the CSVs keep 10).
std::string shown(double x) {
  std::ostringstream v;
  v << std::setprecision(4) << x;
  return v.str();
}

// The numbers of a figure as a table: one row per (series, x), the panels' means as columns.
Table figure_table(const Figure& f) {
  Table t;
  t.header = {"series", f.xcolumn};
  for (const auto& m : f.panels) t.header.push_back(m.label);
  for (const auto& [name, pts] : f.series)
    for (const auto& [x, cells] : *pts) {
      std::vector<std::string> row = {name, format_number(x)};
      for (std::size_t k = 0; k < f.panels.size(); ++k) row.push_back(shown(mean_of(cells, k)));
      t.rows.push_back(std::move(row));
    }
  return t;
}

}  // namespace

ReportSummary make_report(const std::string& dir, const ReportOptions& o) {
  const std::string csv = (fs::path(dir) / "cells.csv").string();
  if (!fs::exists(csv)) throw std::runtime_error(csv + " does not exist (not a result folder?)");
  const Table t = Table::load(csv);
  const int c_ds = t.column("dataset"), c_at = t.column("attack"), c_pa = t.column("param"), c_st = t.column("strength"),
            c_status = t.column("status");
  if (c_ds < 0 || c_at < 0 || c_st < 0 || c_status < 0) throw std::runtime_error(csv + " lacks dataset/attack/strength/status columns");

  // gnuplot first: a missing plotter is the one error that should not leave a half-made page behind.
  if (run_shell(sh(o.gnuplot) + " -e 'exit' >/dev/null 2>&1") != 0)
    throw GnuplotMissing("cannot run '" + o.gnuplot + "' (install it: apt-get install gnuplot-nox)");
  const bool cairo = run_shell(sh(o.gnuplot) + " -e 'set terminal pngcairo' >/dev/null 2>&1") == 0;

  ReportSummary s;
  const std::string out = o.output.empty() ? (fs::path(dir) / "report").string() : o.output;
  fs::create_directories(fs::path(out) / "data");
  if (t.column("ber") >= 0) s.metric = "ber";
  else if (t.column("repeatability") >= 0) s.metric = "repeatability";
  std::vector<Metric> panels;
  if (!s.metric.empty()) panels.push_back(metric_of(s.metric));
  if (t.column("rms_diag") >= 0) panels.push_back(metric_of("rms_diag"));

  // Series: dataset plus the swept stage parameters (dotted column names, e.g. umbilics.match).
  std::vector<int> swept;
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i].find('.') != std::string::npos) swept.push_back(static_cast<int>(i));
  auto series_of = [&](const std::vector<std::string>& r) {
    std::string k = r[c_ds];
    for (int i : swept) k += " " + t.header[i] + "=" + r[i];
    return k;
  };
  std::vector<std::string> series_order, types;
  std::map<std::string, std::string> param_of;
  // type → series → strength → values per panel (mean over cells sharing a strength, e.g. two schemes)
  std::map<std::string, std::map<std::string, std::map<double, std::vector<std::vector<double>>>>> data;
  // unswept attacks (rst, reorder, none): type → series → metric values
  std::map<std::string, std::map<std::string, std::vector<double>>> flat;
  std::map<std::string, std::vector<std::vector<double>>> unattacked;  // series → values of its `none` cells
  std::size_t ok = 0, failed = 0;
  for (const auto& r : t.rows) {
    if (r.size() != t.header.size()) continue;
    (r[c_status] == "ok" ? ok : failed)++;
    const std::string& ty = r[c_at];
    const std::string se = series_of(r);
    if (std::find(series_order.begin(), series_order.end(), se) == series_order.end()) series_order.push_back(se);
    if (std::find(types.begin(), types.end(), ty) == types.end()) types.push_back(ty);
    if (r[c_status] != "ok") continue;  // failed cells are gaps, not zeros
    std::vector<double> vals;
    bool all = true;
    for (const auto& m : panels) {
      double v = 0;
      all = all && parse_double(r[t.column(m.column)], v);
      vals.push_back(v);
    }
    if (!all) continue;
    const std::string pa = c_pa >= 0 ? r[c_pa] : "";
    double x = 0;
    if (!pa.empty() && parse_double(r[c_st], x)) {
      param_of[ty] = pa;
      data[ty][se][x].push_back(vals);
    } else if (!vals.empty()) {
      flat[ty][se].push_back(vals.front());
      if (ty == "none") unattacked[se].push_back(vals);
    }
  }
  for (auto& [ty, by_series] : data)
    if (attack_axis(ty, param_of[ty]).zero_is_none)
      for (auto& [se, pts] : by_series)
        if (unattacked.count(se) && !pts.count(0.0)) pts[0.0] = unattacked[se];

  // One figure per swept attack type: left the feature metric, right the distortion.
  std::vector<std::pair<std::string, std::string>> figures;  // type, file stem
  for (const auto& ty : types) {
    auto it = data.find(ty);
    if (it == data.end() || panels.empty()) continue;
    Figure f{.stem = safe_name(ty), .title = "attack: " + ty, .xcolumn = "strength", .x = attack_axis(ty, param_of[ty]),
             .key = "", .panels = panels, .series = {}};
    for (const auto& se : series_order)
      if (auto js = it->second.find(se); js != it->second.end()) f.series.emplace_back(se, &js->second);
    s.figures.push_back(draw(f, out, o, cairo));
    figures.emplace_back(ty, f.stem);
  }

  // Fig 8.16: the embedding's distortion against each swept (numeric) stage parameter, one line per dataset
  // and value of the other swept parameters. The distortion of an embedding is the same under every attack,
  // so the unattacked (`none`) cells are used when there are any; otherwise a point is the mean over attacks.
  std::vector<Metric> distortion;
  for (const char* c : {"mrms_diag", "hausdorff_diag"})
    if (t.column(c) >= 0) distortion.push_back(metric_of(c));
  const bool has_none = std::any_of(t.rows.begin(), t.rows.end(), [&](const auto& r) {
    return r.size() == t.header.size() && r[c_status] == "ok" && r[c_at] == "none";
  });
  std::vector<std::pair<Figure, std::string>> sweeps;  // figure, the parameter's meaning
  std::map<std::string, Points> sweep_points;          // "<param>\x1f<series>" → points (owned here)
  // Only a pipeline writing the embedding's MRMS (the watermarks) has one to plot; `distortion` measures attacks.
  for (int p : t.column("mrms_diag") >= 0 ? swept : std::vector<int>{}) {
    const std::string& name = t.header[p];
    std::vector<std::string> order;
    bool numeric = true;
    for (const auto& r : t.rows) {
      if (r.size() != t.header.size() || r[c_status] != "ok" || (has_none && r[c_at] != "none")) continue;
      double x = 0;
      std::vector<double> vals;
      bool all = parse_double(r[p], x);
      numeric = numeric && all;
      for (const auto& m : distortion) {
        double v = 0;
        all = all && parse_double(r[t.column(m.column)], v);
        vals.push_back(v);
      }
      if (!all) continue;
      std::string se = r[c_ds];
      for (int q : swept)
        if (q != p) se += " " + t.header[q] + "=" + r[q];
      if (std::find(order.begin(), order.end(), se) == order.end()) order.push_back(se);
      sweep_points[name + "\x1f" + se][x].push_back(vals);
    }
    if (!numeric || order.empty()) continue;
    const auto doc = o.parameter_docs.find(name);
    const std::string meaning = doc == o.parameter_docs.end() ? "" : doc->second, brief = short_meaning(meaning);
    // The whole meaning goes under the title (cut to what fits the width); the legend goes below the panels,
    // since the lines may fall (the band) or rise (the margin) and any corner may hold them (unboxed: gnuplot
    // 5.4 draws a box below over the x label).
    std::string title = "embedding distortion against " + name;
    if (!meaning.empty()) title += "\n" + (meaning.size() > 120 ? meaning.substr(0, 117) + "..." : meaning);
    Figure f{.stem = "distortion_vs_" + safe_name(name), .title = title, .xcolumn = name,
             .x = {brief.empty() ? name : name + " (" + brief + ")"}, .key = "below Left reverse", .panels = distortion, .series = {}};
    for (const auto& se : order) f.series.emplace_back(se, &sweep_points[name + "\x1f" + se]);
    s.figures.push_back(draw(f, out, o, cairo));
    sweeps.emplace_back(std::move(f), meaning);
  }

  // The page.
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>umbibatch report: " << html_escape(dir) << "</title>\n"
    << "<style>body{font-family:sans-serif;max-width:1250px;margin:2em auto;color:#222}"
       "table{border-collapse:collapse;margin:0.5em 1.5em 1em 0}caption{font-weight:bold;text-align:left;padding:4px 0}"
       "td,th{border:1px solid #bbb;padding:3px 8px;text-align:center}th{background:#eee}"
       ".row{display:flex;flex-wrap:wrap;align-items:flex-start}img{max-width:100%;border:1px solid #ddd}</style></head><body>\n";
  h << "<h1>Robustness report</h1>\n<p>Result folder <code>" << html_escape(fs::absolute(dir).string()) << "</code>: " << t.rows.size()
    << " cells, " << ok << " ok, " << failed << " failed.";
  if (!s.metric.empty()) h << " Feature metric: <b>" << s.metric << "</b>.";
  h << "</p>\n<h2>Robustness tables</h2>\n";
  h << "<p>Each entry is the largest attack strength up to which the metric stays above its threshold (\"&lt;s\": even the "
       "weakest tested setting fails; OK/fail for attacks without a strength).</p>\n";
  std::vector<std::string> tables;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".csv" && e.path().filename() != "cells.csv")
      tables.push_back(e.path().filename().string());
  std::sort(tables.begin(), tables.end());
  if (tables.empty()) h << "<p>(this folder holds no summary tables)</p>\n";
  for (const auto& n : tables) {
    h << "<div class='row'>" << html_table(Table::load((fs::path(dir) / n).string()), n + " (this run)");
    if (n == "fig8_14.csv") h << html_table(paper_fig8_14(), "Fig 8.14 of the chapter (umbilics robustness)");
    if (n == "fig8_15.csv") h << html_table(paper_fig8_15(), "Fig 8.15 of the chapter (watermark robustness)");
    h << "</div>\n";
  }
  if (!flat.empty() && !s.metric.empty()) {
    Table ft;
    ft.header = {"series"};
    for (const auto& [ty, m] : flat) ft.header.push_back(ty);
    for (const auto& se : series_order) {
      std::vector<std::string> row = {se};
      for (const auto& [ty, m] : flat) {
        auto it = m.find(se);
        if (it == m.end()) {
          row.push_back("");
          continue;
        }
        double sum = 0;
        for (double v : it->second) sum += v;
        row.push_back(shown(sum / static_cast<double>(it->second.size())));
      }
      ft.rows.push_back(row);
    }
    h << "<h2>Attacks without a strength</h2>\n" << html_table(ft, s.metric + " per dataset");
  }
  h << "<h2>Figures</h2>\n";
  if (figures.empty()) h << "<p>(no swept attack with " << (panels.empty() ? "a plottable metric" : "ok cells") << ")</p>\n";
  for (const auto& [ty, stem] : figures)
    h << "<h3>" << html_escape(ty) << "</h3>\n<p><a href='" << stem << ".svg'><img src='" << stem << ".png' alt='" << html_escape(ty)
      << "'></a><br><small>" << (s.metric.empty() ? "" : s.metric + " (left) and ")
      << "RMS distortion (right) against strength, one line per dataset; "
      << (attack_axis(ty, param_of[ty]).zero_is_none ? "strength 0 is the unattacked mesh (the <code>none</code> cell); " : "")
      << "points are means over cells sharing a strength; failed cells are left out. <a href='"
      << stem << ".svg'>SVG</a>, <a href='data/" << stem << ".dat'>data</a>, <a href='data/" << stem << ".gp'>gnuplot script</a>.</small></p>\n";
  if (!sweeps.empty()) h << "<h2>Distortion against the swept parameters (Fig 8.16)</h2>\n";
  for (const auto& [f, meaning] : sweeps)
    h << "<h3>" << html_escape(f.xcolumn) << "</h3>\n<p><a href='" << f.stem << ".svg'><img src='" << f.stem << ".png' alt='"
      << html_escape("distortion against " + f.xcolumn) << "'></a><br><small>" << html_escape(meaning.empty() ? f.xcolumn : f.xcolumn + ": " + meaning)
      << ". The embedding's MRMS and Hausdorff distance to the original, in % of its bounding-box diagonal, one line per "
         "dataset and value of the other swept parameters; "
      << (has_none ? "unattacked cells" : "means over the attacks") << ", failed cells left out. <a href='" << f.stem
      << ".svg'>SVG</a>, <a href='data/" << f.stem << ".dat'>data</a>, <a href='data/" << f.stem << ".gp'>gnuplot script</a>.</small></p>\n"
      << html_table(figure_table(f), "distortion against " + f.xcolumn);
  h << "</body></html>\n";
  s.html = (fs::path(out) / "index.html").string();
  write_file_atomic(s.html, h.str());
  return s;
}

int report(const std::string& dir, const ReportOptions& o, std::ostream& log) {
  try {
    const auto s = make_report(dir, o);
    log << "report: " << s.figures.size() << " figures (PNG + SVG) and " << s.html << "\n";
    return 0;
  } catch (const std::exception& e) {
    log << "report: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace engine
