#include "mesh/mesh.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace umbi {

BBox bounding_box(const std::vector<Vec3>& points) {
  BBox b;
  if (points.empty()) return b;
  b.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  b.hi = -b.lo;
  for (const auto& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

Vec3 face_normal_area(const Mesh& m, std::size_t f) {
  const auto& t = m.F[f];
  return (m.V[t[1]] - m.V[t[0]]).cross(m.V[t[2]] - m.V[t[0]]);
}

double face_area(const Mesh& m, std::size_t f) { return 0.5 * face_normal_area(m, f).norm(); }

double surface_area(const Mesh& m) {
  double a = 0;
  for (std::size_t f = 0; f < m.nf(); ++f) a += face_area(m, f);
  return a;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.F) v += m.V[t[0]].dot(m.V[t[1]].cross(m.V[t[2]]));
  return v / 6.0;
}

double mean_edge_length(const Mesh& m) {
  // Each interior edge is seen twice; the mean over half-edges equals the mean over edges on a closed
  // mesh and is within O(boundary/total) otherwise, which is all this is used for (attack units).
  double s = 0;
  for (const auto& t : m.F)
    for (int k = 0; k < 3; ++k) s += (m.V[t[k]] - m.V[t[(k + 1) % 3]]).norm();
  return m.F.empty() ? 0.0 : s / (3.0 * static_cast<double>(m.F.size()));
}

std::vector<Vec3> vertex_normals(const Mesh& m) {
  std::vector<Vec3> n(m.nv(), Vec3::Zero());
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const Vec3 fn = face_normal_area(m, f);
    for (int k = 0; k < 3; ++k) n[m.F[f][k]] += fn;
  }
  for (auto& v : n) {
    const double l = v.norm();
    if (l > 0) v /= l;
  }
  return n;
}

void flip_orientation(Mesh& m) {
  for (auto& t : m.F) std::swap(t[1], t[2]);
}

std::size_t remove_unreferenced_vertices(Mesh& m) {
  std::vector<int> map(m.nv(), -1);
  for (const auto& t : m.F)
    for (int k = 0; k < 3; ++k) map[t[k]] = 0;
  int next = 0;
  std::vector<Vec3> V;
  V.reserve(m.nv());
  for (std::size_t i = 0; i < m.nv(); ++i)
    if (map[i] == 0) {
      map[i] = next++;
      V.push_back(m.V[i]);
    }
  const std::size_t removed = m.nv() - V.size();
  for (auto& t : m.F)
    for (int k = 0; k < 3; ++k) t[k] = map[t[k]];
  m.V = std::move(V);
  return removed;
}

std::uint64_t fingerprint(const Mesh& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  const std::uint64_t nv = m.nv(), nf = m.nf();
  mix(&nv, sizeof nv);
  mix(&nf, sizeof nf);
  for (const auto& v : m.V) mix(v.data(), 3 * sizeof(double));
  for (const auto& f : m.F) mix(f.data(), 3 * sizeof(int));
  return h;
}

}  // namespace umbi
