#pragma once
// Test fixtures: curvature fields with known umbilics, built from closed forms (no estimator involved).
#include "curvature/curvature.hpp"
#include "mesh/mesh.hpp"
#include "mesh/random.hpp"
#include "synthetic/synthetic.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <functional>

namespace umbi::umbilics::testing {

// Field with the given per-vertex principal frame; tensor = kmin·dmin dminᵀ + kmax·dmax dmaxᵀ.
inline void push_vertex(curvature::CurvatureField& f, double kmin, double kmax, const Vec3& dmin, const Vec3& dmax,
                        const Vec3& n) {
  f.kmin.push_back(kmin);
  f.kmax.push_back(kmax);
  f.dmin.push_back(dmin);
  f.dmax.push_back(dmax);
  f.normal.push_back(n);
  f.tensor.push_back(kmin * dmin * dmin.transpose() + kmax * dmax * dmax.transpose());
}

// Exact tensors of an analytic surface at every vertex (synthetic::exact_curvature).
inline curvature::CurvatureField exact_field(const synthetic::SurfaceOptions& o, const Mesh& m) {
  curvature::CurvatureField f;
  for (const Vec3& p : m.V) {
    const synthetic::Curvature c = synthetic::exact_curvature(o, p);
    push_vertex(f, c.kmin, c.kmax, c.dmin, c.dmax, c.normal);
  }
  return f;
}

// Random (but deterministic) tangent tensors: no structure at all, many umbilics of both types.
inline curvature::CurvatureField random_field(const Mesh& m, std::uint64_t seed) {
  const std::vector<Vec3> n = vertex_normals(m);
  Rng rng(seed);
  curvature::CurvatureField f;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const Vec3 a = std::abs(n[v].x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 t1 = (a - a.dot(n[v]) * n[v]).normalized(), t2 = n[v].cross(t1);
    const double th = rng.uniform(0, 2 * M_PI);
    const Vec3 dmin = std::cos(th) * t1 + std::sin(th) * t2;
    const double k1 = rng.uniform(-1, 1), k2 = rng.uniform(-1, 1);
    push_vertex(f, std::min(k1, k2), std::max(k1, k2), dmin, n[v].cross(dmin), n[v]);
  }
  return f;
}

// n×n-vertex grid over [−s, s]², shifted by (ox, oy), lifted to z = h(x, y); faces CCW seen from +z.
inline Mesh height_grid(int n, double s, double ox, double oy, const std::function<double(double, double)>& h) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -s + 2 * s * i / (n - 1) + ox, y = -s + 2 * s * j / (n - 1) + oy;
      m.V.emplace_back(x, y, h(x, y));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n + 1, d = a + n;
      if ((i + j) % 2 == 0) {
        m.F.push_back({a, b, c});
        m.F.push_back({a, c, d});
      } else {
        m.F.push_back({a, b, d});
        m.F.push_back({b, c, d});
      }
    }
  return m;
}

// Exact principal curvatures of the graph z = h(x, y) from its first and second fundamental forms:
// II·v = κ·I·v with I = Id + ∇h∇hᵀ, II = Hess(h)/W, W = √(1 + |∇h|²); normal (−hx, −hy, 1)/W.
struct HeightDerivs {
  double hx, hy, hxx, hxy, hyy;
};
inline curvature::CurvatureField height_field(const Mesh& m, const std::function<HeightDerivs(double, double)>& d) {
  curvature::CurvatureField f;
  for (const Vec3& p : m.V) {
    const HeightDerivs q = d(p.x(), p.y());
    const double W = std::sqrt(1 + q.hx * q.hx + q.hy * q.hy);
    Eigen::Matrix2d I, II;
    I << 1 + q.hx * q.hx, q.hx * q.hy, q.hx * q.hy, 1 + q.hy * q.hy;
    II << q.hxx / W, q.hxy / W, q.hxy / W, q.hyy / W;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> es(II, I);
    const Vec3 Xx(1, 0, q.hx), Xy(0, 1, q.hy);
    const Vec3 dmin = (es.eigenvectors()(0, 0) * Xx + es.eigenvectors()(1, 0) * Xy).normalized();
    const Vec3 n = Vec3(-q.hx, -q.hy, 1).normalized();
    push_vertex(f, es.eigenvalues()(0), es.eigenvalues()(1), dmin, n.cross(dmin), n);
  }
  return f;
}

// Flat grid (z = 0) carrying the tensor κ·Id + deviator D(x + iy): kmax direction at angle arg(D)/2,
// κmax − κmin = 2|D|. Zeros of D where D ≈ c·(ζ − p) are wedges, where D ≈ c·conj(ζ − p) trisectors.
inline curvature::CurvatureField deviator_field(const Mesh& m, double kappa,
                                                const std::function<std::complex<double>(std::complex<double>)>& D) {
  curvature::CurvatureField f;
  for (const Vec3& p : m.V) {
    const std::complex<double> z = D({p.x(), p.y()});
    const double th = 0.5 * std::arg(z), r = std::abs(z);
    const Vec3 dmax(std::cos(th), std::sin(th), 0), dmin(-std::sin(th), std::cos(th), 0);
    push_vertex(f, kappa - r, kappa + r, dmin, dmax, Vec3::UnitZ());
  }
  return f;
}

}  // namespace umbi::umbilics::testing
