#include "synthetic/synthetic.hpp"

#include "mesh/random.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace umbi::synthetic {

namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------------
// Small vector helpers.

// A unit tangent basis (t1, t2) of the plane orthogonal to the unit vector n, right-handed: t1 × t2 = n.
// Built from the coordinate axis least aligned with n so that it is well conditioned everywhere.
void tangent_basis(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 a = std::abs(n.x()) <= std::abs(n.y()) && std::abs(n.x()) <= std::abs(n.z()) ? Vec3::UnitX()
                 : std::abs(n.y()) <= std::abs(n.z())                                    ? Vec3::UnitY()
                                                                                         : Vec3::UnitZ();
  t1 = (a - a.dot(n) * n).normalized();
  t2 = n.cross(t1);
}

// Principal curvatures and directions from a symmetric 2×2 shape operator [[m00, m01], [m01, m11]]
// expressed in the orthonormal tangent basis (t1, t2).
Curvature from_shape_operator(double m00, double m01, double m11, const Vec3& t1, const Vec3& t2,
                              const Vec3& n) {
  Curvature c;
  c.normal = n;
  const double half_tr = 0.5 * (m00 + m11);
  const double half_diff = 0.5 * (m00 - m11);
  const double disc = std::hypot(half_diff, m01);
  c.kmax = half_tr + disc;
  c.kmin = half_tr - disc;
  // Direction of kmax: angle θ with tan 2θ = 2 m01 / (m00 − m11); atan2 is exact enough and covers
  // disc = 0 (umbilic: any direction, θ = 0).
  const double theta = 0.5 * std::atan2(m01, half_diff);
  c.dmax = (std::cos(theta) * t1 + std::sin(theta) * t2).normalized();
  c.dmin = n.cross(c.dmax);  // kmin direction is orthogonal to kmax's within the tangent plane
  return c;
}

// Curvature of the level set F = 0 at x from ∇F and the Hessian of F, F increasing outward: the shape
// operator is the Hessian projected onto the tangent plane divided by |∇F| (positive on convex parts).
Curvature implicit_curvature(const Vec3& grad, const Eigen::Matrix3d& hess) {
  const double g = grad.norm();
  const Vec3 n = grad / g;
  Vec3 t1, t2;
  tangent_basis(n, t1, t2);
  const double m00 = t1.dot(hess * t1) / g;
  const double m01 = 0.5 * (t1.dot(hess * t2) + t2.dot(hess * t1)) / g;
  const double m11 = t2.dot(hess * t2) / g;
  return from_shape_operator(m00, m01, m11, t1, t2, n);
}

// ---------------------------------------------------------------------------------------------------
// Icosahedral geodesic sphere: unit-sphere points, outward faces, no duplicate vertices.

struct UnitSphereMesh {
  std::vector<Vec3> U;  // unit directions
  std::vector<Face> F;
};

int frequency_for(int vertices) {
  // V = 10 n² + 2; the frequency whose count is nearest to the request.
  const double nf = std::sqrt(std::max(0.0, (vertices - 2) / 10.0));
  int best = std::max(1, static_cast<int>(std::floor(nf)));
  auto count = [](int n) { return 10.0 * n * n + 2.0; };
  if (std::abs(count(best + 1) - vertices) < std::abs(count(best) - vertices)) ++best;
  return best;
}

