// Geodesic Delaunay partition (§8.3.2) and regular remeshing (§8.3.3) on real meshes: seconds and peak memory of
// each step, beside the single Voronoi propagate() the partition starts from (the reference scale: the partition
// costs one bounded front + one harmonic solve per curved triangle, in parallel over triangles).
//
//   bench_partition [mesh ...] [--seeds K] [--level L] [--out DIR]
//   (default: horse.off and igea.off of the shared data, K = 30, L = 4; --out writes the PLY/CSV outputs)
//
// Peak memory: VmHWM during the step, reset through /proc/self/clear_refs = 5 just before it (so it includes
// the mesh and topology already loaded).
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"

#include <algorithm>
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
namespace part = umbi::partition;

namespace {
using umbi::bench::now;
using umbi::bench::reset_peak;
using umbi::bench::status_kb;

struct Step {
  double seconds;
  double peak_mb;
};
Step measure(const std::function<void()>& f) {
  reset_peak();
  const double t0 = now();
  f();
  return {now() - t0, static_cast<double>(status_kb("VmHWM")) / 1024.0};
}

void bench_mesh(const std::string& path, int k, int level, const std::string& out) {
  const Mesh m = load_mesh(path).mesh;
  const double diag = bbox_diagonal(m);
  std::printf("\n== %s: %zu vertices, %zu faces, diagonal %.4g\n", path.c_str(), m.nv(), m.nf(), diag);
  Topology t;
  const Step s_topo = measure([&] { t = Topology::build(m); });
  std::vector<geo::SurfacePoint> seeds;
  const Step s_seeds = measure([&] { seeds = geo::farthest_point_samples(m, t, k, geo::vertex_point(m, t, 0)); });
  geo::GeodesicField f;
  const Step s_vor = measure([&] { f = geo::propagate(m, t, seeds); });
  part::Partition p;
  const Step s_part = measure([&] { p = part::partition(m, t, seeds); });
  std::vector<remesh::RemeshedPatch> r;
  remesh::RemeshOptions ro;
  ro.level = level;
  const Step s_rem = measure([&] { r = remesh::remesh(m, p, ro); });
  // What a caller that needs only the lattices pays (no Hausdorff diagnostics), and the partition without the
  // coverage rounds (no virtual seeds) or with the chapter's literal circle-map lattices.
  remesh::RemeshOptions rf = ro;
  rf.hausdorff = false;
  const Step s_rem_fast = measure([&] { (void)remesh::remesh(m, p, rf); });
  part::PartitionOptions p0;
  p0.max_virtual_rounds = 0;
  part::Partition pz;
  const Step s_part0 = measure([&] { pz = part::partition(m, t, seeds, p0); });
  part::PartitionOptions pc;
  pc.triangle_maps = false;
  const Step s_partc = measure([&] { (void)part::partition(m, t, seeds, pc); });
  double hmax = 0, ang = 0, area = 0, hto = 0, hfrom = 0;
  int nonbij = 0, within = 0;
  for (const auto& x : r) {
    hmax = std::max(hmax, x.hausdorff);
    hto = std::max(hto, x.to_surface);
    hfrom = std::max(hfrom, x.from_surface);
    within += x.hausdorff <= 0.002 * diag;
  }
  for (const auto& P : p.patches) {
    ang = std::max(ang, P.angle_distortion);
    area = std::max(area, P.area_distortion);
    nonbij += !P.bijective;
  }
  std::printf("  topology            %7.3f s   peak %7.1f MB\n", s_topo.seconds, s_topo.peak_mb);
  std::printf("  FPS seeds (K=%d)    %7.3f s   peak %7.1f MB\n", k, s_seeds.seconds, s_seeds.peak_mb);
  std::printf("  Voronoi propagate   %7.3f s   peak %7.1f MB   (reference)\n", s_vor.seconds, s_vor.peak_mb);
  std::printf("  partition           %7.3f s   peak %7.1f MB   = %.1f x propagate\n", s_part.seconds, s_part.peak_mb,
              s_part.seconds / std::max(s_vor.seconds, 1e-9));
  std::printf("  remesh L=%d          %7.3f s   peak %7.1f MB\n", level, s_rem.seconds, s_rem.peak_mb);
  std::printf("  remesh, no Hausdorff %6.3f s   peak %7.1f MB\n", s_rem_fast.seconds, s_rem_fast.peak_mb);
  std::printf("  partition + remesh  %7.3f s   (%.3f s without the Hausdorff diagnostics)\n",
              s_part.seconds + s_rem.seconds, s_part.seconds + s_rem_fast.seconds);
  std::printf("  partition, no virtual rounds %6.3f s (%zu patches); circle-map lattices %6.3f s\n", s_part0.seconds,
              pz.patches.size(), s_partc.seconds);
  std::printf("  seeds %zu (virtual %d), patches %zu, failed %d, uncovered faces %d, unassigned %d, non-bijective %d\n",
              p.seeds.size(), p.virtual_seeds, p.patches.size(), p.failed_patches, p.uncovered_faces,
              p.unassigned_faces, nonbij);
  std::printf("  max angle distortion %.3f, max area distortion %.3f, max Hausdorff %.3g (%.3f %% of diagonal; "
              "remesh->surface %.3f %%, surface->remesh %.3f %%), patches within 0.2 %%: %d of %zu\n",
              ang, area, hmax, 100.0 * hmax / diag, 100.0 * hto / diag, 100.0 * hfrom / diag, within, r.size());
  // Partition and remesh to the 0.2 % tolerance (accuracy seeds, remesh_to_tolerance).
  remesh::TolerantRemesh tr;
  const Step s_tol = measure([&] { tr = remesh::remesh_to_tolerance(m, t, seeds, {}, ro); });
  int tol_nonbij = 0;
  for (const auto& P : tr.partition.patches) tol_nonbij += !P.bijective;
  std::printf("  to 0.2 %% tolerance  %7.3f s   peak %7.1f MB   rounds %d, accuracy seeds %d, seeds %zu, patches %zu, "
              "max Hausdorff %.3f %% of diagonal (%s), non-bijective %d\n",
              s_tol.seconds, s_tol.peak_mb, tr.rounds, tr.accuracy_seeds, tr.partition.seeds.size(), tr.patches.size(),
              100.0 * tr.max_hausdorff / diag, tr.within ? "all within" : "NOT all within", tol_nonbij);
  if (!out.empty()) remesh::write_outputs(out + "/" + std::filesystem::path(path).stem().string(), m, p, r);
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  int k = 30, level = 4;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) k = std::atoi(argv[++i]);
    else if (a == "--level" && i + 1 < argc) level = std::atoi(argv[++i]);
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = {std::string(UMBI_SHARED_DATA) + "/horse.off", std::string(UMBI_SHARED_DATA) + "/igea.off"};
  for (const auto& p : meshes) {
    try {
      bench_mesh(p, k, level, out);
    } catch (const std::exception& e) {
      std::printf("%s: %s\n", p.c_str(), e.what());
    }
  }
  return 0;
}
