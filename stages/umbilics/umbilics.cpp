// Umbilic detection, classification, cancellation, scoring and selection (chapter §8.2.3–8.2.4).
// Everything here depends only on a CurvatureField; the estimator-driven one-shot lives in pipeline.cpp.
#include "umbilics/umbilics.hpp"

#include "mesh/ply.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <complex>
#include <functional>
#include <memory>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace umbi::umbilics {
namespace {

// Closest point to `target` on the faces around `region` (face, clamped barycentric).
bool project_to_faces(const Mesh& m, const Topology& t, const std::vector<int>& region, const Vec3& target, int& bf,
                      Vec3& bl) {
  double best = INFINITY;
  bf = -1;
  for (int v : region)
    for (int k = t.vf_offset[v]; k < t.vf_offset[v + 1]; ++k) {
      const int f = t.vf[k];
      const Vec3 a = m.V[m.F[f][0]], b = m.V[m.F[f][1]], c = m.V[m.F[f][2]];
      const Vec3 n = (b - a).cross(c - a);
      const double n2 = n.squaredNorm();
      if (!(n2 > 0)) continue;
      const Vec3 q = target - n.dot(target - a) / n2 * n;
      Vec3 l((b - q).cross(c - q).dot(n) / n2, (c - q).cross(a - q).dot(n) / n2, 0);
      l.z() = 1 - l.x() - l.y();
      l = l.cwiseMax(0.0);
      l /= l.sum();
      const double dist = (l.x() * a + l.y() * b + l.z() * c - target).squaredNorm();
      if (dist < best || (dist == best && f < bf)) best = dist, bf = f, bl = l;
    }
  return bf >= 0;
}


constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Angle wrapped to [−π, π].
double wrap_pi(double x) { return std::remainder(x, kTwoPi); }
// Angle wrapped to [0, 2π).
double wrap_2pi(double x) {
  double r = std::fmod(x, kTwoPi);
  if (r < 0) r += kTwoPi;
  if (r >= kTwoPi) r = 0;
  return r;
}

// Per-vertex tangent frame and the field expressed in it.
struct VertexFrame {
  Vec3 n{Vec3::UnitZ()};  // unit normal of the frame (area-weighted mesh normal)
  Vec3 x{Vec3::UnitX()};  // unit tangent reference axis (first neighbour edge, projected)
  Vec3 y{Vec3::UnitY()};  // n × x
  Vec3 dmin{Vec3::UnitX()};  // unit tangent direction of kmin, in the plane ⟂ n
  double kmin = 0, kmax = 0;
  double arg = 0;  // argument of the deviator z = (T11 − T22)/2 + i·T12 in (x, y)
};

// Any unit vector orthogonal to n.
Vec3 any_tangent(const Vec3& n) {
  Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return (a - a.dot(n) * n).normalized();
}

std::vector<VertexFrame> build_frames(const Mesh& m, const Topology& t, const curvature::CurvatureField& f) {
  const std::vector<Vec3> normals = vertex_normals(m);
  std::vector<VertexFrame> fr(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) {
    VertexFrame& q = fr[v];
    Vec3 n = normals[v];
    if (n.squaredNorm() < 0.5) n = f.normal[v];
    if (n.squaredNorm() < 1e-20) n = Vec3::UnitZ();
    q.n = n.normalized();
    Vec3 x = Vec3::Zero();
    if (t.vv_offset[v + 1] > t.vv_offset[v]) {
      const Vec3 e = m.V[t.vv[t.vv_offset[v]]] - m.V[v];
      x = e - e.dot(q.n) * q.n;
    }
    q.x = x.squaredNorm() > 1e-30 * (1.0 + m.V[v].squaredNorm()) ? x.normalized() : any_tangent(q.n);
    q.y = q.n.cross(q.x);
    // The field's principal direction of kmin, moved into this tangent plane (the field's own normal may be
    // a filtered one, eq. 8.16; the difference is a small rotation, which projection reproduces to first order).
    Vec3 d = f.dmin[v] - f.dmin[v].dot(q.n) * q.n;
    if (d.squaredNorm() < 1e-20) {
      const Vec3 dm = f.dmax[v] - f.dmax[v].dot(q.n) * q.n;
      d = dm.squaredNorm() > 1e-20 ? Vec3(dm.normalized().cross(q.n)) : q.x;
    }
    q.dmin = d.normalized();
    q.kmin = f.kmin[v];
    q.kmax = f.kmax[v];
    // 2-D tensor kmin·u uᵀ + kmax·w wᵀ with u at angle α: (T11 − T22)/2 = (kmin − kmax)/2·cos 2α,
    // T12 = (kmin − kmax)/2·sin 2α.
    const double alpha = std::atan2(q.dmin.dot(q.y), q.dmin.dot(q.x));
    const double h = 0.5 * (q.kmin - q.kmax);
    q.arg = std::atan2(h * std::sin(2 * alpha), h * std::cos(2 * alpha));
  }
  return fr;
}

// Polar angle of the edge v→w projected into v's tangent frame.
double edge_angle(const Mesh& m, const VertexFrame& q, int v, int w) {
  const Vec3 e = m.V[w] - m.V[v];
  return std::atan2(e.dot(q.y), e.dot(q.x));
}

// Real roots of the monic-or-not cubic p3·u³ + p2·u² + p1·u + p0 via companion-matrix eigenvalues.
std::vector<double> real_cubic_roots(double p3, double p2, double p1, double p0) {
  std::vector<double> out;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  C(1, 0) = 1.0;
  C(2, 1) = 1.0;
  C(0, 2) = -p0 / p3;
  C(1, 2) = -p1 / p3;
  C(2, 2) = -p2 / p3;
  Eigen::EigenSolver<Eigen::Matrix3d> es(C, false);
  for (int i = 0; i < 3; ++i) {
    const std::complex<double> r = es.eigenvalues()[i];
    if (std::abs(r.imag()) <= 1e-6 * (1.0 + std::abs(r.real()))) out.push_back(r.real());
  }
  return out;
}


// Expresses the deviator Jacobian J = [[∂f/∂x, ∂f/∂y], [∂g/∂x, ∂g/∂y]] (f = (T11 − T22)/2, g = T12, per mesh
// unit), known in the tangent frame (e1, e2), in the frame of u's triangle (its normal, edge AB) and stores
// it as a, b, c, d, δ and the separatrices. A frame turned by φ sees positions turned by −φ and the spin-2
// deviator by −2φ: J' = R(−2φ)·J·R(φ). δ = det J is unchanged.
void set_gradient(const Mesh& m, const Vec3& e1, const Vec3& e2, const Eigen::Matrix2d& J, bool separatrices,
                  Umbilic& u) {
  const Face& F = m.F[u.triangle];
  const Vec3 f1 = (m.V[F[1]] - m.V[F[0]]).normalized();
  const double phi = std::atan2(f1.dot(e2), f1.dot(e1));
  auto rot = [](double a) {
    Eigen::Matrix2d R;
    R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    return R;
  };
  const Eigen::Matrix2d Jn = rot(-2 * phi) * J * rot(phi);
  u.a = Jn(0, 0);
  u.b = Jn(0, 1);
  u.c = Jn(1, 0);
  u.d = Jn(1, 1);
  u.delta = u.a * u.d - u.b * u.c;
  if (separatrices) u.separatrix_angles = separatrix_angles(u.a, u.b, u.c, u.d);
}

// Mesh-connected vertices within R of p (seeds: the triangle's corners, in corner order; a depth-first walk in
// a fixed order), kept when `facing(w)` holds — reached through the mesh so that the other side of a thin
// part is not taken.
std::vector<int> disc_region(const Mesh& m, const Topology& t, int tri, const Vec3& p, double R,
                             const std::function<bool(int)>& facing) {
  std::vector<int> region, stack;
  std::vector<int> seen;
  for (int k = 0; k < 3; ++k) {
    region.push_back(m.F[tri][k]);
    stack.push_back(m.F[tri][k]);
    seen.push_back(m.F[tri][k]);
  }
  std::sort(seen.begin(), seen.end());
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int k = t.vv_offset[v]; k < t.vv_offset[v + 1]; ++k) {
      const int w = t.vv[k];
      auto it = std::lower_bound(seen.begin(), seen.end(), w);
      if (it != seen.end() && *it == w) continue;
      seen.insert(it, w);
      if ((m.V[w] - p).norm() > R || !facing(w)) continue;
      region.push_back(w);
      stack.push_back(w);
    }
  }
  return region;
}

