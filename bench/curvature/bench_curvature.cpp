// All 15 scales of eq. 8.4 on bunny00 (37.7k vertices): fast MultiScaleEstimator (one hierarchy, reused by
// every scale) against the naive per-scale reference, in one process, with the maximum relative difference.
//
//   bench_curvature [mesh.off] [--naive-vertices N | --naive-full] [--spacing S]
//
// The naive method takes minutes on the whole mesh, so by default it is timed on N = 2000 evenly strided
// vertices at each scale and its per-vertex time extrapolated linearly to all vertices (the per-scale setup is
// counted once; the per-vertex cost depends on the local density only, which striding samples evenly);
// --naive-full runs it on all. Times are wall-clock; process CPU time is printed too because the machine is
// shared (a loaded machine inflates wall time for both methods alike).
//
// Then the band-limited evaluation (SamplingOptions, spacing 1/8 of the radius unless --spacing S) against the exact fast one on every vertex: time per scale, the relative tensor difference (median,
// max) and the principal-direction angle where the scale is anisotropic enough for a direction to mean
// anything.
#include "curvature/curvature.hpp"
#include "mesh/io.hpp"
#include "naive_curvature.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace umbi;
namespace cv = umbi::curvature;

namespace {
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::string default_mesh() {
  for (const std::string& p : {std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off"})
    if (std::filesystem::exists(p)) return p;
  return std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off";
}
}  // namespace

int main(int argc, char** argv) {
  std::string path = default_mesh();
  int naive_n = 2000;
  bool full = false;
  cv::SamplingOptions so{.spacing = 0.125};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--naive-full") full = true;
    else if (a == "--naive-vertices" && i + 1 < argc) naive_n = std::atoi(argv[++i]);
    else if (a == "--spacing" && i + 1 < argc) so.spacing = std::atof(argv[++i]);
    else path = a;
  }
  const Mesh m = load_mesh(path).mesh;
  const Topology t = Topology::build(m);
  const cv::CurvatureOptions opt;
  const double diag = bbox_diagonal(m);
  const std::vector<double> radii = cv::absolute_radii(opt, diag);
  std::printf("mesh %s: %zu vertices, %zu faces, diagonal %.6g, %zu scales, %d threads\n", path.c_str(), m.nv(), m.nf(),
              diag, radii.size(), tbb::info::default_concurrency());

  std::vector<int> subset;
  if (!full) {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(naive_n), m.nv());
    for (std::size_t k = 0; k < n; ++k) subset.push_back(static_cast<int>(k * m.nv() / n));
  }
  const double share = full ? 1.0 : static_cast<double>(m.nv()) / static_cast<double>(subset.size());

