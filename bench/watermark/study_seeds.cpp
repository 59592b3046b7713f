// study_seeds MESH [k=v...]: how stable the watermark's seeds (the detector's selection on its smoothed copy)
// are under re-sampling and mild attacks, on the unmarked mesh: per attack, the number of seeds, their score
// range, how many of the original's are found again (same type within `match` % of the diagonal) and how many
// are new. Keys: match=P (the distance, % of the diagonal; default 1) and those of study_options.hpp.
#include "study_options.hpp"
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "watermark/watermark.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace umbi;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: study_seeds MESH [k=v...]\n");
    return 2;
  }
  watermark::WatermarkOptions o;
  double match = 1.0;
  std::vector<std::string> rest;
  if (!study::parse_arguments(argc, argv, 2, o, rest, [&](const std::string& k, double v) { return k == "match" && (match = v, true); }))
    return 2;
  if (!rest.empty()) {
    std::fprintf(stderr, "unexpected argument %s\n", rest.front().c_str());
    return 2;
  }
  const Mesh m0 = load_mesh(argv[1]).mesh;
  const double diag = bbox_diagonal(m0);
  const auto ref = watermark::sync_seeds(m0, o);
  const auto describe = [&](const char* what, const std::vector<umbilics::Umbilic>& s) {
    int lo = 99, hi = 0;
    for (const auto& u : s) lo = std::min(lo, u.score), hi = std::max(hi, u.score);
    // Same type within the matching distance.
    const auto in = [&](const umbilics::Umbilic& u, const std::vector<umbilics::Umbilic>& set) {
      return std::any_of(set.begin(), set.end(), [&](const umbilics::Umbilic& r) {
        return u.wedge == r.wedge && (u.position - r.position).norm() <= match * 0.01 * diag;
      });
    };
    const auto found = std::count_if(ref.begin(), ref.end(), [&](const umbilics::Umbilic& r) { return in(r, s); });
    const auto fresh = std::count_if(s.begin(), s.end(), [&](const umbilics::Umbilic& u) { return !in(u, ref); });
    std::printf("%-18s seeds %3zu  scores %d..%d  found again %2td of %zu  new %2td\n", what, s.size(), lo, hi, found, ref.size(), fresh);
    std::fflush(stdout);
  };
  describe("original", ref);
  struct A { const char* type; double s; };
  const A cases[] = {{"noise", 0.02}, {"smoothing", 2}, {"decimation", 5}, {"decimation", 10}, {"decimation", 30},
                     {"subdivision", 1}, {"cropping", 1}};
  for (const auto& c : cases) {
    attacks::AttackOptions a;
    a.type = c.type;
    a.strength = c.s;
    const Mesh m1 = attacks::apply_attack(m0, a, 11).mesh;
    char name[64];
    std::snprintf(name, sizeof name, "%s %g", c.type, c.s);
    describe(name, watermark::sync_seeds(m1, o));
  }
  return 0;
}