// Least-squares refinement of one umbilic (DetectOptions::refine_*): see the header.
void refine_umbilic(const Mesh& m, const Topology& t, const std::vector<VertexFrame>& fr,
                    const curvature::CurvatureField& field, double R, bool separatrices, Umbilic& u) {
  const int f0 = u.triangle;
  const int A = m.F[f0][0], B = m.F[f0][1], C = m.F[f0][2];
  const Vec3 e1 = (m.V[B] - m.V[A]).normalized();
  const Vec3 e3 = (m.V[B] - m.V[A]).cross(m.V[C] - m.V[A]).normalized();
  const Vec3 e2 = e3.cross(e1);
  const Vec3 p0 = u.position;
  // Vertices within R of p0 facing the same way.
  const std::vector<int> region = disc_region(m, t, f0, p0, R, [&](int w) { return fr[w].n.dot(e3) >= 0.5; });
  if (region.size() < 12) return;
  // Weighted least squares, basis 1, x, y, x², xy, y² (coordinates scaled by R for conditioning).
  Eigen::MatrixXd M(region.size(), 6);
  Eigen::MatrixXd rhs(region.size(), 2);
  for (std::size_t i = 0; i < region.size(); ++i) {
    const int w = region[i];
    const VertexFrame& q = fr[w];
    const Vec3 d = Eigen::Quaterniond::FromTwoVectors(q.n, e3) * q.dmin;
    const double alpha = std::atan2(d.dot(e2), d.dot(e1));
    const double h = 0.5 * (q.kmin - q.kmax);
    const double x = (m.V[w] - p0).dot(e1) / R, y = (m.V[w] - p0).dot(e2) / R;
    const double r2 = std::min(1.0, x * x + y * y);
    const double wt = (1 - r2) * (1 - r2) + 1e-3;  // smooth taper to the rim of the disc
    M.row(i) << wt, wt * x, wt * y, wt * x * x, wt * x * y, wt * y * y;
    rhs(i, 0) = wt * h * std::cos(2 * alpha);
    rhs(i, 1) = wt * h * std::sin(2 * alpha);
  }
  const Eigen::MatrixXd coef = M.colPivHouseholderQr().solve(rhs);  // 6 × 2
  if (!coef.allFinite()) return;
  auto eval = [&](const Eigen::Vector2d& p, Eigen::Vector2d& val, Eigen::Matrix2d& J) {
    const double x = p.x(), y = p.y();
    for (int c = 0; c < 2; ++c) {
      val[c] = coef(0, c) + coef(1, c) * x + coef(2, c) * y + coef(3, c) * x * x + coef(4, c) * x * y + coef(5, c) * y * y;
      J(c, 0) = coef(1, c) + 2 * coef(3, c) * x + coef(4, c) * y;
      J(c, 1) = coef(2, c) + coef(4, c) * x + 2 * coef(5, c) * y;
    }
  };
  Eigen::Vector2d p = Eigen::Vector2d::Zero(), val;
  Eigen::Matrix2d J;
  for (int it = 0; it < 20; ++it) {
    eval(p, val, J);
    if (std::abs(J.determinant()) < 1e-300) return;
    const Eigen::Vector2d step = J.inverse() * val;
    p -= step;
    if (!p.allFinite() || p.norm() > 0.5) return;  // no zero near the triangle's: keep the triangle's
    if (step.norm() < 1e-12) break;
  }
  eval(p, val, J);
  // Back onto the mesh: closest point among the region's faces to p0 + R(x e1 + y e2).
  const Vec3 target = p0 + R * (p.x() * e1 + p.y() * e2);
  int bf = -1;
  Vec3 bl;
  project_to_faces(m, t, region, target, bf, bl);
  if (bf < 0) return;
  constexpr double kInside = 1e-6;
  bl = bl.cwiseMax(kInside);
  bl /= bl.sum();
  u.triangle = bf;
  u.barycentric = bl;
  const Face& F = m.F[bf];
  u.position = bl[0] * m.V[F[0]] + bl[1] * m.V[F[1]] + bl[2] * m.V[F[2]];
  u.H = bl[0] * field.mean(F[0]) + bl[1] * field.mean(F[1]) + bl[2] * field.mean(F[2]);
  u.kappa = 0;
  for (int k = 0; k < 3; ++k) u.kappa += bl[k] * 0.5 * (fr[F[k]].kmin + fr[F[k]].kmax);
  // Gradients at the fitted zero, per mesh unit, moved to the frame of the triangle now holding it.
  set_gradient(m, e1, e2, J / R, separatrices, u);
}

}  // namespace

