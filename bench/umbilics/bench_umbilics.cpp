// Umbilics stage (§8.2.3–8.2.4) end to end: ground truth on ellipsoids, per-scale tables on the real meshes
// beside the chapter's literal per-triangle detector (naive_umbilics), speed and memory, repeatability (Fig 8.14).
//
//   bench_umbilics [ellipsoids] [meshes] [repeat] [--data DIR] [--mesh FILE]...
//
// Without a section, runs all three. Meshes are looked up in --data DIR, UMBI_DEFAULT_DATA_DIR,
// UMBI_DEFAULT_DATA_DIR (bunny00, hand, man from libcgal-demo, fetched by ./umbi) and UMBI_SHARED_DATA.
#include "umbilics/umbilics.hpp"

#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "naive_umbilics.hpp"
#include "synthetic/synthetic.hpp"

#include <sys/resource.h>
#include <tbb/info.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace umbi;
namespace um = umbi::umbilics;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double peak_rss_mib() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return static_cast<double>(r.ru_maxrss) / 1024.0;
}

std::vector<std::string> g_dirs;
std::string find_mesh(const std::string& name) {
  if (name.rfind("SHARED/", 0) == 0) return std::string(UMBI_SHARED_DATA) + "/" + name.substr(7);
  for (const std::string& d : g_dirs) {
    const std::string p = d + "/" + name;
    if (std::filesystem::exists(p)) return p;
  }
  return {};
}

// Moves each vertex along its normal by a uniform draw in [−a, a].
Mesh normal_noise(const Mesh& m, double a, std::uint64_t seed) {
  Mesh out = m;
  const std::vector<Vec3> n = vertex_normals(m);
  Rng rng(seed);
  for (std::size_t v = 0; v < m.nv(); ++v) out.V[v] += rng.uniform(-a, a) * n[v];
  return out;
}

// Default options, with the selection knobs being tuned overridable from the environment.
um::UmbilicsOptions env_options() {
  um::UmbilicsOptions opt;
  if (const char* e = std::getenv("UMB_FILTER_STEPS")) opt.filter.steps = std::atoi(e);
  if (const char* e = std::getenv("UMB_REFINE_EDGES")) opt.select.refine_edges = std::atof(e);
  if (const char* e = std::getenv("UMB_MATCH")) opt.select.match_percent = std::atof(e);
  return opt;
}

void ellipsoids() {
  std::printf("\n== Ellipsoids, real estimator, default options: selected set vs the 4 analytic umbilics ==\n");
  std::printf("%-12s %6s %-9s %6s | %4s %4s %4s | %10s %10s | %7s\n", "axes", "V", "sampling", "noise%", "sel", "wed",
              "hit", "maxerr%", "meanerr%", "sec");
  for (const Vec3& axes : {Vec3(3, 2, 1), Vec3(1.6, 1.2, 1)})
    for (int nv : {2500, 10000, 40000})
      for (auto sampling : {synthetic::Sampling::regular, synthetic::Sampling::jittered})
        for (double noise : {0.0, 1.0, 3.0}) {
          if (noise > 0 && (nv != 10000 || sampling != synthetic::Sampling::regular)) continue;
          synthetic::SurfaceOptions o;
          o.shape = synthetic::Shape::ellipsoid;
          o.axes = axes;
          o.vertices = nv;
          o.sampling = sampling;
          Mesh m = synthetic::make_surface(o);
          if (noise > 0) m = normal_noise(m, noise / 100 * mean_edge_length(m), 7);
          const double t0 = now();
          const um::UmbilicsResult r = um::detect_robust_umbilics(m, env_options());
          const double sec = now() - t0;
          const std::vector<Vec3> truth = synthetic::ellipsoid_umbilics(axes);
          const double diag = bbox_diagonal(m);
          int wedges = 0, hit = 0;
          double maxerr = 0, sumerr = 0;
          for (const um::Umbilic& u : r.selected) wedges += u.wedge;
          for (const Vec3& p : truth) {
            double best = INFINITY;
            for (const um::Umbilic& u : r.selected) best = std::min(best, (u.position - p).norm());
            if (best < 0.02 * diag) ++hit;
            maxerr = std::max(maxerr, best);
            sumerr += best;
          }
          char ax[96];
          std::snprintf(ax, sizeof ax, "(%g,%g,%g)", axes.x(), axes.y(), axes.z());
          std::printf("%-12s %6zu %-9s %6.1f | %4zu %4d %4d | %10.4f %10.4f | %7.2f\n", ax, m.nv(),
                      sampling == synthetic::Sampling::regular ? "regular" : "jittered", noise, r.selected.size(),
                      wedges, hit, maxerr / diag * 100, sumerr / 4 / diag * 100, sec);
          std::fflush(stdout);
        }
}


