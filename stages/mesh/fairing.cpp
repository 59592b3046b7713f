#include "mesh/fairing.hpp"

#include "mesh/topology.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace umbi {

namespace {

Mesh fair(const Mesh& m, const FairingOptions& o) {
  const auto n = static_cast<Eigen::Index>(m.nv());
  // A sinusoid of wavenumber k is an eigenfunction of the Laplace–Beltrami operator with eigenvalue k², so
  // each step multiplies it by 1/(1 + τk²) and one pass of `steps` of them by f = (1 + τk²)^−steps; the
  // `passes` together keep 1 − (1 − f)^passes (FairingOptions::passes), which is 1/2 at k0 = 2π/wavelength
  // when f(k0) = 1 − 2^(−1/passes) (one pass: (1 + τ k0²)^steps = 2).
  const double lambda = o.wavelength_percent / 100 * principal_diagonal(m);
  const double k0 = 2 * std::numbers::pi / lambda;
  const double f0 = 1 - std::pow(2.0, -1.0 / o.passes);
  const double tau = (std::pow(1 / f0, 1.0 / o.steps) - 1) / (k0 * k0);
  const CotanLaplacian op = cotan_laplacian(m);
  Eigen::VectorXd mass = op.mass;
  if (o.pin_boundary) {
    const std::vector<char> border = Topology::build(m).boundary_vertices();
    for (Eigen::Index v = 0; v < n; ++v)
      if (border[static_cast<std::size_t>(v)]) mass[v] = op.mass[v] * 1e8;
  }
  Eigen::SparseMatrix<double> A = tau * op.stiffness;
  for (Eigen::Index v = 0; v < n; ++v) A.coeffRef(v, v) += mass[v];
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("implicit_fairing: sparse factorisation failed");
  Eigen::MatrixXd X0(n, 3);
  for (Eigen::Index v = 0; v < n; ++v) X0.row(v) = m.V[static_cast<std::size_t>(v)].transpose();
  auto pass = [&](Eigen::MatrixXd X) {
    for (int s = 0; s < o.steps; ++s) {
      const Eigen::MatrixXd rhs = mass.asDiagonal() * X;  // a temporary: the solve permutes its right-hand side into X
      X = ldlt.solve(rhs);
      if (ldlt.info() != Eigen::Success) throw std::runtime_error("implicit_fairing: sparse solve failed");
    }
    return X;
  };
  Eigen::MatrixXd X = pass(X0);
  for (int p = 1; p < o.passes; ++p) X += pass(X0 - X);
  Mesh out = m;
  for (Eigen::Index v = 0; v < n; ++v) out.V[static_cast<std::size_t>(v)] = X.row(v).transpose();
  return out;
}

}  // namespace

CotanLaplacian cotan_laplacian(const Mesh& m) {
  const auto n = static_cast<Eigen::Index>(m.nv());
  std::vector<Eigen::Triplet<double>> tr;
  tr.reserve(m.nf() * 12);
  CotanLaplacian out;
  out.mass = Eigen::VectorXd::Zero(n);
  for (const Face& f : m.F) {
    const Vec3 p[3] = {m.V[f[0]], m.V[f[1]], m.V[f[2]]};
    const double area2 = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    // A degenerate face has no area and no well-defined angles: it contributes neither mass nor stiffness.
    const double scale = std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[1]).squaredNorm(), (p[0] - p[2]).squaredNorm()});
    if (!(area2 > 1e-12 * scale)) continue;
    for (int c = 0; c < 3; ++c) out.mass[f[c]] += area2 / 6;
    for (int c = 0; c < 3; ++c) {
      const int i = f[(c + 1) % 3], j = f[(c + 2) % 3];
      const Vec3 a = m.V[i] - p[c], b = m.V[j] - p[c];
      const double w = 0.5 * a.dot(b) / area2;
      tr.emplace_back(i, j, -w);
      tr.emplace_back(j, i, -w);
      tr.emplace_back(i, i, w);
      tr.emplace_back(j, j, w);
    }
  }
  for (Eigen::Index v = 0; v < n; ++v)
    if (!(out.mass[v] > 0)) out.mass[v] = 1;
  out.stiffness.resize(n, n);
  out.stiffness.setFromTriplets(tr.begin(), tr.end());
  return out;
}

Mesh implicit_fairing(const Mesh& m, const FairingOptions& o) {
  if (!(o.wavelength_percent >= 0) || !std::isfinite(o.wavelength_percent))
    throw std::invalid_argument("implicit_fairing: wavelength_percent must be a finite number >= 0");
  if (o.steps < 1) throw std::invalid_argument("implicit_fairing: steps must be >= 1");
  if (o.passes < 1) throw std::invalid_argument("implicit_fairing: passes must be >= 1");
  if (o.wavelength_percent == 0 || m.nv() == 0) return m;
  // Solved in the canonical order (mesh.hpp), so the result does not depend on the vertex and face order of
  // the input, rounding included (the `reorder` attack changes no bit of the watermark).
  const CanonicalMesh c = canonical_order(m);
  return with_canonical_positions(m, c, fair(c.mesh, o).V);
}

}  // namespace umbi