std::vector<double> separatrix_angles(double a, double b, double c, double d) {
  // eq. 8.12 in homogeneous form P(θ) = d s³ + (c + 2b) s² k + (2a − d) s k² − c k³, (k, s) = (cos θ, sin θ):
  // the directions where one eigenvector of the linearised field (eq. 8.9) is radial.
  const double q3 = d, q2 = c + 2 * b, q1 = 2 * a - d, q0 = -c;
  const double scale = std::max({std::abs(q3), std::abs(q2), std::abs(q1), std::abs(q0)});
  std::vector<double> theta;
  if (!(scale > 0) || !std::isfinite(scale)) return theta;
  auto P = [&](double th) {
    const double k = std::cos(th), s = std::sin(th);
    return ((q3 * s + q2 * k) * s + q1 * k * k) * s + q0 * k * k * k;
  };
  auto dP = [&](double th) {
    const double k = std::cos(th), s = std::sin(th);
    // d/dθ with dk = −s, ds = k.
    return 3 * q3 * s * s * k + q2 * (2 * s * k * k - s * s * s) + q1 * (k * k * k - 2 * s * s * k) - 3 * q0 * k * k * s;
  };
  if (std::abs(q3) >= std::abs(q0)) {
    for (double u : real_cubic_roots(q3, q2, q1, q0)) theta.push_back(std::atan(u));
  } else {
    // Divide by u³: roots in w = cot θ, well-conditioned when the leading coefficient is small.
    for (double w : real_cubic_roots(q0, q1, q2, q3)) theta.push_back(std::atan2(1.0, w));
  }
  for (double& th : theta) {
    for (int it = 0; it < 4; ++it) {  // Newton polish on P(θ) itself
      const double g = dP(th);
      if (std::abs(g) < 1e-14 * scale) break;
      th -= P(th) / g;
    }
    th = std::remainder(th, kPi);  // [−π/2, π/2]
    if (th >= 0.5 * kPi) th -= kPi;
  }
  std::sort(theta.begin(), theta.end());
  // Merge numerically coincident roots (double roots come back as two close real parts).
  std::vector<double> out;
  for (double th : theta)
    if (out.empty() || th - out.back() > 1e-7) out.push_back(th);
  if (out.size() > 1 && out.front() + kPi - out.back() < 1e-7) out.pop_back();
  return out;
}