// equal_arc: lattice points by spherical weights sin(w_k θ) (θ = the icosahedron's edge angle) instead of the
// flat ones, then central projection: points on the icosahedron's edges are then equally spaced in angle
// (exact slerp) and the interior follows smoothly. The flat dome's triangles shrink by ~1.7× in area towards
// the icosahedron's corners, which costs the normal-cycle estimator ≈ 0.3 % of mean error at r = 2 %.
UnitSphereMesh geodesic_sphere(int n, bool equal_arc = false) {
  // Regular icosahedron (vertices (0, ±1, ±φ) and cyclic permutations), CCW seen from outside.
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  const std::array<Vec3, 12> ico{Vec3(-1, phi, 0), Vec3(1, phi, 0),  Vec3(-1, -phi, 0), Vec3(1, -phi, 0),
                                 Vec3(0, -1, phi), Vec3(0, 1, phi),  Vec3(0, -1, -phi), Vec3(0, 1, -phi),
                                 Vec3(phi, 0, -1), Vec3(phi, 0, 1),  Vec3(-phi, 0, -1), Vec3(-phi, 0, 1)};
  const std::array<std::array<int, 3>, 20> faces{{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                  {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                  {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                  {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}}};
  UnitSphereMesh m;
  // A lattice point is identified by its integer barycentric weights on the icosahedron corners, keyed by
  // (corner, weight) pairs sorted by corner, so points on shared edges and corners are created once.
  using Key = std::array<int, 6>;
  std::map<Key, int> index;
  auto vertex = [&](const std::array<int, 3>& c, int wa, int wb, int wc) {
    std::array<std::pair<int, int>, 3> p{{{wa > 0 ? c[0] : 99, wa}, {wb > 0 ? c[1] : 99, wb}, {wc > 0 ? c[2] : 99, wc}}};
    std::sort(p.begin(), p.end());
    const Key k{p[0].first, p[0].second, p[1].first, p[1].second, p[2].first, p[2].second};
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    // Flat interpolation then central projection (the classic geodesic-dome construction).
    Vec3 q = (wa * ico[c[0]] + wb * ico[c[1]] + wc * ico[c[2]]) / static_cast<double>(n);
    if (equal_arc) {
      const double theta = std::acos(ico[0].normalized().dot(ico[1].normalized()));
      auto s = [&](int w) { return std::sin(theta * w / n); };
      q = s(wa) * ico[c[0]].normalized() + s(wb) * ico[c[1]].normalized() + s(wc) * ico[c[2]].normalized();
    }
    const int id = static_cast<int>(m.U.size());
    m.U.push_back(q.normalized());
    index.emplace(k, id);
    return id;
  };
  for (const auto& c : faces) {
    // Point (i, j) of the face = ((n−i−j)·A + i·B + j·C)/n; the two triangle kinds of the lattice keep ABC's
    // orientation.
    std::vector<int> id((n + 1) * (n + 1), -1);
    auto at = [&](int i, int j) -> int& { return id[i * (n + 1) + j]; };
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) at(i, j) = vertex(c, n - i - j, i, j);
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        m.F.push_back({at(i, j), at(i + 1, j), at(i, j + 1)});
        if (i + j + 1 < n) m.F.push_back({at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
      }
  }
  return m;
}

// Mean length of the edges incident to each vertex.
std::vector<double> local_edge_length(const std::vector<Vec3>& P, const std::vector<Face>& F) {
  std::vector<double> sum(P.size(), 0.0);
  std::vector<int> cnt(P.size(), 0);
  for (const auto& f : F)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      const double l = (P[a] - P[b]).norm();
      sum[a] += l, sum[b] += l;
      ++cnt[a], ++cnt[b];
    }
  for (std::size_t i = 0; i < P.size(); ++i) sum[i] = cnt[i] ? sum[i] / cnt[i] : 0.0;
  return sum;
}

// A point uniform in the unit disk by rejection (arithmetic only, hence bit-identical on every platform).
std::array<double, 2> disk_sample(Rng& rng) {
  for (;;) {
    const double x = 2.0 * rng.uniform() - 1.0, y = 2.0 * rng.uniform() - 1.0;
    if (x * x + y * y <= 1.0) return {x, y};
  }
}

// ---------------------------------------------------------------------------------------------------
// Blob: r(u) = 1 + Σ_{l=2..4} Σ_m c_lm Y_lm(u), with the real spherical harmonics written as harmonic
// homogeneous polynomials P_lm(x, y, z) (normalisation absorbed in the coefficients).

struct Mono {
  double c;
  int ex, ey, ez;
};
struct Poly {
  int degree;
  std::vector<Mono> terms;
};

const std::vector<Poly>& harmonic_basis() {
  static const std::vector<Poly> basis = {
      // l = 2
      {2, {{1, 1, 1, 0}}},                                   // xy
      {2, {{1, 0, 1, 1}}},                                   // yz
      {2, {{1, 1, 0, 1}}},                                   // xz
      {2, {{1, 2, 0, 0}, {-1, 0, 2, 0}}},                    // x² − y²
      {2, {{2, 0, 0, 2}, {-1, 2, 0, 0}, {-1, 0, 2, 0}}},     // 2z² − x² − y²
      // l = 3
      {3, {{3, 2, 1, 0}, {-1, 0, 3, 0}}},                    // y(3x² − y²)
      {3, {{1, 1, 1, 1}}},                                   // xyz
      {3, {{4, 0, 1, 2}, {-1, 2, 1, 0}, {-1, 0, 3, 0}}},     // y(4z² − x² − y²)
      {3, {{2, 0, 0, 3}, {-3, 2, 0, 1}, {-3, 0, 2, 1}}},     // z(2z² − 3x² − 3y²)
      {3, {{4, 1, 0, 2}, {-1, 3, 0, 0}, {-1, 1, 2, 0}}},     // x(4z² − x² − y²)
      {3, {{1, 2, 0, 1}, {-1, 0, 2, 1}}},                    // z(x² − y²)
      {3, {{1, 3, 0, 0}, {-3, 1, 2, 0}}},                    // x(x² − 3y²)
      // l = 4
      {4, {{1, 3, 1, 0}, {-1, 1, 3, 0}}},                    // xy(x² − y²)
      {4, {{3, 2, 1, 1}, {-1, 0, 3, 1}}},                    // yz(3x² − y²)
      {4, {{6, 1, 1, 2}, {-1, 3, 1, 0}, {-1, 1, 3, 0}}},     // xy(7z² − r²)
      {4, {{4, 0, 1, 3}, {-3, 2, 1, 1}, {-3, 0, 3, 1}}},     // yz(7z² − 3r²)
      {4, {{8, 0, 0, 4}, {-24, 2, 0, 2}, {-24, 0, 2, 2}, {3, 4, 0, 0}, {3, 0, 4, 0}, {6, 2, 2, 0}}},  // 35z⁴ − 30z²r² + 3r⁴
      {4, {{4, 1, 0, 3}, {-3, 3, 0, 1}, {-3, 1, 2, 1}}},     // xz(7z² − 3r²)
      {4, {{6, 2, 0, 2}, {-6, 0, 2, 2}, {-1, 4, 0, 0}, {1, 0, 4, 0}}},  // (x² − y²)(7z² − r²)
      {4, {{1, 3, 0, 1}, {-3, 1, 2, 1}}},                    // xz(x² − 3y²)
      {4, {{1, 4, 0, 0}, {-6, 2, 2, 0}, {1, 0, 4, 0}}},      // x⁴ − 6x²y² + y⁴
  };
  return basis;
}

double ipow(double x, int k) {
  if (k < 0) return 0.0;
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

// Value, gradient and Hessian of a polynomial at x.
void eval_poly(const Poly& p, const Vec3& x, double& val, Vec3& grad, Eigen::Matrix3d& hess) {
  val = 0;
  grad.setZero();
  hess.setZero();
  for (const auto& t : p.terms) {
    const std::array<int, 3> e{t.ex, t.ey, t.ez};
    // Powers x_i^(e_i − d) for d = 0, 1, 2.
    std::array<std::array<double, 3>, 3> pw{};
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) pw[i][d] = ipow(x[i], e[i] - d);
    val += t.c * pw[0][0] * pw[1][0] * pw[2][0];
    for (int i = 0; i < 3; ++i) {
      double g = t.c * e[i];
      for (int k = 0; k < 3; ++k) g *= pw[k][k == i ? 1 : 0];
      grad[i] += g;
      for (int j = 0; j < 3; ++j) {
        double h = t.c;
        if (i == j) {
          h *= e[i] * (e[i] - 1);
          for (int k = 0; k < 3; ++k) h *= pw[k][k == i ? 2 : 0];
        } else {
          h *= e[i] * e[j];
          for (int k = 0; k < 3; ++k) h *= pw[k][(k == i || k == j) ? 1 : 0];
        }
        hess(i, j) += h;
      }
    }
  }
}

struct Blob {
  std::vector<double> coef;  // one per harmonic_basis() entry

  // Radial displacement f(u) at a unit direction.
  double f(const Vec3& u) const {
    double s = 0, v;
    Vec3 g;
    Eigen::Matrix3d h;
    const auto& b = harmonic_basis();
    for (std::size_t k = 0; k < b.size(); ++k) {
      eval_poly(b[k], u, v, g, h);
      s += coef[k] * v;
    }
    return s;
  }

  // Implicit function F(x) = |x| − 1 − Σ c_k P_k(x) |x|^(−l_k) (= |x| − r(x/|x|)), with gradient and Hessian.
  // Each term P_k(x)|x|^(−l) is degree-0 homogeneous, i.e. the harmonic evaluated at the direction x/|x|.
  void F(const Vec3& x, double& val, Vec3& grad, Eigen::Matrix3d& hess) const {
    const double rho = x.norm();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d xxT = x * x.transpose();
    val = rho - 1.0;
    grad = x / rho;
    hess = (I - xxT / (rho * rho)) / rho;
    const auto& b = harmonic_basis();
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (coef[k] == 0) continue;
      double p;
      Vec3 gp;
      Eigen::Matrix3d hp;
      eval_poly(b[k], x, p, gp, hp);
      const int l = b[k].degree;
      const double g = std::pow(rho, -l);
      const Vec3 gg = -l * std::pow(rho, -l - 2) * x;
      const Eigen::Matrix3d hg = -l * std::pow(rho, -l - 2) * I + l * (l + 2) * std::pow(rho, -l - 4) * xxT;
      val -= coef[k] * p * g;
      grad -= coef[k] * (g * gp + p * gg);
      hess -= coef[k] * (g * hp + gp * gg.transpose() + gg * gp.transpose() + p * hg);
    }
  }
};

