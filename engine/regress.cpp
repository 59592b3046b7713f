#include "regress.hpp"

#include "csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace engine {

Direction column_direction(const std::string& c) {
  // The only place that knows what "better" means. Pipelines' columns: features (repeatability, umbilics
  // counts, Poincaré–Hopf residuals of eq. 8.9's index sum), distortion (rms/hausdorff in % of the
  // bounding-box diagonal), watermark and watermark_cho (ber, recovered, detected, the patches' agreement and
  // exactly read patches, Fig 8.15; the embedding's blind BER and its distortion mrms/hausdorff/max
  // displacement, Fig 8.16: a more visible mark is worse).
  static const std::set<std::string> higher = {"repeatability", "recovered", "detected", "agreement", "patches_exact"};
  static const std::set<std::string> lower = {"ber", "embed_ber", "rms_diag", "mrms_diag", "hausdorff_diag", "max_displacement_diag",
                                              "ph_residual_original", "ph_residual_attacked"};
  static const std::set<std::string> ignored = {"seconds"};
  static const std::set<std::string> identity = {"cell", "cell_id", "dataset", "attack", "param", "strength", "seed"};
  if (higher.count(c)) return Direction::higher_better;
  if (lower.count(c)) return Direction::lower_better;
  if (ignored.count(c)) return Direction::ignored;
  if (identity.count(c)) return Direction::identity;
  return Direction::unknown;
}

namespace {

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && std::isfinite(v);
}

std::string fmt(double x) {
  std::ostringstream os;
  os << std::setprecision(6) << x;
  return os.str();
}

// A table entry on a common scale: larger = more robust. Threshold tables (engine/tables.hpp) hold the
// largest passing strength, "<s0" (even the weakest tested setting failed), "OK" / "fail" for attacks
// without a sweep axis; for descending attacks (quantization: fewer bits is stronger) ">s0" and smaller = better.
struct Entry {
  bool known = false;
  double rank = 0;
};
Entry rank_entry(const std::string& s, bool descending) {
  double v = 0;
  if (s == "OK") return {true, 1};
  if (s == "fail") return {true, 0};
  if (!descending && s.size() > 1 && s[0] == '<' && parse_number(s.substr(1), v)) return {true, -1e300};
  if (descending && s.size() > 1 && s[0] == '>' && parse_number(s.substr(1), v)) return {true, -1e300};
  if (parse_number(s, v)) return {true, descending ? -v : v};
  return {};
}