namespace {
std::vector<int> surviving_pairs(const Mesh& m, const std::vector<Umbilic>& raw) {
  // Vertex → umbilics whose triangle contains it.
  std::vector<std::pair<int, int>> at;  // (vertex, umbilic)
  at.reserve(3 * raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    for (int k = 0; k < 3; ++k) at.emplace_back(m.F[raw[i].triangle][k], static_cast<int>(i));
  std::sort(at.begin(), at.end());
  std::vector<std::tuple<double, int, int>> pairs;  // (distance², wedge, trisector)
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!raw[i].wedge) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = m.F[raw[i].triangle][k];
      auto it = std::lower_bound(at.begin(), at.end(), std::make_pair(v, -1));
      for (; it != at.end() && it->first == v; ++it) {
        const Umbilic& u = raw[it->second];
        if (u.wedge) continue;
        pairs.emplace_back((u.position - raw[i].position).squaredNorm(), static_cast<int>(i), it->second);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<char> gone(raw.size(), 0);
  for (const auto& [d2, i, j] : pairs) {
    if (gone[i] || gone[j]) continue;
    gone[i] = gone[j] = 1;
  }
  std::vector<int> out;
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (!gone[i]) out.push_back(static_cast<int>(i));
  return out;
}
}  // namespace

std::vector<Umbilic> cancel_pairs(const Mesh& m, const std::vector<Umbilic>& raw) {
  std::vector<Umbilic> out;
  for (int i : surviving_pairs(m, raw)) out.push_back(raw[i]);
  return out;
}

ScaleUmbilics detect_at_scale(const Mesh& m, const Topology& t, const curvature::CurvatureField& field,
                              const DetectOptions& o, long euler_characteristic) {
  if (field.size() != m.nv() || field.dmin.size() != m.nv() || field.dmax.size() != m.nv() ||
      field.kmax.size() != m.nv() || field.normal.size() != m.nv())
    throw std::invalid_argument("umbilics::detect_at_scale: curvature field has " + std::to_string(field.size()) +
                                " entries for a mesh of " + std::to_string(m.nv()) + " vertices");
  if (t.face_edges.size() != m.nf())
    throw std::invalid_argument("umbilics::detect_at_scale: topology does not belong to this mesh");

  ScaleUmbilics out;
  out.euler_characteristic = euler_characteristic;
  const std::vector<VertexFrame> fr = build_frames(m, t, field);

  // Polar angle φ_v(w) of every edge v→w in v's frame, stored like Topology::vv. Normally the angle of the
  // edge projected into the tangent plane. Where that projection folds the one-ring over (the corners do not
  // tile the plane once), the angles are instead the vertex's intrinsic cone angles rescaled to 2π
  // (cumulative 3-D corner angles × 2π/Θ_v, the reference edge at 0): the corners then always sum to 2π,
  // which is all the Poincaré–Hopf identity needs.
  std::vector<double> ang(t.vv.size());
  for (std::size_t v = 0; v < m.nv(); ++v)
    for (int k = t.vv_offset[v]; k < t.vv_offset[v + 1]; ++k)
      ang[k] = edge_angle(m, fr[v], static_cast<int>(v), t.vv[k]);
  auto slot = [&](int v, int w) {
    const auto b = t.vv.begin() + t.vv_offset[v], e = t.vv.begin() + t.vv_offset[v + 1];
    return static_cast<int>(std::lower_bound(b, e, w) - t.vv.begin());
  };
  auto corner = [&](std::size_t f, int k) {  // β at corner k: from edge v→next to edge v→prev, CCW
    const int u = m.F[f][(k + 2) % 3], v = m.F[f][k], w = m.F[f][(k + 1) % 3];
    return wrap_2pi(ang[slot(v, u)] - ang[slot(v, w)]);
  };
  const std::vector<char> on_boundary = t.boundary_vertices();
  {
    std::vector<double> corner_sum(m.nv(), 0.0);
    for (std::size_t f = 0; f < m.nf(); ++f)
      for (int k = 0; k < 3; ++k) corner_sum[m.F[f][k]] += corner(f, k);
    for (std::size_t v = 0; v < m.nv(); ++v) {
      const int nf = t.vf_offset[v + 1] - t.vf_offset[v];
      if (on_boundary[v] || nf == 0 || std::abs(corner_sum[v] - kTwoPi) <= 1e-6) continue;
      ++out.folded_vertices;
      // Walk the fan CCW: in face (u, v, w) the corner at v turns from edge v→w to edge v→u.
      if (nf != t.valence(static_cast<int>(v))) {
        ++out.unresolved_folds;
        continue;
      }
      std::vector<std::pair<int, double>> next(nf);  // per neighbour slot: (next neighbour, 3-D corner angle)
      std::vector<char> has(nf, 0);
      for (int k = t.vf_offset[v]; k < t.vf_offset[v + 1]; ++k) {
        const int f = t.vf[k];
        int c = 0;
        while (m.F[f][c] != static_cast<int>(v)) ++c;
        const int u = m.F[f][(c + 2) % 3], w = m.F[f][(c + 1) % 3];
        const Vec3 a = m.V[w] - m.V[v], b = m.V[u] - m.V[v];
        const int sw = slot(static_cast<int>(v), w) - t.vv_offset[v];
        next[sw] = {u, std::atan2(a.cross(b).norm(), a.dot(b))};
        has[sw] = 1;
      }
      double theta = 0;
      for (int i = 0; i < nf; ++i) theta += next[i].second;
      std::vector<double> phi(nf, -1.0);
      int cur = t.vv[t.vv_offset[v]], steps = 0;
      double acc = 0;
      bool ok = theta > 0 && std::all_of(has.begin(), has.end(), [](char h) { return h != 0; });
      while (ok && steps < nf) {
        const int sc = slot(static_cast<int>(v), cur) - t.vv_offset[v];
        if (phi[sc] >= 0) {
          ok = false;
          break;
        }
        phi[sc] = acc * kTwoPi / theta;
        acc += next[sc].second;
        cur = next[sc].first;
        ++steps;
      }
      ok = ok && cur == t.vv[t.vv_offset[v]];
      if (!ok) {
        ++out.unresolved_folds;
        continue;
      }
      for (int i = 0; i < nf; ++i) ang[t.vv_offset[v] + i] = phi[i];
    }
  }

  // Per undirected edge a < b: the discrete Levi-Civita transport ρ_ab (a direction at angle α in a's
  // frame continues as α + ρ_ab in b's frame) and the turning Δ_ab of the deviator along the edge, taken as
  // the shortest rotation, after transport (the deviator is spin-2, hence 2ρ).
  std::vector<double> turn(t.num_edges());
  for (std::size_t e = 0; e < t.num_edges(); ++e) {
    const int a = t.edges[e][0], b = t.edges[e][1];
    const double rho = ang[slot(b, a)] - ang[slot(a, b)] + kPi;
    turn[e] = wrap_pi(fr[b].arg - fr[a].arg - 2 * rho);
  }
  // Face holonomy Ω_f = Σβ − π; Σ_f Ω_f = 2πχ on a closed mesh because each vertex's corners sum to 2π.
  std::vector<double> holonomy(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) holonomy[f] = corner(f, 0) + corner(f, 1) + corner(f, 2) - kPi;

  for (std::size_t f = 0; f < m.nf(); ++f) {
    double w = 2 * holonomy[f];
    for (int k = 0; k < 3; ++k) {
      // face_edges[f][k] is opposite F[f][k], i.e. runs F[f][k+1] → F[f][k+2] in the face's order.
      const int e = t.face_edges[f][k];
      const int from = m.F[f][(k + 1) % 3];
      w += (t.edges[e][0] == from) ? turn[e] : -turn[e];
    }
    const long winding = std::lround(w / kTwoPi);
    if (winding == 0) continue;

    // The umbilic of this triangle: eq. 8.6 in the triangle frame (normal, edge AB).
    Umbilic u;
    u.triangle = static_cast<int>(f);
    u.wedge = winding > 0;  // index = winding/2 (eq. 8.11)
    const int A = m.F[f][0], B = m.F[f][1], C = m.F[f][2];
    const Vec3 e1 = (m.V[B] - m.V[A]).normalized();
    const Vec3 e3 = (m.V[B] - m.V[A]).cross(m.V[C] - m.V[A]).normalized();
    const Vec3 e2 = e3.cross(e1);
    double fv[3], gv[3], mv[3];
    for (int k = 0; k < 3; ++k) {
      const VertexFrame& q = fr[m.F[f][k]];
      // Minimal rotation of the vertex tangent plane onto the triangle plane, applied to the kmin direction.
      const Eigen::Quaterniond rot = Eigen::Quaterniond::FromTwoVectors(q.n, e3);
      const Vec3 d = rot * q.dmin;
      const double alpha = std::atan2(d.dot(e2), d.dot(e1));
      const double h = 0.5 * (q.kmin - q.kmax);
      fv[k] = h * std::cos(2 * alpha);  // (T11 − T22)/2
      gv[k] = h * std::sin(2 * alpha);  // T12
      mv[k] = 0.5 * (q.kmin + q.kmax);  // (T11 + T22)/2
    }
    // 2-D positions in the frame and the (constant) gradients of the linear interpolants (eqs. 8.7–8.8).
    const Eigen::Vector2d PB((m.V[B] - m.V[A]).dot(e1), 0.0);
    const Eigen::Vector2d PC((m.V[C] - m.V[A]).dot(e1), (m.V[C] - m.V[A]).dot(e2));
    Eigen::Matrix2d E;
    E.row(0) = PB.transpose();
    E.row(1) = PC.transpose();
    const Eigen::Matrix2d Einv = E.inverse();
    const Eigen::Vector2d gf = Einv * Eigen::Vector2d(fv[1] - fv[0], fv[2] - fv[0]);
    const Eigen::Vector2d gg = Einv * Eigen::Vector2d(gv[1] - gv[0], gv[2] - gv[0]);
    u.a = gf.x();
    u.b = gf.y();
    u.c = gg.x();
    u.d = gg.y();
    u.delta = u.a * u.d - u.b * u.c;  // eq. 8.10
    if ((u.delta > 0) != u.wedge) ++out.sign_mismatches;
    // Common zero of eq. 8.9: [a b; c d]·p = −(f_A, g_A) (A is the frame origin).
    Eigen::Vector3d lam(1.0 / 3, 1.0 / 3, 1.0 / 3);
    if (u.delta != 0 && std::isfinite(u.delta)) {
      Eigen::Matrix2d J;
      J << u.a, u.b, u.c, u.d;
      const Eigen::Vector2d p = J.inverse() * Eigen::Vector2d(-fv[0], -gv[0]);
      // p = λ_B·PB + λ_C·PC  ⇔  Eᵀ(λ_B, λ_C) = p.
      const Eigen::Vector2d bc = E.transpose().inverse() * p;
      lam = Eigen::Vector3d(1.0 - bc.x() - bc.y(), bc.x(), bc.y());
    }
    // Keep the point strictly inside (the winding says the zero is here; a solve landing a hair outside
    // comes from the triangle frame differing slightly from the vertex frames).
    constexpr double kInside = 1e-6;
    if (!lam.allFinite() || lam.minCoeff() < 0) ++out.clamped;
    if (!lam.allFinite()) lam = Eigen::Vector3d::Constant(1.0 / 3);
    lam = lam.cwiseMax(kInside);
    lam /= lam.sum();
    u.barycentric = lam;
    u.position = lam[0] * m.V[A] + lam[1] * m.V[B] + lam[2] * m.V[C];
    u.kappa = lam[0] * mv[0] + lam[1] * mv[1] + lam[2] * mv[2];
    u.H = lam[0] * field.mean(A) + lam[1] * field.mean(B) + lam[2] * field.mean(C);
    if (o.separatrices) u.separatrix_angles = separatrix_angles(u.a, u.b, u.c, u.d);
    // |winding| = 2 (two same-type umbilics merged in one triangle, an integer-index point of eq. 8.15) can
    // only come from a large holonomy (needle triangles, intrinsic angles at folds): counted as two.
    if (std::abs(winding) > 1) {
      ++out.multiple_windings;
      for (long k = 1; k < std::min(std::abs(winding), 3L); ++k) out.raw.push_back(u);
    }
    out.raw.push_back(std::move(u));
  }

  if (o.simplify) {
    out.kept = surviving_pairs(m, out.raw);
  } else {
    out.kept.resize(out.raw.size());
    for (std::size_t i = 0; i < out.raw.size(); ++i) out.kept[i] = static_cast<int>(i);
  }
  for (int i : out.kept) out.simplified.push_back(out.raw[i]);
  const double R = std::min(std::max(o.refine_edges * mean_edge_length(m), o.refine_ball * field.radius),
                            o.refine_max_percent / 100.0 * principal_diagonal(m));
  if (R > 0)
    for (Umbilic& u : out.simplified) refine_umbilic(m, t, fr, field, R, o.separatrices, u);
  for (const Umbilic& u : out.simplified) (u.wedge ? out.wedges : out.trisectors)++;
  out.residual = 0.5 * (out.wedges - out.trisectors) - static_cast<double>(euler_characteristic);
  return out;
}

// ---------------------------------------------------------------------------------------------------------
// Selection.
namespace {

// Uniform-grid point index for "is there a point within r" queries; deterministic (sorted keys).
class PointGrid {
 public:
  PointGrid(const std::vector<Vec3>& pts, double cell) : pts_(pts), cell_(cell) {
    keys_.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) keys_.emplace_back(key(cell_of(pts[i])), static_cast<int>(i));
    std::sort(keys_.begin(), keys_.end());
  }
  // Calls fn(i) for every point within r (r <= cell) of p.
  template <class Fn>
  void for_near(const Vec3& p, double r, Fn&& fn) const {
    const Eigen::Vector3i c = cell_of(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const std::uint64_t k = key(c + Eigen::Vector3i(dx, dy, dz));
          auto it = std::lower_bound(keys_.begin(), keys_.end(), std::make_pair(k, -1));
          for (; it != keys_.end() && it->first == k; ++it)
            if ((pts_[it->second] - p).squaredNorm() <= r * r) fn(it->second);
        }
  }