// Coefficients from Rng(blob_seed): degree l gets random coefficients in [−1, 1], rescaled so that its
// largest |value| over a fine set of directions is A_l (0.15, 0.12, 0.10 for l = 2, 3, 4). The radial
// displacement then stays below 0.37, so the surface is star-shaped (r ≥ 0.63) and smooth.
std::shared_ptr<const Blob> make_blob(std::uint64_t seed) {
  static std::mutex mu;
  static std::map<std::uint64_t, std::shared_ptr<const Blob>> cache;
  {
    std::lock_guard<std::mutex> lock(mu);
    auto it = cache.find(seed);
    if (it != cache.end()) return it->second;
  }
  const auto& b = harmonic_basis();
  auto blob = std::make_shared<Blob>();
  blob->coef.assign(b.size(), 0.0);
  Rng rng(seed);
  for (auto& c : blob->coef) c = rng.uniform(-1.0, 1.0);
  const UnitSphereMesh dirs = geodesic_sphere(12);
  const std::array<double, 5> amplitude{0, 0, 0.15, 0.12, 0.10};
  for (int l = 2; l <= 4; ++l) {
    Blob part;
    part.coef.assign(b.size(), 0.0);
    for (std::size_t k = 0; k < b.size(); ++k)
      if (b[k].degree == l) part.coef[k] = blob->coef[k];
    double mx = 0;
    for (const auto& u : dirs.U) mx = std::max(mx, std::abs(part.f(u)));
    const double s = mx > 0 ? amplitude[l] / mx : 0.0;
    for (std::size_t k = 0; k < b.size(); ++k)
      if (b[k].degree == l) blob->coef[k] *= s;
  }
  std::lock_guard<std::mutex> lock(mu);
  return cache.emplace(seed, blob).first->second;
}

