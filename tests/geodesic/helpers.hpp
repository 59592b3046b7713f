#pragma once
// Shared by the geodesic tests: analytic surfaces, error statistics against exact_geodesic, and an area-weighted
// comparison of two Voronoi labellings of the same analytic surface at different samplings.
#include "geodesic/geodesic.hpp"
#include "mesh/topology.hpp"
#include "synthetic/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

namespace geo_test {

using namespace umbi;
namespace geo = umbi::geodesic;
namespace syn = umbi::synthetic;

inline syn::SurfaceOptions shape_options(syn::Shape s, int nv, syn::Sampling sampling) {
  syn::SurfaceOptions o;
  o.shape = s;
  o.vertices = nv;
  o.sampling = sampling;
  return o;
}

struct ErrorStats {
  double max_rel = 0, mean_rel = 0;
  std::size_t count = 0;
};

// Relative error |d − d_exact| / d_exact over the vertices at exact distance ≥ min_exact from the seed (closer
// than a few edges the relative error only measures the seed's discretisation).
inline ErrorStats error_stats(const syn::SurfaceOptions& so, const Mesh& m, const geo::GeodesicField& f, const Vec3& seed,
                              double min_exact) {
  ErrorStats s;
  double sum = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const double ex = syn::exact_geodesic(so, seed, m.V[v]);
    if (ex < min_exact) continue;
    const double r = std::abs(f.distance[v] - ex) / ex;
    s.max_rel = std::max(s.max_rel, r);
    sum += r;
    ++s.count;
  }
  s.mean_rel = s.count ? sum / static_cast<double>(s.count) : 0;
  return s;
}

// Nearest-face lookup on a mesh of a known analytic surface: a uniform grid of face barycentres, searched in
// growing shells, then the exact point–triangle distance over the candidates of the nearest shells.
class FaceLocator {
 public:
  explicit FaceLocator(const Mesh& m) : m_(m) {
    const BBox b = bounding_box(m);
    lo_ = b.lo;
    cell_ = 2.0 * mean_edge_length(m);
    for (std::size_t f = 0; f < m.nf(); ++f) grid_[key(cell_of(centroid(f)))].push_back(static_cast<int>(f));
  }
  int closest_face(const Vec3& q) const {
    const auto c = cell_of(q);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int r = 0; r < 64; ++r) {
      for (int i = c[0] - r; i <= c[0] + r; ++i)
        for (int j = c[1] - r; j <= c[1] + r; ++j)
          for (int k = c[2] - r; k <= c[2] + r; ++k) {
            if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
            auto it = grid_.find(key({i, j, k}));
            if (it == grid_.end()) continue;
            for (int f : it->second) {
              const double d = point_triangle_d2(q, f);
              if (d < best_d) best_d = d, best = f;
            }
          }
      // A face whose centroid lies in shell r+2 or beyond is farther than best once best has been found
      // at least two shells earlier (cells are 2 edge lengths, faces are ~1 edge wide).
      if (best >= 0 && r >= 2) break;
    }
    return best;
  }

 private:
  Vec3 centroid(std::size_t f) const { return (m_.V[m_.F[f][0]] + m_.V[m_.F[f][1]] + m_.V[m_.F[f][2]]) / 3.0; }
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = static_cast<int>(std::floor((p[k] - lo_[k]) / cell_));
    return c;
  }
  long long key(const std::array<int, 3>& c) const {
    return ((static_cast<long long>(c[0]) + 1000) * 4096 + (c[1] + 1000)) * 4096 + (c[2] + 1000);
  }
  double point_triangle_d2(const Vec3& q, int f) const {
    const Vec3 &a = m_.V[m_.F[f][0]], &b = m_.V[m_.F[f][1]], &c = m_.V[m_.F[f][2]];
    return (closest_point_on_triangle(q, a, b, c) - q).squaredNorm();
  }
  const Mesh& m_;
  Vec3 lo_;
  double cell_;
  std::unordered_map<long long, std::vector<int>> grid_;
};

// Area of mesh a (fraction) whose face label equals the label of the face of b that holds the same surface
// point (a's barycentre projected onto the analytic surface, then located in b).
inline double label_agreement(const syn::SurfaceOptions& so, const Mesh& a, const std::vector<int>& la, const Mesh& b,
                              const std::vector<int>& lb) {
  const FaceLocator loc(b);
  double agree = 0, total = 0;
  for (std::size_t f = 0; f < a.nf(); ++f) {
    const Vec3 c = (a.V[a.F[f][0]] + a.V[a.F[f][1]] + a.V[a.F[f][2]]) / 3.0;
    const int g = loc.closest_face(syn::project_to_surface(so, c));
    const double area = face_area(a, f);
    total += area;
    if (g >= 0 && la[f] == lb[g]) agree += area;
  }
  return agree / total;
}

}  // namespace geo_test