 private:
  Eigen::Vector3i cell_of(const Vec3& p) const {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
                           static_cast<int>(std::floor(p.z() / cell_)));
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    auto u = [](int x) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(x) & 0x1fffffu); };
    return (u(c.x()) << 42) | (u(c.y()) << 21) | u(c.z());
  }
  const std::vector<Vec3>& pts_;
  double cell_;
  std::vector<std::pair<std::uint64_t, int>> keys_;
};


// SelectOptions::refine_edges: the umbilic of a degree-4 height-function fit. Returns false (u unchanged)
// when the fit is under-determined, Newton fails, or the zero is far or of the other type.
bool refine_by_jet(const Mesh& m, const Topology& t, const std::vector<Vec3>& normals, double R, Umbilic& u,
                   double* residual = nullptr) {
  const Face& F0 = m.F[u.triangle];
  const Vec3 n = (m.V[F0[1]] - m.V[F0[0]]).cross(m.V[F0[2]] - m.V[F0[0]]).normalized();
  const Vec3 e1 = any_tangent(n), e2 = n.cross(e1);
  const Vec3 p0 = u.position;
  const std::vector<int> region = disc_region(m, t, u.triangle, p0, R, [&](int w) { return normals[w].dot(n) >= 0.5; });
  constexpr int kTerms = 15;  // x^i y^j, i + j <= 4
  if (static_cast<int>(region.size()) < 2 * kTerms) return false;
  Eigen::MatrixXd M(region.size(), kTerms);
  Eigen::VectorXd z(region.size());
  for (std::size_t r = 0; r < region.size(); ++r) {
    const Vec3 d = (m.V[region[r]] - p0) / R;
    const double x = d.dot(e1), y = d.dot(e2);
    const double r2 = std::min(1.0, x * x + y * y);
    const double w = (1 - r2) * (1 - r2) + 0.05;
    int c = 0;
    for (int deg = 0; deg <= 4; ++deg)
      for (int j = 0; j <= deg; ++j) M(r, c++) = w * std::pow(x, deg - j) * std::pow(y, j);
    z[r] = w * d.dot(n);
  }
  const Eigen::VectorXd h = M.colPivHouseholderQr().solve(z);
  if (!h.allFinite()) return false;
  if (residual) {  // RMS of the height residuals, mesh units (the weights divided out)
    double ss = 0;
    const Eigen::VectorXd e = M * h - z;
    for (std::size_t r = 0; r < region.size(); ++r) {
      const double x = e[r] / M(r, 0);  // M(r, 0) = w·x⁰y⁰ = w
      ss += x * x;
    }
    *residual = R * std::sqrt(ss / static_cast<double>(region.size()));
  }
  // Derivatives of the fitted height (unit-R coordinates) and the deviator of the symmetrised shape operator
  // I^{-1/2} II I^{-1/2}, whose zero is the umbilic (II = κ I).
  auto deviator = [&](double x, double y) {
    double hx = 0, hy = 0, hxx = 0, hxy = 0, hyy = 0;
    int c = 0;
    for (int deg = 0; deg <= 4; ++deg)
      for (int j = 0; j <= deg; ++j, ++c) {
        const int i = deg - j;
        const double k = h[c];
        auto P = [](double b, int e) { return e < 0 ? 0.0 : std::pow(b, e); };
        hx += k * i * P(x, i - 1) * P(y, j);
        hy += k * j * P(x, i) * P(y, j - 1);
        hxx += k * i * (i - 1) * P(x, i - 2) * P(y, j);
        hxy += k * i * j * P(x, i - 1) * P(y, j - 1);
        hyy += k * j * (j - 1) * P(x, i) * P(y, j - 2);
      }
    const double W = std::sqrt(1 + hx * hx + hy * hy);
    Eigen::Matrix2d I, II;
    I << 1 + hx * hx, hx * hy, hx * hy, 1 + hy * hy;
    II << hxx / W, hxy / W, hxy / W, hyy / W;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(I);
    const Eigen::Matrix2d Is = es.eigenvectors() * es.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() *
                               es.eigenvectors().transpose();
    const Eigen::Matrix2d S = Is * II * Is;
    return Eigen::Vector2d(0.5 * (S(0, 0) - S(1, 1)), S(0, 1));
  };
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  Eigen::Matrix2d J;
  constexpr double kStep = 1e-5;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d val = deviator(p.x(), p.y());
    J.col(0) = (deviator(p.x() + kStep, p.y()) - deviator(p.x() - kStep, p.y())) / (2 * kStep);
    J.col(1) = (deviator(p.x(), p.y() + kStep) - deviator(p.x(), p.y() - kStep)) / (2 * kStep);
    if (!(std::abs(J.determinant()) > 0)) return false;
    const Eigen::Vector2d step = J.inverse() * val;
    p -= step;
    if (!p.allFinite() || p.norm() > 0.5) return false;
    if (step.norm() < 1e-10) break;
  }
  if ((J.determinant() > 0) != u.wedge) return false;  // the fit sees the other type: keep the detection
  double hz = 0;
  {
    int c = 0;
    for (int deg = 0; deg <= 4; ++deg)
      for (int j = 0; j <= deg; ++j) hz += h[c++] * std::pow(p.x(), deg - j) * std::pow(p.y(), j);
  }
  const Vec3 target = p0 + R * (p.x() * e1 + p.y() * e2 + hz * n);
  int bf;
  Vec3 bl;
  if (!project_to_faces(m, t, region, target, bf, bl)) return false;
  constexpr double kInside = 1e-6;
  bl = bl.cwiseMax(kInside);
  bl /= bl.sum();
  u.triangle = bf;
  u.barycentric = bl;
  const Face& F = m.F[bf];
  u.position = bl[0] * m.V[F[0]] + bl[1] * m.V[F[1]] + bl[2] * m.V[F[2]];
  // The fitted surface's deviator gradient (its curvature per unit R → per mesh unit: ÷ R²).
  set_gradient(m, e1, e2, J / (R * R), true, u);
  return true;
}

}  // namespace