// Per-scale view of one ellipsoid: counts and, per analytic umbilic, the nearest detection (% of diagonal).
void ellipsoid_scales(const Vec3& axes, int nv, bool jitter, double noise) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::ellipsoid;
  o.axes = axes;
  o.vertices = nv;
  o.sampling = jitter ? synthetic::Sampling::jittered : synthetic::Sampling::regular;
  Mesh m = synthetic::make_surface(o);
  if (noise > 0) m = normal_noise(m, noise / 100 * mean_edge_length(m), 7);
  const Topology t = Topology::build(m);
  const curvature::MultiScaleEstimator est(m, t);
  const double diag = est.diagonal();
  const std::vector<Vec3> truth = synthetic::ellipsoid_umbilics(axes);
  const um::UmbilicsOptions opt = env_options();
  std::printf("\n-- ellipsoid (%g,%g,%g) V=%zu %s noise %.1f%%: per scale\n", axes.x(), axes.y(), axes.z(), m.nv(),
              jitter ? "jittered" : "regular", noise);
  std::vector<um::ScaleUmbilics> all;
  for (double pct : opt.curvature.scales_percent) {
    const double t0 = now();
    curvature::CurvatureField f = est.at_radius(pct / 100 * diag, opt.curvature.sampling);
    const double t1 = now();
    if (opt.filter.steps > 0) f = curvature::filter(m, t, f, opt.filter);
    const double t2 = now();
    um::ScaleUmbilics s = um::detect_at_scale(m, t, f, opt.detect, 2);
    s.radius_percent = pct;
    const double t3 = now();
    std::printf("%6.2f%% raw %5zu simpl %4zu (w %3d t %3d) res %4.1f | est %.2fs filt %.2fs det %.3fs | nearest:", pct,
                s.raw.size(), s.simplified.size(), s.wedges, s.trisectors, s.residual, t1 - t0, t2 - t1, t3 - t2);
    for (const Vec3& p : truth) {
      double best = INFINITY;
      const um::Umbilic* bu = nullptr;
      for (const um::Umbilic& u : s.simplified)
        if ((u.position - p).norm() < best) best = (u.position - p).norm(), bu = &u;
      std::printf(" %.3f%s", best / diag * 100, bu ? (bu->wedge ? "w" : "T") : "-");
    }
    std::printf("\n");
    std::fflush(stdout);
    all.push_back(std::move(s));
  }
  const std::vector<um::Umbilic> sel = um::select_robust(m, all, opt.select);
  for (const um::Umbilic& u : sel) {
    double best = INFINITY;
    for (const Vec3& p : truth) best = std::min(best, (u.position - p).norm());
    std::printf("  selected %s scale %d score %d H %.4f err %.3f%%\n", u.type_name(), u.scale, u.score, u.H, best / diag * 100);
  }
}

void mesh_table(const std::string& path) {
  const LoadedMesh lm = load_mesh(path);
  const Mesh& m = lm.mesh;
  const um::UmbilicsOptions opt;
  const double rss0 = peak_rss_mib();
  const double t0 = now();
  const um::UmbilicsResult r = um::detect_robust_umbilics(m, opt);
  const double sec = now() - t0;
  const double rss1 = peak_rss_mib();
  std::printf("\n-- %s: V=%zu F=%zu closed=%d chi=%ld  stage %.2f s, peak RSS %.0f MiB (was %.0f before)\n",
              std::filesystem::path(path).filename().c_str(), m.nv(), m.nf(), lm.report.closed ? 1 : 0, lm.report.euler,
              sec, rss1, rss0);
  // Naive literal detector on the same fields (recomputed, not timed with the stage).
  const Topology t = Topology::build(m);
  const curvature::MultiScaleEstimator est(m, t);
  std::printf("%8s | %6s %6s %5s %5s %8s %6s %6s | %7s %7s %9s | %7s %7s %7s\n", "radius%", "raw", "simpl", "w", "t",
              "residual", "folded", "clamp", "naive_w", "naive_t", "naive_res", "est_s", "filt_s", "det_s");
  double t_est = 0, t_filt = 0, t_det = 0;
  for (std::size_t s = 0; s < r.scales.size(); ++s) {
    const um::ScaleUmbilics& x = r.scales[s];
    const double a0 = now();
    curvature::CurvatureField f = est.at_radius(x.radius_percent / 100 * est.diagonal(), opt.curvature.sampling);
    const double a1 = now();
    if (opt.filter.steps > 0) f = curvature::filter(m, t, f, opt.filter);
    const double a2 = now();
    const um::ScaleUmbilics again = um::detect_at_scale(m, t, f, opt.detect, lm.report.euler);
    const double a3 = now();
    t_est += a1 - a0, t_filt += a2 - a1, t_det += a3 - a2;
    const um::naive::Counts nc = um::naive::detect_literal(m, f);
    std::printf("%8.2f | %6zu %6zu %5d %5d %8.1f %6d %6d | %7d %7d %9.1f | %7.3f %7.3f %7.3f%s\n", x.radius_percent,
                x.raw.size(), x.simplified.size(), x.wedges, x.trisectors, x.residual, x.folded_vertices, x.clamped,
                nc.wedges, nc.trisectors, nc.residual(lm.report.euler), a1 - a0, a2 - a1, a3 - a2,
                again.raw.size() == x.raw.size() ? "" : "  (rerun differs!)");
  }
  const double s0 = now();
  const std::vector<um::Umbilic> sel_again = um::select_robust(m, r.scales, opt.select);
  const double s1 = now();
  std::printf("serial sum: estimate %.2f s, filter %.2f s, detect %.2f s, select %.2f s\n", t_est, t_filt, t_det, s1 - s0);
  int w = 0;
  for (const um::Umbilic& u : r.selected) w += u.wedge;
  std::printf("selected: %zu (%d wedges, %zu trisectors)\n", r.selected.size(), w, r.selected.size() - w);
  std::fflush(stdout);
}