// Closest point on the blob: Newton on the Lagrange system x − p − λ∇F(x) = 0, F(x) = 0, started from the
// radial projection (which is already the answer up to O(distance · slope)).
Vec3 project_blob(const Blob& blob, const Vec3& p) {
  const double rp = p.norm();
  const Vec3 u = rp > 0 ? Vec3(p / rp) : Vec3::UnitZ();
  Vec3 x = (1.0 + blob.f(u)) * u;
  const Vec3 radial = x;
  double val;
  Vec3 g;
  Eigen::Matrix3d h;
  blob.F(x, val, g, h);
  double lambda = (x - p).dot(g) / g.squaredNorm();
  for (int it = 0; it < 50; ++it) {
    blob.F(x, val, g, h);
    Eigen::Matrix4d J;
    J.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() - lambda * h;
    J.topRightCorner<3, 1>() = -g;
    J.bottomLeftCorner<1, 3>() = g.transpose();
    J(3, 3) = 0;
    Eigen::Vector4d r;
    r.head<3>() = x - p - lambda * g;
    r(3) = val;
    const Eigen::Vector4d d = J.fullPivLu().solve(-r);
    if (!d.allFinite()) return radial;
    x += d.head<3>();
    lambda += d(3);
    if (d.head<3>().norm() < 1e-15 * (1.0 + x.norm())) break;
  }
  // Final polish onto F = 0 along the radial direction (removes the last rounding of the Newton step).
  const double rx = x.norm();
  if (!x.allFinite() || rx == 0) return radial;
  const Vec3 ux = x / rx;
  const Vec3 on = (1.0 + blob.f(ux)) * ux;
  // Guard against convergence to a far critical point: never worse than the radial projection.
  return (on - p).norm() <= (radial - p).norm() + 1e-12 ? on : radial;
}

// ---------------------------------------------------------------------------------------------------
// Ellipsoid closest point: the classic 1-D root of G(t) = Σ (e_i y_i / (t + e_i²))² − 1 (the Lagrange
// multiplier t), solved by bisection to machine precision, in the positive octant (signs restored).

Vec3 project_ellipsoid(const Vec3& e, const Vec3& p) {
  const Vec3 y = p.cwiseAbs();
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i)
    if (y[i] > 0) m = std::min(m, e[i] * e[i]);
  std::vector<Vec3> candidates;
  if (std::isfinite(m)) {
    auto G = [&](double t) {
      double s = -1.0;
      for (int i = 0; i < 3; ++i) {
        const double q = e[i] * y[i] / (t + e[i] * e[i]);
        s += q * q;
      }
      return s;
    };
    double lo = -m, hi = e.maxCoeff() * y.norm();
    for (int it = 0; it < 2000; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (G(mid) > 0 ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi);
    Vec3 x;
    for (int i = 0; i < 3; ++i) x[i] = e[i] * e[i] * y[i] / (t + e[i] * e[i]);
    candidates.push_back(x);
  }
  // Degenerate case: a zero coordinate k on an axis shorter than the others (points deep inside, near a
  // symmetry plane): t = −e_k², x_k from the ellipsoid equation.
  for (int k = 0; k < 3; ++k) {
    if (y[k] != 0) continue;
    const double t = -e[k] * e[k];
    Vec3 x = Vec3::Zero();
    double s = 1.0;
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
      if (i == k) continue;
      const double d = t + e[i] * e[i];
      if (y[i] != 0 && d <= 0) ok = false;
      x[i] = y[i] != 0 ? e[i] * e[i] * y[i] / d : 0.0;
      s -= (x[i] / e[i]) * (x[i] / e[i]);
    }
    if (!ok || s < 0) continue;
    x[k] = e[k] * std::sqrt(s);
    candidates.push_back(x);
  }
  if (candidates.empty()) return Vec3(0, 0, e.z());  // p is the centre: any minor-axis pole is closest
  Vec3 best = candidates[0];
  for (const auto& c : candidates)
    if ((c - y).squaredNorm() < (best - y).squaredNorm()) best = c;
  for (int i = 0; i < 3; ++i)
    if (p[i] < 0) best[i] = -best[i];
  return best;
}