SelectionScales::SelectionScales(const Mesh& m, const SelectOptions& o)
    : diagonal(principal_diagonal(m)),
      mean_edge(m.nf() > 0 ? mean_edge_length(m) : 0.0),
      candidate_min(std::max(o.candidate_min_edges * mean_edge / diagonal * 100, o.candidate_min_percent)),
      candidate_max(o.candidate_max_percent),
      vote_min_edges(o.vote_min_edges),
      vote_min_percent(o.vote_min_percent) {}

bool SelectionScales::votes(double pct) const {
  return pct / 100.0 * diagonal >= vote_min_edges * mean_edge && pct >= vote_min_percent;
}

bool SelectionScales::candidate(double pct) const { return pct >= candidate_min && pct <= candidate_max; }

namespace {

// select_robust in three steps, so that select_hypotheses can vary the middle one: every simplified umbilic
// scored (§8.2.4), the candidates the keep rule admits in rank order (and those one vote short), then the
// suppression, then the finishing (track-down, fit, suppression on the final positions).
struct Ranking {
  explicit Ranking(const Mesh& m, const SelectOptions& o) : roles(m, o) {}
  SelectionScales roles;
  double match = 0, nms = 0;
  std::vector<Umbilic> all;
  std::vector<int> cand;       // indices into all: score >= keep at a candidate scale, in rank order
  std::vector<int> near_miss;  // score == keep − 1 at a candidate scale, in rank order
};

Ranking rank_candidates(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o) {
  if (!(o.match_percent > 0) || !(o.nms_percent >= 0))
    throw std::invalid_argument("umbilics::select_robust: match_percent must be > 0 and nms_percent >= 0");
  Ranking r(m, o);
  const SelectionScales& roles = r.roles;
  const double diag = roles.diagonal;  // rotation-invariant, like the curvature scales
  const double match = r.match = std::max(o.match_percent / 100.0 * diag, o.match_edges * roles.mean_edge);
  r.nms = o.nms_percent / 100.0 * diag;

  // Per scale, per type, a grid of positions.
  struct TypeGrid {
    std::vector<Vec3> pts;
    std::unique_ptr<PointGrid> grid;
  };
  std::vector<std::array<TypeGrid, 2>> grids(scales.size());
  for (std::size_t s = 0; s < scales.size(); ++s) {
    for (const Umbilic& u : scales[s].simplified) grids[s][u.wedge ? 1 : 0].pts.push_back(u.position);
    for (auto& g : grids[s]) g.grid = std::make_unique<PointGrid>(g.pts, match);
  }

  // votes[s]: whether scale s confirms umbilics (SelectOptions::vote_*).
  std::vector<char> votes(scales.size(), 0);
  int nvote = 0;
  for (std::size_t s = 0; s < scales.size(); ++s) {
    votes[s] = roles.votes(scales[s].radius_percent);
    nvote += votes[s];
  }
  // Score (§8.2.4): number of scales (its own included) with an umbilic of the same type within `match`.
  std::vector<Umbilic>& all = r.all;
  for (std::size_t s = 0; s < scales.size(); ++s) {
    for (Umbilic u : scales[s].simplified) {
      u.scale = static_cast<int>(s);
      int score = 0;
      for (std::size_t s2 = 0; s2 < scales.size(); ++s2) {
        if (!votes[s2]) continue;
        bool found = false;
        grids[s2][u.wedge ? 1 : 0].grid->for_near(u.position, match, [&](int) { found = true; });
        score += found ? 1 : 0;
      }
      u.score = score;
      all.push_back(std::move(u));
    }
  }
  int best = 0;
  for (const Umbilic& u : all) best = std::max(best, u.score);
  const int keep = std::max(std::min(o.min_score, nvote), best - o.score_slack);

  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (!roles.candidate(scales[all[i].scale].radius_percent)) continue;
    if (all[i].score >= keep) r.cand.push_back(i);
    else if (all[i].score == keep - 1) r.near_miss.push_back(i);
  }
  const auto ranked_before = [&o, &all](int i, int j) {
    const Umbilic *x = &all[i], *y = &all[j];
    if (o.rank_by_score && x->score != y->score) return x->score > y->score;
    const double hx = std::abs(x->H), hy = std::abs(y->H);
    if (hx != hy) return hx > hy;
    if (x->score != y->score) return x->score > y->score;
    if (x->scale != y->scale) return x->scale < y->scale;
    return x->triangle < y->triangle;
  };
  std::sort(r.cand.begin(), r.cand.end(), ranked_before);
  std::sort(r.near_miss.begin(), r.near_miss.end(), ranked_before);
  return r;
}

