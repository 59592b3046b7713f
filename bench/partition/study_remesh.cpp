// Remeshing accuracy and stability study (issue 4): Hausdorff of the remeshed curved triangles vs the level L
// and vs the number of seeds, which side of the Hausdorff dominates, the merge of shared sides, and how far the
// lattice points move when every seed moves by a small distance along the surface.
//
//   study_remesh [mesh] [--seeds K,K,...] [--levels L,L,...] [--move PERCENT] [--circle] [--no-merge] [--rounds R] [--margin M] [--crush C]
//                [--per-patch]
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "metrics/bvh.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace umbi;
namespace geo = umbi::geodesic;
namespace part = umbi::partition;

namespace {

std::vector<int> ints(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string x;
  while (std::getline(ss, x, ',')) out.push_back(std::atoi(x.c_str()));
  return out;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(UMBI_SHARED_DATA) + "/horse.off";
  std::vector<int> ks{30}, levels{4};
  double move = 0;
  bool circle = false, merge = true, per_patch = false;
  int rounds = -1;
  double margin = 0, crush = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) ks = ints(argv[++i]);
    else if (a == "--levels" && i + 1 < argc) levels = ints(argv[++i]);
    else if (a == "--move" && i + 1 < argc) move = std::atof(argv[++i]);
    else if (a == "--circle") circle = true;
    else if (a == "--rounds" && i + 1 < argc) rounds = std::atoi(argv[++i]);
    else if (a == "--margin" && i + 1 < argc) margin = std::atof(argv[++i]);
    else if (a == "--crush" && i + 1 < argc) crush = std::atof(argv[++i]);
    else if (a == "--no-merge") merge = false;
    else if (a == "--per-patch") per_patch = true;
    else path = a;
  }
  const Mesh m = load_mesh(path).mesh;
  const Topology t = Topology::build(m);
  const double diag = bbox_diagonal(m);
  std::printf("%s: %zu vertices, diagonal %.4g, mean edge %.3f %% of diagonal\n", path.c_str(), m.nv(), diag,
              100 * mean_edge_length(m) / diag);
  part::PartitionOptions po;
  po.triangle_maps = !circle;
  if (rounds >= 0) po.max_virtual_rounds = rounds;
  if (margin > 0) po.circle_margin = margin;
  if (crush >= 0) po.crushed_area_ratio = crush;
  for (int k : ks) {
    const auto seeds = geo::farthest_point_samples(m, t, k, geo::vertex_point(m, t, 0));
    const double t0 = now();
    const part::Partition p = part::partition(m, t, seeds, po);
    const double tp = now() - t0;
    int tri = 0;
    for (const auto& P : p.patches) tri += P.triangle_map;
    for (int L : levels) {
      remesh::RemeshOptions ro;
      ro.level = L;
      ro.merge_shared_edges = merge;
      const double t1 = now();
      const auto r = remesh::remesh(m, p, ro);
      const double tr = now() - t1;
      std::vector<double> h;
      double hto = 0, hfrom = 0, snap = 0;
      for (const auto& x : r) {
        h.push_back(x.hausdorff / diag);
        hto = std::max(hto, x.to_surface / diag);
        hfrom = std::max(hfrom, x.from_surface / diag);
        snap = std::max(snap, x.snap_distance / diag);
      }
      // Global surface → remesh: every original vertex against the union of the remeshed patches (gaps between
      // patches, or faces no lattice covers, show here).
      Mesh all;
      for (const auto& x : r) {
        const int base = static_cast<int>(all.V.size());
        all.V.insert(all.V.end(), x.mesh.V.begin(), x.mesh.V.end());
        for (const Face& f : x.mesh.F) all.F.push_back({f[0] + base, f[1] + base, f[2] + base});
      }
      const metrics::TriangleBVH ub(all);
      std::vector<double> gv(m.nv());
      for (std::size_t v = 0; v < m.nv(); ++v) gv[v] = 100 * ub.closest(m.V[v]).dist / diag;
      std::sort(gv.begin(), gv.end());
      // Remeshed triangles facing against the surface under their centroid (folds of the lattice).
      const metrics::TriangleBVH sb(m);
      int flipped = 0;
      for (std::size_t f = 0; f < all.nf(); ++f) {
        const Vec3 nrm = face_normal_area(all, f);
        const Vec3 c = (all.V[all.F[f][0]] + all.V[all.F[f][1]] + all.V[all.F[f][2]]) / 3.0;
        flipped += nrm.dot(face_normal_area(m, sb.closest(c).face)) <= 0;
      }
      std::printf("   global surface->remesh: median %.3f p99 %.3f max %.3f %% diag; remeshed triangles against the "
                  "surface: %d of %zu\n", gv[gv.size() / 2], gv[gv.size() * 99 / 100], gv.back(), flipped, all.nf());
      std::sort(h.begin(), h.end());
      const auto q = [&](double f) { return 100 * h[std::min(h.size() - 1, static_cast<std::size_t>(f * h.size()))]; };
      const int within = static_cast<int>(std::count_if(h.begin(), h.end(), [](double x) { return x <= 0.002; }));
      std::printf("k=%3d (seeds %zu, patches %zu, triangle maps %d) L=%d: Hausdorff %% diag median %.3f p90 %.3f max %.3f "
                  "(to_surface %.3f, from_surface %.3f), within 0.2 %%: %d/%zu, snap max %.3f %%, time %.2f + %.2f s\n",
                  k, p.seeds.size(), p.patches.size(), tri, L, q(0.5), q(0.9), 100 * h.back(), 100 * hto, 100 * hfrom,
                  within, h.size(), 100 * snap, tp, tr);
      if (move > 0) {
        // Every seed moved by `move` % of the diagonal in a pseudo-random tangent direction, projected back onto
        // the surface; the same seed count (no virtual rounds in either run unless --rounds); lattice motion over the patches
        // with the same seed triple.
        part::PartitionOptions pm = po;
        if (rounds < 0) pm.max_virtual_rounds = 0;  // --rounds R keeps R rounds in both runs
        const part::Partition p0 = part::partition(m, t, seeds, pm);
        Rng rng(mix_seed(99, static_cast<std::uint64_t>(k)));
        std::vector<geo::SurfacePoint> s2;
        for (const auto& sp : seeds) {
          const Vec3 x = geo::position(m, sp), nn = face_normal_area(m, sp.face).normalized();
          const Vec3 u = nn.cross(std::abs(nn.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)).normalized(), w = nn.cross(u);
          const double th = 2 * M_PI * rng.uniform();
          s2.push_back(geo::closest_surface_point(m, x + 0.01 * move * diag * (std::cos(th) * u + std::sin(th) * w)));
        }
        const part::Partition p1 = part::partition(m, t, s2, pm);
        const auto r0 = remesh::remesh(m, p0, ro), r1 = remesh::remesh(m, p1, ro);
        std::map<std::array<int, 3>, int> of;
        for (std::size_t i = 0; i < r1.size(); ++i) of[r1[i].seeds] = static_cast<int>(i);
        double sum = 0;
        std::size_t cnt = 0;
        std::vector<double> per;
        for (const auto& R : r0) {
          auto it = of.find(R.seeds);
          if (it == of.end()) continue;
          double ps = 0;
          for (std::size_t v = 0; v < R.mesh.nv(); ++v) ps += (R.mesh.V[v] - r1[it->second].mesh.V[v]).squaredNorm();
          sum += ps;
          cnt += R.mesh.nv();
          per.push_back(100 * std::sqrt(ps / R.mesh.nv()) / diag);
        }
        std::sort(per.begin(), per.end());
        if (!per.empty())
          std::printf("   seeds moved %.2f %% diag: %zu/%zu patches kept, lattice RMS motion %.3f %% diag, per patch median %.3f "
                      "p90 %.3f\n", move, per.size(), r0.size(), 100 * std::sqrt(sum / cnt) / diag, per[per.size() / 2],
                      per[per.size() * 9 / 10]);
      }
      if (per_patch)
        for (std::size_t i = 0; i < r.size(); ++i)
          std::printf("   patch %zu faces %zu ang %.3g area %.3g to %.3f from %.3f snap %.3f\n", i, p.patches[i].faces.size(),
                      r[i].angle_distortion, r[i].area_distortion, 100 * r[i].to_surface / diag, 100 * r[i].from_surface / diag,
                      100 * r[i].snap_distance / diag);
    }
  }
  return 0;
}
