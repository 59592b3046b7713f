#include "mesh/mesh.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <limits>
#include <numeric>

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

Mesh with_canonical_positions(const Mesh& m, const CanonicalMesh& c, const std::vector<Vec3>& V) {
  Mesh out = m;
  for (std::size_t i = 0; i < V.size(); ++i) out.V[static_cast<std::size_t>(c.vertex_original[i])] = V[i];
  return out;
}

CanonicalMesh canonical_order(const Mesh& m) {
  CanonicalMesh c;
  const int nv = static_cast<int>(m.nv()), nf = static_cast<int>(m.nf());
  c.vertex_original.resize(nv);
  std::iota(c.vertex_original.begin(), c.vertex_original.end(), 0);
  // Exact ties (duplicate positions) fall back to the input index: only those stay order-dependent.
  std::sort(c.vertex_original.begin(), c.vertex_original.end(), [&m](int a, int b) {
    const Vec3 &p = m.V[a], &q = m.V[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  });
  std::vector<int> rank(nv);
  for (int i = 0; i < nv; ++i) rank[c.vertex_original[i]] = i;
  c.mesh.V.resize(nv);
  for (int i = 0; i < nv; ++i) c.mesh.V[i] = m.V[c.vertex_original[i]];
  std::vector<Face> rotated(nf);
  std::vector<int> shift(nf);
  for (int f = 0; f < nf; ++f) {
    const Face t{rank[m.F[f][0]], rank[m.F[f][1]], rank[m.F[f][2]]};
    const int k = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
    shift[f] = k;
    rotated[f] = {t[k], t[(k + 1) % 3], t[(k + 2) % 3]};
  }
  c.face_original.resize(nf);
  std::iota(c.face_original.begin(), c.face_original.end(), 0);
  std::sort(c.face_original.begin(), c.face_original.end(),
            [&rotated](int a, int b) { return rotated[a] != rotated[b] ? rotated[a] < rotated[b] : a < b; });
  c.mesh.F.resize(nf);
  c.face_shift.resize(nf);
  for (int f = 0; f < nf; ++f) {
    c.mesh.F[f] = rotated[c.face_original[f]];
    c.face_shift[f] = shift[c.face_original[f]];
  }
  return c;
}

double principal_diagonal(const Mesh& m) {
  if (m.F.empty()) return bbox_diagonal(m);
  // Surface moments: for a uniform density on triangle abc, E[x] = (a+b+c)/3 and
  // E[x xᵀ] = (aaᵀ + bbᵀ + ccᵀ + (a+b+c)(a+b+c)ᵀ)/12.
  double area = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const Vec3 &a = m.V[m.F[f][0]], &b = m.V[m.F[f][1]], &c = m.V[m.F[f][2]];
    const double w = face_area(m, f);
    const Vec3 s = a + b + c;
    area += w;
    first += w * s / 3.0;
    second += w * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose()) / 12.0;
  }
  if (!(area > 0)) return bbox_diagonal(m);
  const Vec3 mean = first / area;
  const Eigen::Matrix3d cov = second / area - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Matrix3d axes = es.eigenvectors();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : m.V) {
    const Vec3 q = axes.transpose() * (p - mean);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).norm();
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

namespace {
Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double& s) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  s = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + s * ab;
}
}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* bary) {
  auto out = [&](const Vec3& q, double wa, double wb, double wc) {
    if (bary) *bary = Vec3(wa, wb, wc);
    return q;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return out(a, 1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return out(b, 0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return out(a + v * ab, 1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return out(c, 0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return out(a + w * ac, 1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return out(b + w * (c - b), 0, 1 - w, w);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0) || !std::isfinite(sum)) {
    // Degenerate (zero-area) triangle: the closest of its three edges.
    double s0, s1, s2;
    const Vec3 q0 = closest_on_segment(p, a, b, s0), q1 = closest_on_segment(p, b, c, s1),
               q2 = closest_on_segment(p, c, a, s2);
    const double e0 = (p - q0).squaredNorm(), e1 = (p - q1).squaredNorm(), e2 = (p - q2).squaredNorm();
    if (e0 <= e1 && e0 <= e2) return out(q0, 1 - s0, s0, 0);
    if (e1 <= e2) return out(q1, 0, 1 - s1, s1);
    return out(q2, s2, 0, 1 - s2);
  }
  const double denom = 1.0 / sum;
  const double v = vb * denom, w = vc * denom;
  return out(a + ab * v + ac * w, 1 - v - w, v, w);
}

}  // namespace umbi