// Attack types whose sweep runs downwards (the table's ThresholdTableOptions::descending); matched by the
// first word of the column label ("quantization (bits)").
bool descending_label(const std::string& label) {
  std::string first = label.substr(0, label.find(' '));
  std::transform(first.begin(), first.end(), first.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return first == "quantization";
}

Table load_cells(const std::string& dir) {
  const std::string path = (fs::path(dir) / "cells.csv").string();
  if (!fs::exists(path)) throw std::runtime_error(path + " does not exist (not a result folder?)");
  Table t = Table::load(path);
  if (t.column("cell_id") < 0 || t.column("status") < 0) throw std::runtime_error(path + " has no cell_id/status columns");
  return t;
}

std::string cell_label(const Table& t, const std::vector<std::string>& row) {
  auto get = [&](const char* c) {
    const int i = t.column(c);
    return i >= 0 && i < static_cast<int>(row.size()) ? row[i] : std::string();
  };
  std::string s = "cell " + get("cell") + " (" + get("dataset") + " / " + get("attack");
  if (!get("param").empty()) s += " " + get("param") + "=" + get("strength");
  // swept parameters: columns after the known ones that are neither results nor seconds are shown by
  // the caller through the identity check; here the id keeps the label unique
  return s + ", " + get("cell_id") + ")";
}

class Comparer {
 public:
  Comparer(const RegressOptions& o, RegressResult& r) : o_(o), r_(r) {}

  double tolerance(const std::string& col) const {
    auto it = o_.column_tolerance.find(col);
    return it == o_.column_tolerance.end() ? o_.tolerance : it->second;
  }
  double absolute(const std::string& col) const {
    auto it = o_.column_absolute.find(col);
    return it == o_.column_absolute.end() ? o_.absolute : it->second;
  }

  // One value of a cell. Numbers within tolerance are equal; known directions decide worse/better.
  void value(const std::string& where, const std::string& col, const std::string& a, const std::string& b) {
    const Direction d = column_direction(col);
    if (d == Direction::ignored || a == b) return;
    double x = 0, y = 0;
    const bool num = parse_number(a, x) && parse_number(b, y);
    if (num) {
      const double diff = std::abs(y - x);
      if (diff <= std::max(absolute(col), tolerance(col) * std::abs(x))) return;
      const double sev = diff / std::max(std::abs(x), 1e-12);
      RegressFinding f{where, col, a, b, sev};
      if (d == Direction::higher_better) (y > x ? r_.better : r_.worse).push_back(f);
      else if (d == Direction::lower_better) (y < x ? r_.better : r_.worse).push_back(f);
      else unknown(f);
      return;
    }
    RegressFinding f{where, col, a.empty() ? "(empty)" : a, b.empty() ? "(empty)" : b, 1.0};
    if (d == Direction::higher_better || d == Direction::lower_better) {
      // A metric that appears or vanishes: vanishing is worse (the cell no longer measures it).
      (b.empty() ? r_.worse : (a.empty() ? r_.better : r_.changed)).push_back(f);
      return;
    }
    unknown(f);
  }
  void unknown(const RegressFinding& f) { (o_.strict ? r_.worse : r_.changed).push_back(f); }

 private:
  const RegressOptions& o_;
  RegressResult& r_;
};

void compare_cells(const Table& A, const Table& B, const RegressOptions& o, RegressResult& r) {
  Comparer cmp(o, r);
  const int aid = A.column("cell_id"), bid = B.column("cell_id");
  const int ast = A.column("status"), bst = B.column("status"), aer = A.column("error"), ber = B.column("error");
  std::map<std::string, const std::vector<std::string>*> cur;
  for (const auto& row : B.rows)
    if (static_cast<int>(row.size()) == static_cast<int>(B.header.size())) cur[row[bid]] = &row;
  r.baseline_cells = A.rows.size();
  r.current_cells = cur.size();
  // Columns: those of the baseline, in its order; columns only in current are additions (reported once).
  for (const auto& h : A.header)
    if (B.column(h) < 0 && column_direction(h) != Direction::ignored) {
      RegressFinding f{"cells.csv", h, "column present", "column missing", 1.0};
      const Direction d = column_direction(h);
      if (d == Direction::higher_better || d == Direction::lower_better || o.strict) r.worse.push_back(f);
      else r.changed.push_back(f);
    }
  for (const auto& h : B.header)
    if (A.column(h) < 0) r.changed.push_back({"cells.csv", h, "(no column)", "new column", 0.0});
  // Match by cell_id; cells whose id changed (ids hash every parameter, so a changed default or a --set
  // renames every cell) are matched by their visible coordinates instead: dataset, attack, param,
  // strength and the swept parameters (dotted columns), the n-th such row of one folder with the n-th of
  // the other (two attack entries may share coordinates, e.g. subdivision loop and midpoint).
  std::vector<int> coord_a, coord_b;
  for (const char* c : {"dataset", "attack", "param", "strength"}) {
    coord_a.push_back(A.column(c));
    coord_b.push_back(B.column(c));
  }
  for (std::size_t i = 0; i < A.header.size(); ++i)
    if (A.header[i].find('.') != std::string::npos) {
      coord_a.push_back(static_cast<int>(i));
      coord_b.push_back(B.column(A.header[i]));
    }
  auto coords = [](const std::vector<std::string>& row, const std::vector<int>& cols) {
    std::string k;
    for (int c : cols) k += (c >= 0 && c < static_cast<int>(row.size()) ? row[c] : std::string("?")) + "\x1f";
    return k;
  };
  std::set<std::string> ids_a;
  for (const auto& row : A.rows)
    if (row.size() == A.header.size()) ids_a.insert(row[aid]);
  std::map<std::string, std::vector<const std::vector<std::string>*>> unmatched_b;  // coordinates → rows, in file order
  for (const auto& row : B.rows)
    if (row.size() == B.header.size() && !ids_a.count(row[bid])) unmatched_b[coords(row, coord_b)].push_back(&row);
  std::map<std::string, std::size_t> taken;
  std::set<std::string> seen;
  for (const auto& row : A.rows) {
    if (row.size() != A.header.size()) continue;
    const std::string& id = row[aid];
    const std::string where = cell_label(A, row);
    const std::vector<std::string>* match = nullptr;
    if (auto it = cur.find(id); it != cur.end()) {
      match = it->second;
    } else {
      const std::string k = coords(row, coord_a);
      auto u = unmatched_b.find(k);
      std::size_t& n = taken[k];
      if (u != unmatched_b.end() && n < u->second.size()) {
        match = u->second[n++];
        ++r.by_coordinates;
      }
    }
    if (!match) {
      ++r.missing;
      r.worse.push_back({where, "cell", row[ast], "missing", 1e300});
      continue;
    }
    seen.insert((*match)[bid]);
    const auto& nrow = *match;
    ++r.matched;
    const std::string& s0 = row[ast];
    const std::string& s1 = nrow[bst];
    if (s0 != s1) {
      const std::string e1 = ber >= 0 ? nrow[ber] : "";
      RegressFinding f{where, "status", s0, s1 + (e1.empty() ? "" : " (" + e1 + ")"), 1e299};
      (s0 == "ok" ? r.worse : (s1 == "ok" ? r.better : r.changed)).push_back(f);
      continue;  // values of a failed cell are empty: the status says it all
    }
    if (s0 != "ok") {
      if (aer >= 0 && ber >= 0 && row[aer] != nrow[ber]) r.changed.push_back({where, "error", row[aer], nrow[ber], 0.0});
      continue;
    }
    for (std::size_t c = 0; c < A.header.size(); ++c) {
      const std::string& h = A.header[c];
      // The cell index moves when a config grows; the id is checked by the matching above.
      if (h == "status" || h == "error" || h == "cell" || h == "cell_id") continue;
      const int j = B.column(h);
      if (j < 0) continue;
      cmp.value(where, h, row[c], nrow[j]);
    }
  }
  for (const auto& [id, row] : cur)
    if (!seen.count(id)) {
      ++r.added;
      r.changed.push_back({cell_label(B, *row), "cell", "(absent)", "added", 0.0});
    }
}

void compare_table(const std::string& name, const Table& A, const Table& B, const std::set<std::string>& key_columns,
                   const RegressOptions& o, RegressResult& r) {
  ++r.tables;
  std::vector<int> akeys, bkeys;
  std::vector<std::string> entries;
  for (std::size_t i = 0; i < A.header.size(); ++i) {
    if (i == 0 || key_columns.count(A.header[i])) {
      akeys.push_back(static_cast<int>(i));
      bkeys.push_back(B.column(A.header[i]));
    } else {
      entries.push_back(A.header[i]);
    }
  }
  auto key_of = [](const std::vector<std::string>& row, const std::vector<int>& cols) {
    std::string k;
    for (int c : cols) k += (k.empty() ? "" : " / ") + (c >= 0 && c < static_cast<int>(row.size()) ? row[c] : std::string("?"));
    return k;
  };
  std::map<std::string, const std::vector<std::string>*> cur;
  for (const auto& row : B.rows) cur[key_of(row, bkeys)] = &row;
  for (const auto& e : entries)
    if (B.column(e) < 0) r.worse.push_back({name, e, "column present", "column missing", 1e298});
  for (const auto& row : A.rows) {
    const std::string k = key_of(row, akeys);
    auto it = cur.find(k);
    if (it == cur.end()) {
      r.worse.push_back({name + " " + k, "row", "present", "missing", 1e298});
      continue;
    }
    for (const auto& e : entries) {
      const int i = A.column(e), j = B.column(e);
      if (j < 0 || i >= static_cast<int>(row.size()) || j >= static_cast<int>(it->second->size())) continue;
      const std::string& a = row[i];
      const std::string& b = (*it->second)[j];
      if (a == b) continue;
      const bool down = descending_label(e);
      const Entry ea = rank_entry(a, down), eb = rank_entry(b, down);
      RegressFinding f{name + " " + k, e, a.empty() ? "(empty)" : a, b.empty() ? "(empty)" : b, 0.0};
      if (ea.known && eb.known) {
        double x = 0, y = 0;
        const bool num = parse_number(a, x) && parse_number(b, y);
        if (num && std::abs(y - x) <= std::max(o.absolute, o.tolerance * std::abs(x))) continue;
        f.severity = num ? std::abs(y - x) / std::max(std::abs(x), 1e-12) : 1e297;
        if (eb.rank == ea.rank) r.changed.push_back(f);  // e.g. "<0.05" -> "<0.1": both below the tested range
        else (eb.rank < ea.rank ? r.worse : r.better).push_back(f);
      } else {
        (o.strict ? r.worse : r.changed).push_back(f);
      }
    }
  }
}

std::vector<std::string> table_names(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".csv" && e.path().filename() != "cells.csv")
      out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void print_section(std::ostream& os, const char* title, std::vector<RegressFinding> v, std::size_t show) {
  if (v.empty()) return;
  std::stable_sort(v.begin(), v.end(), [](const RegressFinding& a, const RegressFinding& b) { return a.severity > b.severity; });
  os << title << " (" << v.size() << "):\n";
  for (std::size_t i = 0; i < v.size() && i < show; ++i) {
    const auto& f = v[i];
    os << "  " << f.where << "  " << f.column << ": " << f.before << " -> " << f.after;
    double x = 0, y = 0;
    if (parse_number(f.before, x) && parse_number(f.after, y) && x != 0) os << "  (" << (y > x ? "+" : "") << fmt(100 * (y - x) / std::abs(x)) << " %)";
    os << "\n";
  }
  if (v.size() > show) os << "  ... and " << v.size() - show << " more\n";
}

// The result folders of a suite (`run` with several configs): subfolders holding a cells.csv, by name.
std::vector<std::string> suite_members(const std::string& dir) {
  std::vector<std::string> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_directory() && fs::exists(e.path() / "cells.csv")) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void add_prefixed(std::vector<RegressFinding>& to, std::vector<RegressFinding> from, const std::string& prefix) {
  for (auto& f : from) {
    f.where = prefix + f.where;
    to.push_back(std::move(f));
  }
}

}  // namespace

