// Selection tuning driver (Fig 8.14 repeatability under moderate attacks), beside bench_umbilics.
//
//   tune_selection [--cache DIR] [--mesh FILE]... [--variants all|default] [--sample-spacing S]
//
// For each mesh (default: bunny00, horse, max-planck-remesh10k) and each attack of a fixed moderate set, the
// per-scale detection (15 scales → filter → detect) is computed once with the default UmbilicsOptions and cached
// in --cache DIR (binary, keyed by file name and attack; delete the directory after changing the estimator,
// the filter or the detection). Then every selection variant (SelectOptions) is evaluated in process: the
// number of selected points on the original and, per attack, the repeatability (fraction of the original's
// selected points found again with the same type within the matching distance, as the `features` pipeline
// measures it). The ellipsoid cases of the tests (exactly four umbilics) are checked per variant too.
#include "umbilics/umbilics.hpp"

#include "../proc_stats.hpp"
#include "attacks/attacks.hpp"
#include "mesh/fairing.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "synthetic/synthetic.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <ctime>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace umbi;
namespace um = umbi::umbilics;

namespace {

struct AttackCase {
  const char* type;
  double strength;
};
const AttackCase kAttacks[] = {{"noise", 0.05},      {"noise", 0.1},     {"noise", 0.15},  {"noise", 0.25},
                               {"smoothing", 10},    {"smoothing", 30},  {"decimation", 15}, {"decimation", 30},
                               {"subdivision", 1},   {"quantization", 10}, {"cropping", 5}};

template <class T>
void put(std::ostream& o, const T& x) {
  o.write(reinterpret_cast<const char*>(&x), sizeof x);
}
template <class T>
void get(std::istream& i, T& x) {
  i.read(reinterpret_cast<char*>(&x), sizeof x);
}

void save(const std::string& path, const std::vector<um::ScaleUmbilics>& sc) {
  std::ofstream o(path, std::ios::binary);
  put(o, sc.size());
  for (const auto& s : sc) {
    put(o, s.radius_percent);
    put(o, s.residual);
    put(o, s.simplified.size());
    for (const auto& u : s.simplified) {
      put(o, u.position);
      put(o, u.triangle);
      put(o, u.barycentric);
      put(o, u.wedge);
      for (double x : {u.kappa, u.a, u.b, u.c, u.d, u.delta, u.H}) put(o, x);
    }
  }
}
bool load(const std::string& path, std::vector<um::ScaleUmbilics>& sc) {
  std::ifstream i(path, std::ios::binary);
  if (!i) return false;
  std::size_t n = 0;
  get(i, n);
  sc.assign(n, {});
  for (auto& s : sc) {
    get(i, s.radius_percent);
    get(i, s.residual);
    std::size_t k = 0;
    get(i, k);
    s.simplified.resize(k);
    for (auto& u : s.simplified) {
      get(i, u.position);
      get(i, u.triangle);
      get(i, u.barycentric);
      get(i, u.wedge);
      for (double* x : {&u.kappa, &u.a, &u.b, &u.c, &u.d, &u.delta, &u.H}) get(i, *x);
      (u.wedge ? s.wedges : s.trisectors)++;
    }
  }
  return static_cast<bool>(i);
}

struct Prepared {
  std::string label;
  Mesh mesh;
  std::vector<um::ScaleUmbilics> scales;
};

// --fair W: every mesh (original and attacked) is faired (mesh/fairing.hpp, wavelength W % of the diagonal)
// before the detection, as UmbilicsOptions::fairing does.
double g_fair = 0;
// --sample-spacing S: curvature::SamplingOptions::spacing of the estimation (0 = exact at every vertex).
double g_spacing = curvature::SamplingOptions{}.spacing;

Prepared prepare(const std::string& cache, const std::string& label, Mesh m) {
  if (g_fair > 0) {
    FairingOptions fo;
    fo.wavelength_percent = g_fair;
    m = implicit_fairing(m, fo);
  }
  Prepared p{label, std::move(m), {}};
  const std::string path = cache + "/" + label + ".bin";
  if (load(path, p.scales)) return p;
  const double t0 = bench::now();
  um::UmbilicsOptions uo;
  uo.curvature.sampling.spacing = g_spacing;
  um::UmbilicsResult r = um::detect_robust_umbilics(p.mesh, uo);
  std::fprintf(stderr, "  computed %s (%zu vertices) in %.1f s\n", label.c_str(), p.mesh.nv(), bench::now() - t0);
  p.scales = std::move(r.scales);
  save(path, p.scales);
  return p;
}

struct Variant {
  std::string name;
  um::SelectOptions o;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  um::SelectOptions before;  // the defaults before this tuning (all 15 scales vote, |H| order)
  before.vote_min_edges = before.vote_min_percent = 0;
  before.min_score = 8;
  before.score_slack = 6;
  before.rank_by_score = false;
  before.candidate_min_percent = 0;
  before.candidate_max_percent = 5;
  before.track_down = false;
  v.push_back({"before", before});
  v.push_back({"default", {}});
  auto add = [&](const std::string& name, auto&& f) {
    um::SelectOptions o;
    f(o);
    v.push_back({name, o});
  };
  add("default, no track-down", [](um::SelectOptions& o) { o.track_down = false; });
  add("default, fit always 6 edges", [](um::SelectOptions& o) { o.refine_noise_edges = 0; });
  add("default, fit always 10 edges", [](um::SelectOptions& o) { o.refine_edges = 10; });
  add("default, no fit", [](um::SelectOptions& o) { o.refine_edges = 0; });
  for (double ch : {0.1, 0.5, 1.0, 0.0}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "default, track chance %.2f", ch);
    add(buf, [&](um::SelectOptions& o) { o.track_max_chance = ch; });
  }
  for (double k : {0.0, 1.5, 2.0, 3.0}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "default, noisy fit ratio %.2f", k);
    add(buf, [&](um::SelectOptions& o) { o.refine_noisy_max_ratio = k; });
  }
  add("default, H order", [](um::SelectOptions& o) { o.rank_by_score = false; });
  add("default, all scales vote", [](um::SelectOptions& o) { o.vote_min_edges = o.vote_min_percent = 0; });
  add("default, slack 1", [](um::SelectOptions& o) { o.score_slack = 1; });
  add("default, slack 3", [](um::SelectOptions& o) { o.score_slack = 3; });
  add("default, nms 4", [](um::SelectOptions& o) { o.nms_percent = 4; });
  add("default, nms 8", [](um::SelectOptions& o) { o.nms_percent = 8; });
  add("default, candidates 0.4-5 %", [](um::SelectOptions& o) {
    o.candidate_min_percent = 0.4;
    o.candidate_max_percent = 5;
  });
  for (double cmin : {3.2, 4.0})
    for (double vmin : {0.4, 1.6})
      for (int slack : {2, 3}) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "cand %.1f-16 vote %.1f slack %d", cmin, vmin, slack);
        add(buf, [&](um::SelectOptions& o) {
          o.candidate_min_percent = cmin;
          o.vote_min_percent = vmin;
          o.score_slack = slack;
        });
      }
  return v;
}