// ---------------------------------------------------------------------------------------------------
// Surface maps from the parameter domain.

// Sphere-like shapes: the image of a unit direction u.
Vec3 sphere_like_point(const SurfaceOptions& o, const Blob* blob, const Vec3& u) {
  switch (o.shape) {
    case Shape::sphere: return o.radius * u;
    // Ellipsoid: axis scaling of the geodesic sphere. This gives non-uniform triangles (denser near the
    // ends of the long axis in angle, stretched along it in length); it is kept as a genuine "regular"
    // sampling choice rather than an equal-area one.
    case Shape::ellipsoid: return u.cwiseProduct(o.axes);
    case Shape::blob: return (1.0 + blob->f(u)) * u;
    default: throw std::logic_error("sphere_like_point: not a sphere-like shape");
  }
}

Vec3 sphere_like_normal(const SurfaceOptions& o, const Blob* blob, const Vec3& x) {
  switch (o.shape) {
    case Shape::sphere: return x.normalized();
    case Shape::ellipsoid: return x.cwiseQuotient(o.axes.cwiseProduct(o.axes)).normalized();
    case Shape::blob: {
      double v;
      Vec3 g;
      Eigen::Matrix3d h;
      blob->F(x, v, g, h);
      return g.normalized();
    }
    default: throw std::logic_error("sphere_like_normal: not a sphere-like shape");
  }
}

// Halves, for up to 40 rounds, the parameter-domain offsets of the vertices of every face whose normal
// disagrees with the exact surface normal, so that jitter never flips a triangle.
template <class Place, class Normal>
void unflip(Mesh& m, std::vector<double>& scale, Place place, Normal normal) {
  for (int round = 0; round < 40; ++round) {
    std::vector<char> bad(m.nv(), 0);
    bool any = false;
    for (std::size_t f = 0; f < m.nf(); ++f) {
      const auto& t = m.F[f];
      const Vec3 n = face_normal_area(m, f);
      const Vec3 ref = normal(t[0]) + normal(t[1]) + normal(t[2]);
      if (!(n.dot(ref) > 0)) {
        any = true;
        for (int k = 0; k < 3; ++k) bad[t[k]] = 1;
      }
    }
    if (!any) return;
    const bool last = round == 39;
    for (std::size_t v = 0; v < m.nv(); ++v)
      if (bad[v]) {
        scale[v] = last ? 0.0 : 0.5 * scale[v];
        m.V[v] = place(v, scale[v]);
      }
  }
}

Mesh make_sphere_like(const SurfaceOptions& o) {
  const Blob* blob = nullptr;
  std::shared_ptr<const Blob> holder;
  if (o.shape == Shape::blob) holder = make_blob(o.blob_seed), blob = holder.get();
  // The sphere uses the equal-arc dome (more uniform triangles); the other shapes keep the flat dome their
  // tests were calibrated on.
  UnitSphereMesh s = geodesic_sphere(frequency_for(o.vertices), o.shape == Shape::sphere);
  Mesh m;
  m.F = s.F;
  std::vector<Vec3> offset(s.U.size(), Vec3::Zero());
  if (o.sampling == Sampling::jittered) {
    // Tangent-plane move of the unit direction by ≤ jitter × local (unit-sphere) edge length, one disk sample
    // per vertex in vertex order, then central projection back onto the sphere.
    const std::vector<double> el = local_edge_length(s.U, s.F);
    Rng rng(o.jitter_seed);
    for (std::size_t v = 0; v < s.U.size(); ++v) {
      const auto d = disk_sample(rng);
      Vec3 t1, t2;
      tangent_basis(s.U[v], t1, t2);
      offset[v] = o.jitter * el[v] * (d[0] * t1 + d[1] * t2);
    }
  }
  auto dir = [&](std::size_t v, double sc) { return Vec3((s.U[v] + sc * offset[v]).normalized()); };
  m.V.resize(s.U.size());
  for (std::size_t v = 0; v < s.U.size(); ++v) m.V[v] = sphere_like_point(o, blob, dir(v, 1.0));
  if (o.sampling == Sampling::jittered) {
    std::vector<double> scale(m.nv(), 1.0);
    std::vector<Vec3> nrm(m.nv());
    auto update_normal = [&](std::size_t v) { nrm[v] = sphere_like_normal(o, blob, m.V[v]); };
    for (std::size_t v = 0; v < m.nv(); ++v) update_normal(v);
    unflip(
        m, scale,
        [&](std::size_t v, double sc) {
          const Vec3 p = sphere_like_point(o, blob, dir(v, sc));
          m.V[v] = p;
          update_normal(v);
          return p;
        },
        [&](int v) { return nrm[v]; });
  }
  return m;
}