  // Fast: one hierarchy, all scales.
  const double t0 = now();
  const std::clock_t c0 = std::clock();
  cv::MultiScaleEstimator est(m, t);
  const double t_build = now() - t0;
  std::vector<cv::CurvatureField> fast;
  std::vector<double> t_fast;
  for (double r : radii) {
    const double s = now();
    fast.push_back(est.at_radius(r));
    t_fast.push_back(now() - s);
  }
  const double fast_total = now() - t0;
  const double fast_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  // Naive, per scale, and the comparison on the vertices it evaluated.
  double naive_total = 0, naive_cpu = 0, worst_T = 0, worst_k = 0, worst_a = 0;
  std::printf("%9s %10s %12s %14s %10s %12s %12s\n", "scale %", "radius", "fast s", "naive s (ext)", "ratio", "max rel T",
              "max rel k");
  for (std::size_t i = 0; i < radii.size(); ++i) {
    cv::naive::Timing tm;
    const cv::CurvatureField nf = cv::naive::estimate(m, t, radii[i], subset, &tm);
    const double tn = tm.setup_s + tm.vertices_s * share;
    naive_cpu += tm.setup_cpu_s + tm.vertices_cpu_s * share;
    naive_total += tn;
    double dT = 0, dk = 0;
    const std::size_t count = full ? m.nv() : subset.size();
    for (std::size_t q = 0; q < count; ++q) {
      const std::size_t v = full ? q : static_cast<std::size_t>(subset[q]);
      if (!(nf.area[v] > 0)) continue;
      const double nT = nf.tensor[v].norm();
      if (nT > 0) dT = std::max(dT, (fast[i].tensor[v] - nf.tensor[v]).norm() / nT);
      const double kscale = std::max(std::abs(nf.kmin[v]), std::abs(nf.kmax[v]));
      if (kscale > 0)
        dk = std::max(dk, std::max(std::abs(fast[i].kmin[v] - nf.kmin[v]), std::abs(fast[i].kmax[v] - nf.kmax[v])) / kscale);
      worst_a = std::max(worst_a, std::abs(fast[i].area[v] - nf.area[v]) / nf.area[v]);
    }
    worst_T = std::max(worst_T, dT);
    worst_k = std::max(worst_k, dk);
    std::printf("%9.3f %10.5g %12.3f %14.2f %10.1f %12.2e %12.2e\n", opt.scales_percent[i], radii[i], t_fast[i], tn,
                tn / t_fast[i], dT, dk);
  }
  std::printf("fast: hierarchy %.3f s + scales %.3f s = %.3f s total (process CPU %.2f s)\n", t_build,
              fast_total - t_build, fast_total, fast_cpu);
  std::printf("naive: %.2f s (process CPU %.2f s)%s\n", naive_total, naive_cpu,
              full ? "" : (" (extrapolated linearly from " + std::to_string(subset.size()) + " strided vertices per scale)").c_str());
  std::printf("speed-up %.1fx wall, %.1fx CPU; max relative difference: tensor %.2e, curvatures %.2e, |B| %.2e (%s 1e-9)\n",
              naive_total / fast_total, naive_cpu / fast_cpu, worst_T, worst_k, worst_a, std::max({worst_T, worst_k, worst_a}) <= 1e-9 ? "within" : "EXCEEDS");

  // Band-limited evaluation (SamplingOptions, the umbilics stage's default) against the exact fast one, all
  // vertices: relative tensor error and, where the scale is anisotropic enough for a direction to mean anything
  // ((κmax − κmin) > 10 % of max |κ|), the angle between the principal directions.
  std::printf("\nband-limited (spacing %.3g of the radius, from %.3g vertices per sample) against exact, all vertices:\n", so.spacing,
              so.min_vertices);
  std::printf("%9s %12s %12s %10s %12s %12s %12s %12s\n", "scale %", "exact s", "sampled s", "ratio", "med rel T", "max rel T",
              "med dir deg", "p99 dir deg");
  double ex_total = 0, sa_total = 0;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double s0 = now();
    const cv::CurvatureField sf = est.at_radius(radii[i], so);
    const double ts = now() - s0;
    ex_total += t_fast[i];
    sa_total += ts;
    std::vector<double> rel, ang;
    for (std::size_t v = 0; v < m.nv(); ++v) {
      const cv::CurvatureField& ef = fast[i];
      if (!(ef.area[v] > 0)) continue;
      const double nT = ef.tensor[v].norm();
      if (nT > 0) rel.push_back((sf.tensor[v] - ef.tensor[v]).norm() / nT);
      const double ks = std::max(std::abs(ef.kmin[v]), std::abs(ef.kmax[v]));
      if (ks > 0 && ef.kmax[v] - ef.kmin[v] > 0.1 * ks)
        ang.push_back(std::acos(std::min(1.0, std::abs(sf.dmax[v].dot(ef.dmax[v])))) * 180 / 3.14159265358979323846);
    }
    const auto pct = [](std::vector<double> x, double p) {
      if (x.empty()) return 0.0;
      const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(p * static_cast<double>(x.size())));
      std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
      return x[k];
    };
    std::printf("%9.3f %12.3f %12.3f %10.1f %12.2e %12.2e %12.3f %12.3f\n", opt.scales_percent[i], t_fast[i], ts, t_fast[i] / ts,
                pct(rel, 0.5), pct(rel, 1.0), pct(ang, 0.5), pct(ang, 0.99));
  }
  std::printf("all scales: exact %.3f s, band-limited %.3f s (%.1fx)\n", ex_total, sa_total, ex_total / sa_total);
  return std::max({worst_T, worst_k, worst_a}) <= 1e-9 ? 0 : 1;
}