// Non-maximum suppression over `order` (indices into r.all, rank order): a candidate survives unless a survivor
// lies within the suppression radius. skip(i): candidates left out altogether.
std::vector<Umbilic> suppress(const Ranking& r, const std::vector<int>& order, int max_selected,
                              const std::function<bool(int)>& skip = {}) {
  std::vector<Umbilic> out;
  for (int i : order) {
    if (skip && skip(i)) continue;
    const Umbilic& u = r.all[i];
    if (std::any_of(out.begin(), out.end(), [&](const Umbilic& s) { return (s.position - u.position).squaredNorm() < r.nms * r.nms; }))
      continue;
    out.push_back(u);
    if (max_selected > 0 && static_cast<int>(out.size()) >= max_selected) break;
  }
  return out;
}

std::vector<Umbilic> finish_selection(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o, const Ranking& r,
                                      std::vector<Umbilic> out) {
  const SelectionScales& roles = r.roles;
  const double diag = roles.diagonal, match = r.match, nms = r.nms;
  const double min_percent = roles.candidate_min;
  // Position from the finest candidate scale that still shows the point: the NMS winner may come from a large
  // ball, which drags the zero (∝ r²) farther than the final fit can reach on fine meshes (1.7 % of the
  // diagonal at 40k vertices). Step down one scale at a time to the nearest umbilic of the same type within
  // the matching distance, not below the candidates' smallest scale (going lower, to scales an attack does
  // not preserve, costs repeatability: bunny00 mean 0.80 → 0.72). The score stays the candidate's.
  if (o.track_down) {
    const double area = m.nf() > 0 ? surface_area(m) : 0.0;
    const double min_radius = min_percent / 100.0 * diag;  // the candidates' smallest scale
    for (Umbilic& u : out) {
      for (int s = u.scale - 1; s >= 0; --s) {
        if (scales[s].radius_percent / 100.0 * diag < min_radius ||
            scales[s].radius_percent > scales[u.scale].radius_percent)
          break;
        const Umbilic* best_u = nullptr;
        double best_d = match * match;
        for (const Umbilic& x : scales[s].simplified) {
          if (x.wedge != u.wedge) continue;
          const double d = (x.position - u.position).squaredNorm();
          if (d <= best_d) best_d = d, best_u = &x;
        }
        if (!best_u) break;
        // Stop where that scale's umbilics are so dense that one lies within the matching distance by chance
        // (λ = n·π·match²/A expected; noisy or fine scales): the nearest one there says nothing.
        if (o.track_max_chance > 0 && area > 0) {
          int n = 0;
          for (const Umbilic& x : scales[s].simplified) n += x.wedge == u.wedge;
          if (n * std::numbers::pi * match * match / area > o.track_max_chance) break;
        }
        const int score = u.score;
        u = *best_u;
        u.scale = s;
        u.score = score;
      }
    }
    // Two selected points tracked down to the same umbilic: keep the first in rank order.
    std::vector<Umbilic> unique;
    for (const Umbilic& u : out)
      if (std::none_of(unique.begin(), unique.end(), [&](const Umbilic& x) { return x.position == u.position; }))
        unique.push_back(u);
    out = std::move(unique);
  }
  if (o.refine_edges > 0 && !out.empty() && m.nf() > 0) {
    const Topology t = Topology::build(m);
    const std::vector<Vec3> normals = vertex_normals(m);
    const double R = o.refine_edges * roles.mean_edge;
    const double noisy = o.refine_noise_edges * roles.mean_edge;
    const double Rn = std::max(o.refine_noisy_edges, o.refine_edges) * roles.mean_edge;
    for (Umbilic& u : out) {  // a second pass re-centres the fit disc on the first pass's zero
      Umbilic v = u;
      double res = 0;
      if (refine_by_jet(m, t, normals, R, v, &res)) {
        if (o.refine_noise_edges > 0 && res > noisy) {
          // Heights scattered beyond the fit's own bias: noise. Its effect on the zero falls with the number
          // of vertices fitted, so fit a larger disc from the detected position instead.
          const Umbilic v6 = v;
          v = u;
          double res_n = 0;
          if (refine_by_jet(m, t, normals, Rn, v, &res_n)) {
            // The larger disc is trusted only where it fits the surface as well as the smaller one, i.e. where
            // its residual is the noise's and not the shape's; otherwise the smaller disc's fit is finished.
            if (o.refine_noisy_max_ratio > 0 && res_n > o.refine_noisy_max_ratio * res) {
              v = v6;
              refine_by_jet(m, t, normals, R, v);
            } else {
              refine_by_jet(m, t, normals, Rn, v);
            }
          }
        } else {
          refine_by_jet(m, t, normals, R, v);
        }
      }
      u = v;
    }
    // The suppression again, on the final positions: two NMS survivors from different scales (more than N
    // apart there) can be fits of one and the same umbilic (ellipsoid (1.6, 1.2, 1) with 3 % noise: five
    // selected, two of them 0.2 % apart). The first in rank order stays.
    std::vector<Umbilic> kept;
    for (const Umbilic& u : out)
      if (std::none_of(kept.begin(), kept.end(),
                       [&](const Umbilic& x) { return (x.position - u.position).squaredNorm() < nms * nms; }))
        kept.push_back(u);
    out = std::move(kept);
  }
  return out;
}

}  // namespace