// Grid shapes: parameter (a, b) per vertex with spacing (da, db); the map and its normal are per shape.
struct Grid {
  int na = 0, nb = 0;       // vertex counts along a and b
  bool wrap_a = false, wrap_b = false;
  double da = 0, db = 0;    // parameter spacing
  double a0 = 0, b0 = 0;    // parameter of vertex (0, 0)
};

Vec3 grid_point(const SurfaceOptions& o, double a, double b) {
  switch (o.shape) {
    case Shape::torus: {
      const double w = o.torus_R + o.torus_r * std::cos(b);
      return Vec3(w * std::cos(a), w * std::sin(a), o.torus_r * std::sin(b));
    }
    case Shape::cylinder: return Vec3(o.radius * std::cos(a), o.radius * std::sin(a), b);
    case Shape::plane: return Vec3(a, b, 0.0);
    default: throw std::logic_error("grid_point: not a grid shape");
  }
}

Vec3 grid_normal(const SurfaceOptions& o, double a, double b) {
  switch (o.shape) {
    case Shape::torus: return Vec3(std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), std::sin(b));
    case Shape::cylinder: return Vec3(std::cos(a), std::sin(a), 0.0);
    case Shape::plane: return Vec3::UnitZ();
    default: throw std::logic_error("grid_normal: not a grid shape");
  }
}

Mesh make_grid_shape(const SurfaceOptions& o) {
  Grid g;
  const double V = std::max(9, o.vertices);
  switch (o.shape) {
    case Shape::torus: {
      // Near-square cells at the tube centre: 2πR/na ≈ 2πr/nb, na·nb ≈ V.
      if (!(o.torus_R > o.torus_r && o.torus_r > 0)) throw std::invalid_argument("torus: need R > r > 0");
      g.nb = std::max(3, static_cast<int>(std::lround(std::sqrt(V * o.torus_r / o.torus_R))));
      g.na = std::max(3, static_cast<int>(std::lround(V / g.nb)));
      g.wrap_a = g.wrap_b = true;
      g.da = 2 * kPi / g.na, g.db = 2 * kPi / g.nb;
      break;
    }
    case Shape::cylinder: {
      // 2πR/na ≈ h/(nb−1), na·nb ≈ V.
      if (!(o.radius > 0 && o.height > 0)) throw std::invalid_argument("cylinder: need radius, height > 0");
      const double ratio = 2 * kPi * o.radius / o.height;  // na / (nb − 1)
      const double nz = (-1.0 + std::sqrt(1.0 + 4.0 * ratio * V)) / (2.0 * ratio);  // ratio·nz·(nz+1) = V
      const int cells_b = std::max(1, static_cast<int>(std::lround(nz)));
      g.nb = cells_b + 1;
      g.na = std::max(3, static_cast<int>(std::lround(V / g.nb)));
      g.wrap_a = true;
      g.da = 2 * kPi / g.na, g.db = o.height / cells_b;
      g.b0 = -0.5 * o.height;
      break;
    }
    case Shape::plane: {
      if (!(o.size > 0)) throw std::invalid_argument("plane: need size > 0");
      g.na = g.nb = std::max(2, static_cast<int>(std::lround(std::sqrt(V))));
      g.da = g.db = o.size / (g.na - 1);
      g.a0 = g.b0 = -0.5 * o.size;
      break;
    }
    default: throw std::logic_error("make_grid_shape: not a grid shape");
  }
  Mesh m;
  auto id = [&](int i, int j) { return (i % g.na) * g.nb + (j % g.nb); };
  m.V.resize(static_cast<std::size_t>(g.na) * g.nb);
  std::vector<std::array<double, 2>> off(m.V.size(), {0.0, 0.0});
  if (o.sampling == Sampling::jittered) {
    Rng rng(o.jitter_seed);
    for (int i = 0; i < g.na; ++i)
      for (int j = 0; j < g.nb; ++j) {
        auto d = disk_sample(rng);
        // Boundary vertices slide along their boundary only, so the patch keeps its exact outline.
        if (!g.wrap_a && (i == 0 || i == g.na - 1)) d[0] = 0;
        if (!g.wrap_b && (j == 0 || j == g.nb - 1)) d[1] = 0;
        off[id(i, j)] = {o.jitter * d[0] * g.da, o.jitter * d[1] * g.db};
      }
  }
  auto param = [&](std::size_t v, double sc) {
    const int i = static_cast<int>(v) / g.nb, j = static_cast<int>(v) % g.nb;
    return std::array<double, 2>{g.a0 + i * g.da + sc * off[v][0], g.b0 + j * g.db + sc * off[v][1]};
  };
  for (std::size_t v = 0; v < m.V.size(); ++v) {
    const auto ab = param(v, 1.0);
    m.V[v] = grid_point(o, ab[0], ab[1]);
  }
  const int ca = g.wrap_a ? g.na : g.na - 1, cb = g.wrap_b ? g.nb : g.nb - 1;
  for (int i = 0; i < ca; ++i)
    for (int j = 0; j < cb; ++j) {
      // Quad (i, j)→(i+1, j)→(i+1, j+1)→(i, j+1) is CCW seen from outside (∂a × ∂b is the outward normal);
      // alternating diagonals avoid a directional bias of the triangulation.
      const int v00 = id(i, j), v10 = id(i + 1, j), v11 = id(i + 1, j + 1), v01 = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        m.F.push_back({v00, v10, v11});
        m.F.push_back({v00, v11, v01});
      } else {
        m.F.push_back({v00, v10, v01});
        m.F.push_back({v10, v11, v01});
      }
    }
  if (o.sampling == Sampling::jittered) {
    std::vector<double> scale(m.nv(), 1.0);
    std::vector<Vec3> nrm(m.nv());
    for (std::size_t v = 0; v < m.nv(); ++v) {
      const auto ab = param(v, 1.0);
      nrm[v] = grid_normal(o, ab[0], ab[1]);
    }
    unflip(
        m, scale,
        [&](std::size_t v, double sc) {
          const auto ab = param(v, sc);
          nrm[v] = grid_normal(o, ab[0], ab[1]);
          return grid_point(o, ab[0], ab[1]);
        },
        [&](int v) { return nrm[v]; });
  }
  return m;
}

