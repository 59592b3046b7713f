#include "tables.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>

namespace engine {

Table threshold_table(const Experiment& x, const std::vector<CellRecord>& records, const ThresholdTableOptions& o) {
  // Attack types in config order.
  std::vector<std::string> types;
  for (const auto& a : x.attacks)
    if (std::find(types.begin(), types.end(), a.type) == types.end() &&
        std::find(o.skip.begin(), o.skip.end(), a.type) == o.skip.end())
      types.push_back(a.type);
  Table t;
  t.header = {"dataset"};
  for (const auto& s : x.swept_parameters) t.header.push_back(s);
  for (const auto& ty : types) t.header.push_back(o.label ? o.label(ty) : ty);

  // Group: (dataset, swept values) → type → [(strength, pass)]. Several attack entries of one type (e.g.
  // with different fixed options) are pooled, which is what a table with one column per type can show.
  struct Key {
    std::size_t dataset;
    std::string swept;
    bool operator<(const Key& k) const { return std::tie(dataset, swept) < std::tie(k.dataset, k.swept); }
  };
  std::map<Key, std::vector<std::string>> swept_vals;
  std::map<Key, std::map<std::string, std::vector<std::pair<double, bool>>>> g;
  for (const auto& r : records) {
    const Cell& c = *r.cell;
    std::string sw;
    std::vector<std::string> vals;
    for (const auto& s : x.swept_parameters) {
      vals.push_back(format_value(c.parameters.at(s)));
      sw += vals.back() + "|";
    }
    const Key k{c.dataset, sw};
    swept_vals[k] = vals;
    const auto& a = x.attacks[c.attack];
    const bool pass = r.status == "ok" && o.passes(r);
    const double s = a.strength.empty() ? 0.0 : std::strtod(a.strength.c_str(), nullptr);
    g[k][a.type].emplace_back(s, pass);
  }
  for (auto& [k, by_type] : g) {
    std::vector<std::string> row = {x.datasets[k.dataset].name};
    for (const auto& v : swept_vals[k]) row.push_back(v);
    for (const auto& ty : types) {
      auto it = by_type.find(ty);
      if (it == by_type.end()) {
        row.push_back("");
        continue;
      }
      auto v = it->second;
      const bool down = o.descending && o.descending(ty);
      std::sort(v.begin(), v.end());
      if (down) std::reverse(v.begin(), v.end());
      bool has_axis = false;
      for (const auto& a : x.attacks)
        if (a.type == ty && !a.param.empty()) has_axis = true;
      if (!has_axis) {
        row.push_back(std::all_of(v.begin(), v.end(), [](auto& p) { return p.second; }) ? "OK" : "fail");
        continue;
      }
      std::string entry = (down ? ">" : "<") + format_number(v.front().first);
      for (std::size_t i = 0; i < v.size(); ++i) {
        // equal strengths (pooled entries) must all pass
        if (!v[i].second) break;
        if (i + 1 < v.size() && v[i + 1].first == v[i].first) continue;
        entry = format_number(v[i].first);
      }
      row.push_back(entry);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace engine