std::vector<Umbilic> select_robust(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o) {
  const Ranking r = rank_candidates(m, scales, o);
  return finish_selection(m, scales, o, r, suppress(r, r.cand, o.max_selected));
}

std::vector<std::vector<Umbilic>> select_hypotheses(const Mesh& m, const std::vector<ScaleUmbilics>& scales, const SelectOptions& o,
                                                    int alternatives) {
  const Ranking r = rank_candidates(m, scales, o);
  const std::vector<Umbilic> base = suppress(r, r.cand, o.max_selected);
  std::vector<std::vector<Umbilic>> raw{base};
  // The same umbilic shows at several scales (that is its score): excluding a winner means excluding every
  // candidate of its type within the matching distance, so that a genuinely other umbilic can win instead.
  const auto same_point = [&r](const Umbilic& w, int i) {
    return r.all[i].wedge == w.wedge && (r.all[i].position - w.position).squaredNorm() <= r.match * r.match;
  };
  // One selected point out: the runner-up of its neighbourhood wins, or nobody (an attack made it win).
  for (const Umbilic& w : base) raw.push_back(suppress(r, r.cand, o.max_selected, [&](int i) { return same_point(w, i); }));
  // One near miss in: a point one vote short of the keep rule, outside every selected point's neighbourhood
  // (an attack took that vote), the near misses suppressed among themselves in rank order.
  std::vector<Umbilic> misses;
  for (int i : r.near_miss) {
    const Umbilic& u = r.all[i];
    const auto near = [&](const Umbilic& s) { return (s.position - u.position).squaredNorm() < r.nms * r.nms; };
    if (std::none_of(base.begin(), base.end(), near) && std::none_of(misses.begin(), misses.end(), near)) misses.push_back(u);
  }
  for (const Umbilic& u : misses) {
    raw.push_back(base);
    raw.back().push_back(u);
  }
  std::vector<std::vector<Umbilic>> out;
  for (auto& h : raw) {
    if (static_cast<int>(out.size()) > std::max(alternatives, 0)) break;
    std::vector<Umbilic> f = finish_selection(m, scales, o, r, std::move(h));
    const auto same_set = [&f](const std::vector<Umbilic>& g) {
      return g.size() == f.size() && std::equal(g.begin(), g.end(), f.begin(), [](const Umbilic& x, const Umbilic& y) {
               return x.position == y.position && x.wedge == y.wedge;
             });
    };
    if (out.empty() || std::none_of(out.begin(), out.end(), same_set)) out.push_back(std::move(f));
  }
  return out;
}

double repeatability(const std::vector<Umbilic>& original, const std::vector<Umbilic>& attacked, double match_distance,
                     const std::function<Vec3(const Vec3&)>& map) {
  if (original.empty()) return 1.0;
  std::vector<std::tuple<double, int, int>> pairs;
  for (std::size_t i = 0; i < original.size(); ++i) {
    const Vec3 p = map ? map(original[i].position) : original[i].position;
    for (std::size_t j = 0; j < attacked.size(); ++j) {
      if (attacked[j].wedge != original[i].wedge) continue;
      const double d = (attacked[j].position - p).norm();
      if (d <= match_distance) pairs.emplace_back(d, static_cast<int>(i), static_cast<int>(j));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> used_o(original.size(), 0), used_a(attacked.size(), 0);
  int found = 0;
  for (const auto& [d, i, j] : pairs) {
    if (used_o[i] || used_a[j]) continue;
    used_o[i] = used_a[j] = 1;
    ++found;
  }
  return static_cast<double>(found) / static_cast<double>(original.size());
}

// ---------------------------------------------------------------------------------------------------------
// Writers.
namespace {

struct File {
  std::FILE* f;
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "w")) {
    if (!f) throw std::runtime_error("umbilics: cannot write " + path);
  }
  ~File() {
    if (f) std::fclose(f);
  }
};

void print_fields(std::FILE* f, const Umbilic& u) {
  std::fprintf(f, "%.17g,%.17g,%.17g,%d,%s,%.1f,%d,%.17g,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g", u.position.x(),
               u.position.y(), u.position.z(), u.triangle, u.type_name(), u.index(), u.score, u.H, u.kappa, u.scale,
               u.delta, u.a, u.b, u.c, u.d);
}
constexpr const char* kHeader = "x,y,z,triangle,type,index,score,H,kappa,scale,delta,a,b,c,d";

}  // namespace

void write_umbilics_csv(const std::string& path, const std::vector<Umbilic>& u) {
  File file(path);
  std::fprintf(file.f, "%s\n", kHeader);
  for (const Umbilic& x : u) {
    print_fields(file.f, x);
    std::fputc('\n', file.f);
  }
  if (std::ferror(file.f)) throw std::runtime_error("umbilics: write error on " + path);
}

void write_umbilics_raw_csv(const std::string& path, const std::vector<ScaleUmbilics>& scales) {
  File file(path);
  std::fprintf(file.f, "radius_percent,simplified,%s\n", kHeader);
  for (std::size_t s = 0; s < scales.size(); ++s) {
    std::vector<char> kept(scales[s].raw.size(), 0);
    for (int i : scales[s].kept)
      if (i >= 0 && static_cast<std::size_t>(i) < kept.size()) kept[i] = 1;
    for (std::size_t i = 0; i < scales[s].raw.size(); ++i) {
      Umbilic u = scales[s].raw[i];
      u.scale = static_cast<int>(s);
      std::fprintf(file.f, "%.17g,%d,", scales[s].radius_percent, kept[i] ? 1 : 0);
      print_fields(file.f, u);
      std::fputc('\n', file.f);
    }
  }
  if (std::ferror(file.f)) throw std::runtime_error("umbilics: write error on " + path);
}

void write_umbilics_ply(const std::string& path, const std::vector<Umbilic>& u) {
  std::vector<Vec3> pts;
  std::vector<RGB> col;
  for (const Umbilic& x : u) {
    pts.push_back(x.position);
    col.push_back(x.wedge ? RGB{230, 30, 30} : RGB{30, 60, 230});
  }
  write_points_ply(path, pts, col);
}

}  // namespace umbi::umbilics