void check_options(const SurfaceOptions& o) {
  if (o.vertices < 4) throw std::invalid_argument("synthetic: vertices must be >= 4");
  if (o.sampling == Sampling::jittered && !(o.jitter >= 0 && o.jitter < 1))
    throw std::invalid_argument("synthetic: jitter must be in [0, 1) edge lengths");
  if ((o.shape == Shape::sphere || o.shape == Shape::cylinder) && !(o.radius > 0))
    throw std::invalid_argument("synthetic: radius must be > 0");
  if (o.shape == Shape::ellipsoid && !(o.axes.minCoeff() > 0))
    throw std::invalid_argument("synthetic: ellipsoid axes must be > 0");
}

Curvature sphere_curvature(const Vec3& n, double R) {
  Curvature c;
  c.normal = n;
  c.kmin = c.kmax = 1.0 / R;
  tangent_basis(n, c.dmax, c.dmin);
  c.dmin = n.cross(c.dmax);
  return c;
}

}  // namespace

// =====================================================================================================

Shape parse_shape(const std::string& name) {
  if (name == "sphere") return Shape::sphere;
  if (name == "ellipsoid") return Shape::ellipsoid;
  if (name == "torus") return Shape::torus;
  if (name == "blob") return Shape::blob;
  if (name == "cylinder") return Shape::cylinder;
  if (name == "plane") return Shape::plane;
  throw std::invalid_argument("synthetic: unknown shape '" + name +
                              "' (expected sphere, ellipsoid, torus, blob, cylinder or plane)");
}

const char* shape_name(Shape s) {
  switch (s) {
    case Shape::sphere: return "sphere";
    case Shape::ellipsoid: return "ellipsoid";
    case Shape::torus: return "torus";
    case Shape::blob: return "blob";
    case Shape::cylinder: return "cylinder";
    case Shape::plane: return "plane";
  }
  return "?";
}

Mesh make_surface(const SurfaceOptions& o) {
  check_options(o);
  switch (o.shape) {
    case Shape::sphere:
    case Shape::ellipsoid:
    case Shape::blob: return make_sphere_like(o);
    case Shape::torus:
    case Shape::cylinder:
    case Shape::plane: return make_grid_shape(o);
  }
  throw std::invalid_argument("synthetic: unknown shape");
}

Vec3 project_to_surface(const SurfaceOptions& o, const Vec3& p) {
  switch (o.shape) {
    case Shape::sphere: {
      const double n = p.norm();
      return n > 0 ? Vec3(o.radius * p / n) : Vec3(0, 0, o.radius);
    }
    case Shape::ellipsoid: return project_ellipsoid(o.axes, p);
    case Shape::blob: return project_blob(*make_blob(o.blob_seed), p);
    case Shape::torus: {
      const double rho = std::hypot(p.x(), p.y());
      const Vec3 q = rho > 0 ? Vec3(o.torus_R * p.x() / rho, o.torus_R * p.y() / rho, 0.0) : Vec3(o.torus_R, 0, 0);
      const Vec3 d = p - q;
      const double dn = d.norm();
      return dn > 0 ? Vec3(q + o.torus_r * d / dn) : Vec3(q + o.torus_r * Vec3::UnitZ());
    }
    case Shape::cylinder: {
      const double rho = std::hypot(p.x(), p.y());
      const double z = std::clamp(p.z(), -0.5 * o.height, 0.5 * o.height);
      return rho > 0 ? Vec3(o.radius * p.x() / rho, o.radius * p.y() / rho, z) : Vec3(o.radius, 0, z);
    }
    case Shape::plane: {
      const double h = 0.5 * o.size;
      return Vec3(std::clamp(p.x(), -h, h), std::clamp(p.y(), -h, h), 0.0);
    }
  }
  throw std::invalid_argument("synthetic: unknown shape");
}