RegressResult compare_results(const std::string& baseline, const std::string& current, const RegressOptions& o) {
  RegressResult r;
  if (!fs::exists(fs::path(baseline) / "cells.csv") && !suite_members(baseline).empty()) {
    // A suite: every member folder of the baseline against the current one of the same name.
    const auto names_b = suite_members(current);
    for (const auto& n : suite_members(baseline)) {
      if (std::find(names_b.begin(), names_b.end(), n) == names_b.end()) {
        r.worse.push_back({n + "/", "result folder", "present", "missing", 1e300});
        continue;
      }
      RegressResult m = compare_results((fs::path(baseline) / n).string(), (fs::path(current) / n).string(), o);
      r.baseline_cells += m.baseline_cells;
      r.current_cells += m.current_cells;
      r.matched += m.matched;
      r.missing += m.missing;
      r.added += m.added;
      r.by_coordinates += m.by_coordinates;
      r.tables += m.tables;
      add_prefixed(r.worse, std::move(m.worse), n + "/");
      add_prefixed(r.better, std::move(m.better), n + "/");
      add_prefixed(r.changed, std::move(m.changed), n + "/");
    }
    for (const auto& n : names_b)
      if (!fs::exists(fs::path(baseline) / n / "cells.csv")) r.changed.push_back({n + "/", "result folder", "(absent)", "added", 0.0});
    return r;
  }
  const Table A = load_cells(baseline), B = load_cells(current);
  compare_cells(A, B, o, r);
  // Table rows are keyed by their first column (dataset) and any column that is also a column of cells.csv
  // (the swept parameters), the rest being entries.
  std::set<std::string> keys(A.header.begin(), A.header.end());
  const auto names_b = table_names(current);
  for (const auto& n : table_names(baseline)) {
    if (std::find(names_b.begin(), names_b.end(), n) == names_b.end()) {
      r.worse.push_back({n, "table", "present", "missing", 1e298});
      continue;
    }
    compare_table(n, Table::load((fs::path(baseline) / n).string()), Table::load((fs::path(current) / n).string()), keys, o, r);
  }
  return r;
}

