// Geodesic fronts (§8.3.1) on real meshes: seconds and peak memory of each step of the Voronoi partition, beside
// the Dijkstra-on-edges baseline (the accuracy reference of tests/geodesic) and the chapter's literal bottleneck
// front, in one process, with the ratio; then the n log n scaling on spheres of growing size.
//
//   bench_geodesic [mesh ...] [--seeds K]      (default: horse.off and igea.off of the shared data, K = 30)
//
// Peak memory of a step: the process's resident-set high-water mark (VmHWM) during the step, reset through
// /proc/self/clear_refs = 5 just before it (so it includes the mesh and topology already loaded), and in
// brackets the increment over the resident size before the step (often 0: the allocator reuses freed pages).
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "synthetic/synthetic.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "../proc_stats.hpp"

using namespace umbi;
namespace geo = umbi::geodesic;

namespace {
using umbi::bench::now;
using umbi::bench::reset_peak;
using umbi::bench::status_kb;

struct Step {
  double seconds;
  double peak_mb;  // VmHWM during the step
  double added_mb;  // VmHWM − VmRSS before the step
};
// Runs f once, returning its time and its peak memory increment.
Step measure(const std::function<void()>& f) {
  reset_peak();
  const long before = status_kb("VmRSS");
  const double t0 = now();
  f();
  const double dt = now() - t0;
  const long hwm = status_kb("VmHWM");
  return {dt, static_cast<double>(hwm) / 1024.0, static_cast<double>(hwm - before) / 1024.0};
}

void bench_mesh(const std::string& path, int k) {
  const Mesh m = load_mesh(path).mesh;
  std::printf("\n== %s: %zu vertices, %zu faces, diagonal %.4g\n", path.c_str(), m.nv(), m.nf(), bbox_diagonal(m));
  Topology t;
  const Step s_topo = measure([&] { t = Topology::build(m); });
  const geo::SurfacePoint first = geo::vertex_point(m, t, 0);
  std::vector<geo::SurfacePoint> seeds;
  const Step s_fps = measure([&] { seeds = geo::farthest_point_samples(m, t, k, first); });

  geo::GeodesicField fmm1, dij1, bot1, fmmk, dijk, botk;
  geo::GeodesicOptions ob;
  ob.method = geo::Method::bottleneck_chord;
  const Step s_fmm1 = measure([&] { fmm1 = geo::propagate(m, t, {first}); });
  const Step s_dij1 = measure([&] { dij1 = geo::dijkstra(m, t, {first}); });
  const Step s_bot1 = measure([&] { bot1 = geo::propagate(m, t, {first}, ob); });
  const Step s_fmmk = measure([&] { fmmk = geo::propagate(m, t, seeds); });
  const Step s_dijk = measure([&] { dijk = geo::dijkstra(m, t, seeds); });
  const Step s_botk = measure([&] { botk = geo::propagate(m, t, seeds, ob); });
  std::vector<geo::VoronoiVertex> vv;
  std::vector<geo::VoronoiEdge> adj;
  const Step s_vv = measure([&] { vv = geo::voronoi_vertices(m, fmmk); });
  const Step s_adj = measure([&] { adj = geo::voronoi_adjacency(m, t, fmmk); });
  std::vector<geo::SurfacePoint> covered;
  const double radius = 0.1 * bbox_diagonal(m);
  const Step s_cov = measure([&] { covered = geo::add_virtual_seeds(m, t, {first}, radius); });

  auto row = [](const char* name, const Step& s, const char* note = "") {
    std::printf("  %-44s %9.4f s  peak %7.1f MB (+%6.1f)  %s\n", name, s.seconds, s.peak_mb, s.added_mb, note);
  };
  row("Topology::build", s_topo);
  row("propagate fast_marching, 1 seed", s_fmm1, ("reopened " + std::to_string(fmm1.reopened)).c_str());
  row("dijkstra (baseline), 1 seed", s_dij1);
  row("propagate bottleneck_chord, 1 seed", s_bot1);
  std::printf("  %-44s %9.2f x\n", "ratio fast_marching / dijkstra, 1 seed", s_fmm1.seconds / s_dij1.seconds);
  row(("propagate fast_marching, " + std::to_string(seeds.size()) + " seeds").c_str(), s_fmmk);
  row(("dijkstra (baseline), " + std::to_string(seeds.size()) + " seeds").c_str(), s_dijk);
  row(("propagate bottleneck_chord, " + std::to_string(seeds.size()) + " seeds").c_str(), s_botk);
  row("voronoi_vertices", s_vv, (std::to_string(vv.size()) + " vertices").c_str());
  row("voronoi_adjacency", s_adj, (std::to_string(adj.size()) + " pairs").c_str());
  row(("farthest_point_samples k=" + std::to_string(k)).c_str(), s_fps);
  row("add_virtual_seeds (radius 10% diag, from 1)", s_cov, (std::to_string(covered.size()) + " seeds").c_str());

  // How far apart the estimates are on a real mesh (no closed form): Dijkstra and the chord against ours.
  double dmax = 0, dmean = 0, bmax = 0, bmean = 0;
  std::size_t n = 0, same_d = 0, same_b = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    if (!(fmm1.distance[v] > 0.05 * bbox_diagonal(m)) || !std::isfinite(fmm1.distance[v])) continue;
    const double rd = dij1.distance[v] / fmm1.distance[v] - 1, rb = bot1.distance[v] / fmm1.distance[v] - 1;
    dmax = std::max(dmax, std::abs(rd)), dmean += std::abs(rd);
    bmax = std::max(bmax, std::abs(rb)), bmean += std::abs(rb);
    ++n;
  }
  double area = 0, a_d = 0, a_b = 0;
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const double a = face_area(m, f);
    area += a;
    a_d += a * (dijk.face_seed[f] == fmmk.face_seed[f]);
    a_b += a * (botk.face_seed[f] == fmmk.face_seed[f]);
    same_d += dijk.face_seed[f] == fmmk.face_seed[f];
    same_b += botk.face_seed[f] == fmmk.face_seed[f];
  }
  std::printf("  relative difference to fast_marching (vertices > 5%% diag): dijkstra max %.3f mean %.3f, chord max %.3f mean %.3f\n",
              dmax, dmean / static_cast<double>(n), bmax, bmean / static_cast<double>(n));
  std::printf("  Voronoi face labels equal to fast_marching's (area): dijkstra %.2f%%, chord %.2f%%\n", 100 * a_d / area,
              100 * a_b / area);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> paths;
  int k = 30;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) k = std::atoi(argv[++i]);
    else paths.push_back(a);
  }
  if (paths.empty())
    for (const char* name : {"horse.off", "igea.off"}) paths.push_back(std::string(UMBI_SHARED_DATA) + "/" + name);
  for (const std::string& p : paths) {
    if (!std::filesystem::exists(p)) {
      std::printf("skipping missing %s\n", p.c_str());
      continue;
    }
    bench_mesh(p, k);
  }

  // Scaling: one seed on jittered spheres of growing size; time per vertex should grow like log n at most.
  std::printf("\n== scaling, one seed on a jittered sphere\n  %9s %12s %12s %14s %12s\n", "vertices", "fmm s", "dijkstra s",
              "fmm us/vertex", "fmm/dijkstra");
  for (int nv : {10000, 40000, 160000}) {
    synthetic::SurfaceOptions so;
    so.vertices = nv;
    so.sampling = synthetic::Sampling::jittered;
    const Mesh m = synthetic::make_surface(so);
    const Topology t = Topology::build(m);
    const geo::SurfacePoint s = geo::vertex_point(m, t, 0);
    const Step a = measure([&] { (void)geo::propagate(m, t, {s}); });
    const Step b = measure([&] { (void)geo::dijkstra(m, t, {s}); });
    std::printf("  %9zu %12.4f %12.4f %14.3f %12.2f\n", m.nv(), a.seconds, b.seconds, 1e6 * a.seconds / static_cast<double>(m.nv()),
                a.seconds / b.seconds);
  }
  return 0;
}