Curvature exact_curvature(const SurfaceOptions& o, const Vec3& p) {
  const Vec3 x = project_to_surface(o, p);
  switch (o.shape) {
    case Shape::sphere: return sphere_curvature(x.normalized(), o.radius);
    case Shape::ellipsoid: {
      // F = x²/a² + y²/b² + z²/c² − 1: ∇F = 2(x/a², y/b², z/c²), Hessian 2·diag(1/a², 1/b², 1/c²).
      const Vec3 inv2 = o.axes.cwiseProduct(o.axes).cwiseInverse();
      return implicit_curvature(2.0 * x.cwiseProduct(inv2), Eigen::Matrix3d(2.0 * inv2.asDiagonal()));
    }
    case Shape::blob: {
      double v;
      Vec3 g;
      Eigen::Matrix3d h;
      make_blob(o.blob_seed)->F(x, v, g, h);
      return implicit_curvature(g, h);
    }
    case Shape::torus: {
      // Meridian (around the tube) κ = 1/r ≥ parallel κ = cos v/(R + r cos v) since R > r.
      const double u = std::atan2(x.y(), x.x());
      const double rho = std::hypot(x.x(), x.y());
      const double cv = (rho - o.torus_R) / o.torus_r, sv = x.z() / o.torus_r;
      Curvature c;
      c.normal = Vec3(cv * std::cos(u), cv * std::sin(u), sv).normalized();
      c.kmax = 1.0 / o.torus_r;
      c.kmin = cv / (o.torus_R + o.torus_r * cv);
      c.dmin = Vec3(-std::sin(u), std::cos(u), 0.0);
      c.dmax = c.normal.cross(c.dmin);
      return c;
    }
    case Shape::cylinder: {
      const double rho = std::hypot(x.x(), x.y());
      Curvature c;
      c.normal = Vec3(x.x() / rho, x.y() / rho, 0.0);
      c.kmin = 0.0;
      c.kmax = 1.0 / o.radius;
      c.dmin = Vec3::UnitZ();
      c.dmax = c.normal.cross(c.dmin);
      return c;
    }
    case Shape::plane: {
      Curvature c;
      c.normal = Vec3::UnitZ();
      c.dmin = Vec3::UnitX();
      c.dmax = Vec3::UnitY();
      return c;
    }
  }
  throw std::invalid_argument("synthetic: unknown shape");
}

std::vector<Vec3> ellipsoid_umbilics(const Vec3& axes) {
  // Sort the axes: umbilics lie in the plane of the longest and shortest axes.
  std::array<int, 3> idx{0, 1, 2};
  std::sort(idx.begin(), idx.end(), [&](int i, int j) { return axes[i] > axes[j]; });
  const double a = axes[idx[0]], b = axes[idx[1]], c = axes[idx[2]];
  const double tol = 1e-12 * a;
  if (a - b <= tol || b - c <= tol) return {};
  const double xa = a * std::sqrt((a * a - b * b) / (a * a - c * c));
  const double zc = c * std::sqrt((b * b - c * c) / (a * a - c * c));
  std::vector<Vec3> out;
  for (double sx : {1.0, -1.0})
    for (double sz : {1.0, -1.0}) {
      Vec3 p = Vec3::Zero();
      p[idx[0]] = sx * xa;
      p[idx[2]] = sz * zc;
      out.push_back(p);
    }
  return out;
}

double exact_geodesic(const SurfaceOptions& o, const Vec3& p, const Vec3& q) {
  switch (o.shape) {
    case Shape::sphere: {
      const Vec3 a = p.normalized(), b = q.normalized();
      return o.radius * std::atan2(a.cross(b).norm(), a.dot(b));
    }
    case Shape::plane: return (Vec3(p.x(), p.y(), 0) - Vec3(q.x(), q.y(), 0)).norm();
    case Shape::cylinder: {
      double dth = std::abs(std::atan2(p.y(), p.x()) - std::atan2(q.y(), q.x()));
      if (dth > kPi) dth = 2 * kPi - dth;
      return std::hypot(o.radius * dth, p.z() - q.z());
    }
    default:
      throw std::invalid_argument(std::string("exact_geodesic: no closed form for shape ") + shape_name(o.shape));
  }
}

int euler_characteristic(Shape s) {
  switch (s) {
    case Shape::sphere:
    case Shape::ellipsoid:
    case Shape::blob: return 2;
    case Shape::torus:
    case Shape::cylinder: return 0;
    case Shape::plane: return 1;
  }
  return 0;
}

}  // namespace umbi::synthetic