void repeat(const std::string& path) {
  const Mesh m = load_mesh(path).mesh;
  const double diag = bbox_diagonal(m);
  const um::UmbilicsOptions opt = env_options();
  const um::UmbilicsResult ref = um::detect_robust_umbilics(m, opt);
  const double match = opt.select.match_percent / 100 * diag;
  std::printf("\n== Repeatability (Fig 8.14) on %s: %zu selected, match distance %.2f %% of diagonal ==\n",
              std::filesystem::path(path).filename().c_str(), ref.selected.size(), opt.select.match_percent);
  std::printf("%-12s %8s | %6s %12s\n", "attack", "strength", "sel", "repeatab.");
  struct Case {
    const char* type;
    double strength;
  };
  for (const Case c : {Case{"noise", 0.05}, Case{"noise", 0.1}, Case{"noise", 0.25}, Case{"smoothing", 5},
                       Case{"smoothing", 20}, Case{"decimation", 10}, Case{"decimation", 30}, Case{"subdivision", 1},
                       Case{"rst", 1}, Case{"reorder", 1}}) {
    attacks::AttackOptions ao;
    ao.type = c.type;
    ao.strength = c.strength;
    const attacks::AttackResult a = attacks::apply_attack(m, ao, 11);
    const um::UmbilicsResult r = um::detect_robust_umbilics(a.mesh, opt);
    std::function<Vec3(const Vec3&)> map;
    if (std::string(c.type) == "rst") map = [&](const Vec3& p) { return a.transform->apply(p); };
    std::printf("%-12s %8.2f | %6zu %12.3f\n", c.type, c.strength, r.selected.size(),
                um::repeatability(ref.selected, r.selected, match * (a.transform ? a.transform->s : 1.0), map));
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool do_ell = false, do_mesh = false, do_rep = false;
  std::vector<std::string> meshes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "ellipsoids") do_ell = true;
    else if (a == "meshes") do_mesh = true;
    else if (a == "repeat") do_rep = true;
    else if (a == "scales" && i + 4 < argc) {
      const Vec3 axes(std::atof(argv[i + 1]), std::atof(argv[i + 2]), std::atof(argv[i + 3]));
      const int nv = std::atoi(argv[i + 4]);
      const bool jit = i + 5 < argc && std::string(argv[i + 5]) == "jittered";
      const double noise = i + 6 < argc ? std::atof(argv[i + 6]) : 0.0;
      ellipsoid_scales(axes, nv, jit, noise);
      return 0;
    } else if (a == "--data" && i + 1 < argc) g_dirs.push_back(argv[++i]);
    else if (a == "--mesh" && i + 1 < argc) meshes.push_back(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_umbilics [ellipsoids] [meshes] [repeat] [--data DIR] [--mesh FILE]...\n");
      return 2;
    }
  }
  if (!do_ell && !do_mesh && !do_rep) do_ell = do_mesh = do_rep = true;
  g_dirs.push_back(UMBI_DEFAULT_DATA_DIR);
  g_dirs.push_back(UMBI_SHARED_DATA);
  std::printf("bench_umbilics: %d threads\n", tbb::info::default_concurrency());
  if (do_ell) ellipsoids();
  if (do_mesh) {
    if (meshes.empty())
      for (const char* n : {"bunny00.off", "hand.off", "man.off", "horse.off", "max-planck-decimated.obj", "spot.obj",
                            "armadillo.obj", "SHARED/hand.off"}) {
        const std::string p = find_mesh(n);
        if (p.empty()) std::printf("(missing %s)\n", n);
        else meshes.push_back(p);
      }
    for (const std::string& p : meshes) mesh_table(p);
  }
  if (do_rep) {
    const std::string p = find_mesh("bunny00.off");
    if (!p.empty()) repeat(p);
  }
  return 0;
}
