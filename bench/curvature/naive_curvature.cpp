#include "naive_curvature.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace umbi::curvature::naive {

CurvatureField estimate(const Mesh& m, const Topology& t, double radius, const std::vector<int>& subset_in,
                        Timing* timing) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  if (!(radius > 0)) throw std::invalid_argument("naive curvature: radius must be > 0");
  const std::size_t nv = m.nv(), nf = m.nf();
  std::vector<int> subset = subset_in;
  if (subset.empty()) {
    subset.resize(nv);
    std::iota(subset.begin(), subset.end(), 0);
  }
  // Per-edge β (boundary: 0) and full tensor β|e| ē ēᵀ.
  std::vector<double> beta(t.num_edges(), 0.0);
  for (std::size_t e = 0; e < t.num_edges(); ++e) beta[e] = signed_dihedral_angle(m, t, e);
  std::vector<double> full_area(nf);
  for (std::size_t f = 0; f < nf; ++f) full_area[f] = face_area(m, f);

  // Uniform grid with cells of side max(radius, diag/128) (capped so that tiny radii do not explode the grid).
  const BBox bb = bounding_box(m);
  const double cell = std::max(radius, bb.diagonal() / 128.0);
  int dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = std::max(1, static_cast<int>(std::ceil((bb.hi[a] - bb.lo[a]) / cell)) + 1);
  auto cell_of = [&](double x, int a) {
    return std::clamp(static_cast<int>(std::floor((x - bb.lo[a]) / cell)), 0, dims[a] - 1);
  };
  const std::size_t ncell = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  auto cid = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * dims[1] + j) * dims[0] + i; };
  std::vector<std::array<int, 6>> tri_range(nf);
  std::vector<int> offset(ncell + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    auto& rg = tri_range[f];
    for (int a = 0; a < 3; ++a) {
      const double lo = std::min({m.V[m.F[f][0]][a], m.V[m.F[f][1]][a], m.V[m.F[f][2]][a]});
      const double hi = std::max({m.V[m.F[f][0]][a], m.V[m.F[f][1]][a], m.V[m.F[f][2]][a]});
      rg[a] = cell_of(lo, a);
      rg[3 + a] = cell_of(hi, a);
    }
    for (int k = rg[2]; k <= rg[5]; ++k)
      for (int j = rg[1]; j <= rg[4]; ++j)
        for (int i = rg[0]; i <= rg[3]; ++i) ++offset[cid(i, j, k) + 1];
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> cells(offset.back());
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& rg = tri_range[f];
      for (int k = rg[2]; k <= rg[5]; ++k)
        for (int j = rg[1]; j <= rg[4]; ++j)
          for (int i = rg[0]; i <= rg[3]; ++i) cells[fill[cid(i, j, k)]++] = static_cast<int>(f);
    }
  }

  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  CurvatureField out;
  out.radius = radius;
  out.tensor.assign(nv, Eigen::Matrix3d::Zero());
  out.area.assign(nv, 0.0);
  struct Scratch {
    std::vector<int> tris, edges;
    std::vector<int> tri_stamp, edge_stamp;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] {
    Scratch s;
    s.tri_stamp.assign(nf, -1);
    s.edge_stamp.assign(t.num_edges(), -1);
    return s;
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, subset.size(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
    Scratch& s = scratch.local();
    for (std::size_t q = r.begin(); q != r.end(); ++q) {
      const int v = subset[q];
      const Vec3 c = m.V[v];
      s.tris.clear();
      s.edges.clear();
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) {
        lo[a] = cell_of(c[a] - radius, a);
        hi[a] = cell_of(c[a] + radius, a);
      }
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const std::size_t id = cid(i, j, k);
            for (int p = offset[id]; p < offset[id + 1]; ++p) {
              const int f = cells[p];
              if (s.tri_stamp[f] == v) continue;
              s.tri_stamp[f] = v;
              s.tris.push_back(f);
              for (int e : t.face_edges[f])
                if (e >= 0 && s.edge_stamp[e] != v) {
                  s.edge_stamp[e] = v;
                  s.edges.push_back(e);
                }
            }
          }
      // Summed in discovery order (cells in index order, each cell's list in face order): fixed per vertex.
      const double r2 = radius * radius;
      double area = 0;
      for (int f : s.tris) {
        const Vec3 &p0 = m.V[m.F[f][0]], &p1 = m.V[m.F[f][1]], &p2 = m.V[m.F[f][2]];
        if ((p0 - c).squaredNorm() <= r2 && (p1 - c).squaredNorm() <= r2 && (p2 - c).squaredNorm() <= r2)
          area += full_area[f];  // the ball is convex: a triangle with its corners inside is inside
        else
          area += triangle_ball_area(p0, p1, p2, c, radius);
      }
      Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
      for (int e : s.edges) {
        if (beta[e] == 0.0) continue;  // boundary edges (and flat ones) contribute nothing
        const Vec3& a = m.V[t.edges[e][0]];
        const Vec3& b = m.V[t.edges[e][1]];
        const double frac = ((a - c).squaredNorm() <= r2 && (b - c).squaredNorm() <= r2)
                                ? 1.0
                                : segment_ball_fraction(a, b, c, radius);
        if (frac > 0) T += frac * edge_tensor(a, b, beta[e]);
      }
      out.area[v] = area;
      out.tensor[v] = area > 0 ? Eigen::Matrix3d(T / area) : Eigen::Matrix3d::Zero();
    }
  });
  analyse(out, vertex_normals(m));
  if (timing) {
    timing->setup_s = std::chrono::duration<double>(t1 - t0).count();
    timing->vertices_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    timing->setup_cpu_s = static_cast<double>(c1 - c0) / CLOCKS_PER_SEC;
    timing->vertices_cpu_s = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
  }
  return out;
}

}  // namespace umbi::curvature::naive
