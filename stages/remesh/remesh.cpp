#include "remesh/remesh.hpp"

#include "metrics/bvh.hpp"
#include "mesh/ply.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace umbi::remesh {

namespace {

int lattice_index(int i, int j, int n) {
  // Row j holds n + 1 − j points; rows before j hold Σ_{r<j} (n + 1 − r).
  return j * (n + 1) - j * (j - 1) / 2 + i;
}

}  // namespace

Mesh regular_triangle(int level) {
  if (level < 0 || level > 10) throw std::invalid_argument("regular_triangle: level must be in [0, 10]");
  const int n = 1 << level;
  Mesh t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) t.V.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i + j < n; ++i) {
      t.F.push_back({lattice_index(i, j, n), lattice_index(i + 1, j, n), lattice_index(i, j + 1, n)});
      if (i + j + 1 < n)
        t.F.push_back({lattice_index(i + 1, j, n), lattice_index(i + 1, j + 1, n), lattice_index(i, j + 1, n)});
    }
  return t;
}

std::vector<RemeshedPatch> remesh(const Mesh& m, const partition::Partition& p, const RemeshOptions& o) {
  const Mesh lattice = regular_triangle(o.level);
  const int hs = std::max(1, o.hausdorff_samples);
  const metrics::TriangleBVH surface(m);
  std::vector<RemeshedPatch> out(p.patches.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p.patches.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      const partition::Patch& P = p.patches[k];
      RemeshedPatch& R = out[k];
      R.angle_distortion = P.angle_distortion;
      R.area_distortion = P.area_distortion;
      for (int c = 0; c < 3; ++c) R.seeds[c] = P.seeds[P.corner[c]];
      const Eigen::Vector2d c0 = P.corners[P.corner[0]], c1 = P.corners[P.corner[1]], c2 = P.corners[P.corner[2]];
      const partition::UVLocator loc(P.disk);
      R.mesh.F = lattice.F;
      R.mesh.V.resize(lattice.V.size());
      for (std::size_t v = 0; v < lattice.V.size(); ++v) {
        const double a = lattice.V[v].x(), b = lattice.V[v].y();
        R.mesh.V[v] = partition::map_to_surface(m, P.disk, loc, (1 - a - b) * c0 + a * c1 + b * c2);
      }
      // Hausdorff, remesh → surface: a barycentric lattice of samples on every remeshed triangle.
      double h = 0;
      for (const Face& f : R.mesh.F)
        for (int j = 0; j <= hs; ++j)
          for (int i = 0; i + j <= hs; ++i) {
            const double wb = static_cast<double>(i) / hs, wc = static_cast<double>(j) / hs;
            const Vec3 q = (1 - wb - wc) * R.mesh.V[f[0]] + wb * R.mesh.V[f[1]] + wc * R.mesh.V[f[2]];
            h = std::max(h, surface.closest(q).dist);
          }
      R.to_surface = h;
      // Surface → remesh: the original vertices whose uv lies inside the patch's triangle.
      const metrics::TriangleBVH patch_bvh(R.mesh);
      const double area = (c1 - c0).x() * (c2 - c0).y() - (c1 - c0).y() * (c2 - c0).x();
      for (std::size_t v = 0; v < P.disk.vertices.size(); ++v) {
        const Eigen::Vector2d u = P.disk.uv[v] - c0;
        const double wb = (u.x() * (c2 - c0).y() - u.y() * (c2 - c0).x()) / area;
        const double wc = ((c1 - c0).x() * u.y() - (c1 - c0).y() * u.x()) / area;
        if (wb < 0 || wc < 0 || wb + wc > 1) continue;
        R.from_surface = std::max(R.from_surface, patch_bvh.closest(m.V[P.disk.vertices[v]]).dist);
      }
      h = std::max(h, R.from_surface);
      R.hausdorff = h;
    }
  });
  return out;
}

void write_remeshed_ply(const std::string& path, const std::vector<RemeshedPatch>& r) {
  Mesh all;
  std::vector<RGB> fc;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const int base = static_cast<int>(all.V.size());
    all.V.insert(all.V.end(), r[k].mesh.V.begin(), r[k].mesh.V.end());
    for (const Face& f : r[k].mesh.F) {
      all.F.push_back({f[0] + base, f[1] + base, f[2] + base});
      fc.push_back(colormap_category(static_cast<int>(k)));
    }
  }
  write_ply(path, all, {}, fc);
}

void write_outputs(const std::string& dir, const Mesh& m, const partition::Partition& p,
                   const std::vector<RemeshedPatch>& r) {
  std::filesystem::create_directories(dir);
  partition::write_partition_ply(dir + "/patches.ply", m, p);
  partition::write_delaunay_edges_ply(dir + "/delaunay_edges.ply", m, p);
  partition::write_patches_csv(dir + "/patches.csv", p);
  partition::write_partition_summary(dir + "/summary.txt", p);
  write_remeshed_ply(dir + "/remeshed.ply", r);
  std::ofstream os(dir + "/remesh.csv");
  if (!os) throw std::runtime_error("write_outputs: cannot open " + dir + "/remesh.csv");
  const double diag = bbox_diagonal(m);
  os << "patch,seed0,seed1,seed2,angle_distortion,area_distortion,hausdorff,hausdorff_percent_diagonal\n";
  for (std::size_t k = 0; k < r.size(); ++k)
    os << k << ',' << r[k].seeds[0] << ',' << r[k].seeds[1] << ',' << r[k].seeds[2] << ',' << r[k].angle_distortion << ','
       << r[k].area_distortion << ',' << r[k].hausdorff << ',' << 100.0 * r[k].hausdorff / diag << '\n';
}

}  // namespace umbi::remesh