double cpu() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// Process CPU seconds per piece of the stage, on one thread (independent of the machine's load).
void profile(const std::string& path) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
  const Mesh m = load_mesh(path).mesh;
  const um::UmbilicsOptions opt;
  double c = cpu();
  const Topology t = Topology::build(m);
  const long chi = summarize_topology(m, t).euler_characteristic;
  std::printf("%s: topology %.2f s\n", path.c_str(), cpu() - c);
  c = cpu();
  const curvature::MultiScaleEstimator est(m, t);
  std::printf("estimator build %.2f s\n", cpu() - c);
  double te = 0, tf = 0, td = 0;
  std::vector<um::ScaleUmbilics> sc;
  for (double pct : opt.curvature.scales_percent) {
    const double c0 = cpu();
    curvature::CurvatureField f = est.at_percent(pct);
    const double c1 = cpu();
    f = curvature::filter(m, t, f, opt.filter);
    const double c2 = cpu();
    sc.push_back(um::detect_at_scale(m, t, f, opt.detect, chi));
    sc.back().radius_percent = pct;
    const double c3 = cpu();
    std::printf("  %6.2f %%: estimate %.3f filter %.3f detect %.3f (simplified %zu)\n", pct, c1 - c0, c2 - c1, c3 - c2,
                sc.back().simplified.size());
    te += c1 - c0, tf += c2 - c1, td += c3 - c2;
  }
  c = cpu();
  const auto sel = um::select_robust(m, sc, opt.select);
  const double ts = cpu() - c;
  std::printf("total: estimate %.2f filter %.2f detect %.2f select %.2f (%zu selected)\n", te, tf, td, ts, sel.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::string cache = "/tmp/umb_tune_cache";
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--cache" && i + 1 < argc) cache = argv[++i];
    else if (a == "--mesh" && i + 1 < argc) meshes.push_back(argv[++i]);
    else if (a == "--fair" && i + 1 < argc) g_fair = std::atof(argv[++i]);
    else if (a == "--sample-spacing" && i + 1 < argc) g_spacing = std::atof(argv[++i]);
    else if (a == "--profile" && i + 1 < argc) {
      profile(argv[++i]);
      return 0;
    }
    else {
      std::fprintf(stderr, "usage: tune_selection [--cache DIR] [--mesh FILE]... [--fair W] [--sample-spacing S]\n");
      return 2;
    }
  }
  if (meshes.empty())
    meshes = {std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off", std::string(UMBI_SHARED_DATA) + "/horse.off",
              std::string(UMBI_SHARED_DATA) + "/max-planck-remesh10k.obj"};
  std::filesystem::create_directories(cache);
  std::printf("tune_selection: %d threads, cache %s\n", tbb::info::default_concurrency(), cache.c_str());

  struct MeshSet {
    Prepared original;
    std::vector<Prepared> attacked;
    double match = 0;
  };
  std::vector<MeshSet> sets;
  for (const std::string& path : meshes) {
    const std::string stem = std::filesystem::path(path).stem().string();
    MeshSet ms;
    ms.original = prepare(cache, stem, load_mesh(path).mesh);
    const Mesh& m = ms.original.mesh;
    for (const AttackCase& c : kAttacks) {
      attacks::AttackOptions ao;
      ao.type = c.type;
      ao.strength = c.strength;
      char label[160];
      std::snprintf(label, sizeof label, "%s_%s_%g", stem.c_str(), c.type, c.strength);
      ms.attacked.push_back(prepare(cache, label, attacks::apply_attack(m, ao, 11).mesh));
    }
    std::printf("%s: V=%zu mean edge %.3f %% of the diagonal\n", stem.c_str(), m.nv(),
                mean_edge_length(m) / principal_diagonal(m) * 100);
    sets.push_back(std::move(ms));
  }
  // Ellipsoids: the test cases (exactly four selected).
  std::vector<Prepared> ell;
  {
    struct E {
      Vec3 axes;
      int nv;
      bool jit;
      double noise;
    };
    for (const E& e : {E{{3, 2, 1}, 10000, false, 0}, E{{1.6, 1.2, 1}, 10000, true, 0}, E{{3, 2, 1}, 10000, false, 1},
                       E{{3, 2, 1}, 10000, false, 3}, E{{3, 2, 1}, 2500, false, 0}, E{{1.6, 1.2, 1}, 2500, true, 0},
                       E{{3, 2, 1}, 40000, false, 0}}) {
      synthetic::SurfaceOptions o;
      o.shape = synthetic::Shape::ellipsoid;
      o.axes = e.axes;
      o.vertices = e.nv;
      o.sampling = e.jit ? synthetic::Sampling::jittered : synthetic::Sampling::regular;
      Mesh m = synthetic::make_surface(o);
      if (e.noise > 0) {  // as tests/umbilics/test_umbilics_estimator.cpp
        const double a = e.noise / 100 * mean_edge_length(m);
        const std::vector<Vec3> n = vertex_normals(m);
        Rng rng(mix_seed(7, hash_string("umbilics-noise")));
        for (std::size_t v = 0; v < m.nv(); ++v) m.V[v] += rng.uniform(-a, a) * n[v];
      }
      char label[160];
      std::snprintf(label, sizeof label, "ell_%g_%g_%g_%d_%s_%g", e.axes.x(), e.axes.y(), e.axes.z(), e.nv,
                    e.jit ? "jit" : "reg", e.noise);
      ell.push_back(prepare(cache, label, std::move(m)));
    }
  }

  std::printf("\n%-32s |", "variant");
  for (const auto& ms : sets) {
    std::printf(" %-6.6s sel", ms.original.label.c_str());
    for (const AttackCase& c : kAttacks) std::printf(" %c%-4g", c.type[0], c.strength);
    std::printf(" | min  mean |");
  }
  std::printf(" ellipsoids (selected; * = not the 4)\n");
  for (const Variant& v : variants()) {
    std::printf("%-32s |", v.name.c_str());
    for (const auto& ms : sets) {
      const Mesh& m = ms.original.mesh;
      const auto ref = um::select_robust(m, ms.original.scales, v.o);
      const double match = std::max(v.o.match_percent / 100 * principal_diagonal(m), v.o.match_edges * mean_edge_length(m));
      std::printf(" %10zu", ref.size());
      double lo = 1, sum = 0;
      for (const Prepared& a : ms.attacked) {
        const auto sel = um::select_robust(a.mesh, a.scales, v.o);
        const double r = um::repeatability(ref, sel, match);
        lo = std::min(lo, r);
        sum += r;
        std::printf(" %5.2f", r);
      }
      std::printf(" | %4.2f %4.2f |", lo, sum / ms.attacked.size());
    }
    for (const Prepared& e : ell) {
      const auto sel = um::select_robust(e.mesh, e.scales, v.o);
      bool exact = sel.size() == 4;
      for (const auto& u : sel) exact = exact && u.wedge;
      std::printf(" %zu%s", sel.size(), exact ? "" : "*");
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