int regress(const std::string& baseline, const std::string& current, const RegressOptions& o, std::ostream& os) {
  RegressResult r;
  try {
    r = compare_results(baseline, current, o);
  } catch (const std::exception& e) {
    os << "regress: " << e.what() << "\n";
    return 2;
  }
  os << "regress: baseline " << baseline << " (" << r.baseline_cells << " cells) vs current " << current << " ("
     << r.current_cells << " cells), relative tolerance " << fmt(o.tolerance);
  for (const auto& [c, t] : o.column_tolerance) os << ", " << c << " " << fmt(t);
  for (const auto& [c, t] : o.column_absolute) os << ", " << c << " within " << fmt(t);
  os << (o.strict ? ", strict" : "") << "\n";
  os << "cells: " << r.matched << " matched";
  if (r.by_coordinates) os << " (" << r.by_coordinates << " by dataset/attack/strength: their ids changed, so did a parameter)";
  os << ", " << r.missing << " missing, " << r.added << " added; tables: " << r.tables
     << " compared\n";
  os << "worse: " << r.worse.size() << ", better: " << r.better.size() << ", changed without a known direction: "
     << r.changed.size() << "\n";
  print_section(os, "WORSE", r.worse, o.show);
  print_section(os, "BETTER", r.better, o.show);
  print_section(os, "CHANGED", r.changed, o.show);
  os << (r.regression() ? "REGRESSION: " + std::to_string(r.worse.size()) + " entries worse beyond tolerance\n"
                        : std::string("no regression\n"));
  return r.regression() ? 1 : 0;
}

}  // namespace engine
