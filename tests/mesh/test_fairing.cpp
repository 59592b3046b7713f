// Implicit fairing (mesh/fairing.hpp): the analytic shrink of a sphere, independence of the sampling (a midpoint
// subdivision is the same surface), of the vertex order, and of a similarity.
#include "attacks/attacks.hpp"
#include "mesh/fairing.hpp"
#include "mesh/topology.hpp"
#include "synthetic/synthetic.hpp"
#include "../common/reorder.hpp"
#include "../common/surfaces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace umbi;

namespace {

Mesh sphere(int vertices) { return umbi::testing::analytic_surface(synthetic::Shape::sphere, vertices, synthetic::Sampling::regular); }

double rms_displacement(const Mesh& a, const Mesh& b, std::size_t n) {
  double s = 0;
  for (std::size_t v = 0; v < n; ++v) s += (a.V[v] - b.V[v]).squaredNorm();
  return std::sqrt(s / static_cast<double>(n));
}

}  // namespace

TEST(Fairing, SphereShrinksByTheHeatFlowFactor) {
  // The coordinates of a sphere of radius R are eigenfunctions of the Laplace–Beltrami operator with eigenvalue
  // 2/R², so each backward-Euler step scales the sphere by 1/(1 + 2τ/R²) exactly in the continuum, with
  // τ = (2^{1/steps} − 1)/k0², k0 = 2π/wavelength.
  const Mesh m = sphere(10000);
  FairingOptions o;
  o.wavelength_percent = 40;  // long, so that the shrink is well above the discretisation error
  o.steps = 4;
  const Mesh f = implicit_fairing(m, o);
  const double diag = principal_diagonal(m), R = 1.0;
  const double k0 = 2 * std::numbers::pi / (o.wavelength_percent / 100 * diag);
  const double tau = (std::pow(2.0, 1.0 / o.steps) - 1) / (k0 * k0);
  const double expected = R / std::pow(1 + 2 * tau / (R * R), o.steps);
  double lo = 1e9, hi = 0;
  for (const Vec3& p : f.V) lo = std::min(lo, p.norm()), hi = std::max(hi, p.norm());
  std::printf("sphere: expected radius %.6f, faired %.6f .. %.6f (shrink %.4f)\n", expected, lo, hi, 1 - expected);
  EXPECT_NEAR(lo, expected, 0.02 * (1 - expected));
  EXPECT_NEAR(hi, expected, 0.02 * (1 - expected));
}

TEST(Fairing, ResidualPassesKeepOneMinusTheMissingPartToThePower) {
  // Pass p adds the fairing of what the earlier passes left (FairingOptions::passes), so the sphere's coordinate
  // mode, kept by f = (1 + 2τ/R²)^−steps by one pass, is kept by 1 − (1 − f)^passes, with τ set so that the
  // passes together halve the given wavelength: f(k0) = 1 − 2^(−1/passes). At the same half-wavelength two
  // passes shrink the sphere (a mode longer than the cut-off, like a thin limb) several times less than one.
  const Mesh m = sphere(10000);
  const double diag = principal_diagonal(m), R = 1.0;
  double shrink[4] = {};
  for (int passes : {1, 2, 3}) {
    FairingOptions o;
    o.wavelength_percent = 40;
    o.steps = 4;
    o.passes = passes;
    const Mesh f = implicit_fairing(m, o);
    const double k0 = 2 * std::numbers::pi / (o.wavelength_percent / 100 * diag);
    const double f0 = 1 - std::pow(2.0, -1.0 / passes);
    const double tau = (std::pow(1 / f0, 1.0 / o.steps) - 1) / (k0 * k0);
    const double one = 1 / std::pow(1 + 2 * tau / (R * R), o.steps);
    const double expected = R * (1 - std::pow(1 - one, passes));
    double lo = 1e9, hi = 0;
    for (const Vec3& p : f.V) lo = std::min(lo, p.norm()), hi = std::max(hi, p.norm());
    std::printf("passes %d: expected radius %.6f, faired %.6f .. %.6f\n", passes, expected, lo, hi);
    // The discretisation error is ~1.6e-4 of R whatever the passes: 0.2 % of one pass's shrink, 3.5 % of three's.
    EXPECT_NEAR(lo, expected, 0.04 * (1 - expected));
    EXPECT_NEAR(hi, expected, 0.04 * (1 - expected));
    shrink[passes] = 1 - 0.5 * (lo + hi);
  }
  EXPECT_LT(shrink[2], 0.5 * shrink[1]);
  EXPECT_LT(shrink[3], shrink[2]);
  FairingOptions bad;
  bad.wavelength_percent = 5;
  bad.passes = 0;
  EXPECT_THROW(implicit_fairing(m, bad), std::invalid_argument);
}

TEST(Fairing, PinnedBoundaryStaysAndOnlyThere) {
  // A cropped blob: its border vertices stay where they are (the 1e8 mass leaves them ~1e-8 of the interior's
  // motion), the interior is still smoothed, and the pin confines the border's pull on the surface: beside the
  // border the free fairing moves the surface more than far from it, the pinned one less. On a closed mesh the
  // option changes no bit.
  const Mesh closed = umbi::testing::analytic_surface(synthetic::Shape::blob, 5000, synthetic::Sampling::regular);
  attacks::CroppingOptions co;
  co.strength = 20;
  const Mesh m = attacks::cropping(closed, co, 7).mesh;
  const std::vector<char> border = Topology::build(m).boundary_vertices();
  FairingOptions o;
  o.wavelength_percent = 10;
  o.passes = 2;
  const Mesh free_ = implicit_fairing(m, o);
  o.pin_boundary = true;
  const Mesh pinned = implicit_fairing(m, o);
  double border_max = 0;
  std::size_t nb = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    if (border[v]) {
      border_max = std::max(border_max, (pinned.V[v] - m.V[v]).norm());
      ++nb;
    }
  }
  const double moved = rms_displacement(pinned, m, m.nv());  // over every vertex
  const double free_border = [&] {
    double s = 0;
    for (std::size_t v = 0; v < m.nv(); ++v)
      if (border[v]) s += (free_.V[v] - m.V[v]).squaredNorm();
    return std::sqrt(s / static_cast<double>(nb));
  }();
  std::printf("cropped blob: %zu border vertices; pinned: border max %.3e, rms %.3e; free: border rms %.3e\n", nb, border_max,
              moved, free_border);
  ASSERT_GT(nb, 20u);
  EXPECT_GT(moved, 1e-4 * principal_diagonal(m));
  EXPECT_LT(border_max, 1e-6 * moved);
  EXPECT_GT(free_border, moved);  // free, the border moves more than the surface on average
  o.passes = 1;
  const Mesh a = implicit_fairing(closed, o);
  o.pin_boundary = false;
  const Mesh b = implicit_fairing(closed, o);
  EXPECT_EQ(a.V, b.V);
}

TEST(Fairing, ResamplingTheSameSurfaceGivesTheSameFairedSurface) {
  // A midpoint subdivision moves no point of the surface; the faired copies must agree at the original vertices
  // (V' keeps the original vertices first) far better than the uniform Taubin sweeps, whose reach is a number
  // of edges: 40 Taubin steps on the subdivided copy smooth a quarter of the area the same steps smooth on the
  // original.
  const Mesh m = umbi::testing::analytic_surface(synthetic::Shape::blob, 5000, synthetic::Sampling::regular);
  attacks::SubdivisionOptions sd;
  sd.scheme = attacks::SubdivisionScheme::midpoint;
  const Mesh fine = attacks::subdivision(m, sd).mesh;
  FairingOptions o;
  o.wavelength_percent = 10;
  const Mesh a = implicit_fairing(m, o), b = implicit_fairing(fine, o);
  const double moved = rms_displacement(a, m, m.nv()), differ = rms_displacement(a, b, m.nv());
  attacks::SmoothingOptions t;
  t.iterations = 40;
  t.lambda = 0.5;
  t.taubin_mu = -0.53;
  const Mesh ta = attacks::smoothing(m, t).mesh, tb = attacks::smoothing(fine, t).mesh;
  const double t_moved = rms_displacement(ta, m, m.nv()), t_differ = rms_displacement(ta, tb, m.nv());
  std::printf("fairing: moved %.3e, coarse vs fine %.3e (%.1f %%); Taubin: moved %.3e, coarse vs fine %.3e (%.1f %%)\n", moved,
              differ, 100 * differ / moved, t_moved, t_differ, 100 * t_differ / t_moved);
  EXPECT_GT(moved, 1e-4 * principal_diagonal(m));  // it does smooth
  EXPECT_LT(differ, 0.1 * moved);
  EXPECT_LT(differ, 0.25 * t_differ);
}

TEST(Fairing, VertexOrderAndSimilarityChangeNothing) {
  const Mesh m = umbi::testing::analytic_surface(synthetic::Shape::blob, 3000, synthetic::Sampling::regular);
  FairingOptions o;
  o.wavelength_percent = 8;
  const Mesh a = implicit_fairing(m, o);
  const auto r = umbi::testing::reorder(m, 99);
  const Mesh b = implicit_fairing(r.mesh, o);
  for (std::size_t v = 0; v < m.nv(); ++v) ASSERT_EQ(a.V[v], b.V[r.vmap[v]]) << "vertex " << v;
  // Scaled and translated: the wavelength is relative to the (rotation-invariant) diagonal, so the faired
  // surface is the similar image of the original's, up to rounding.
  Mesh s = m;
  for (Vec3& p : s.V) p = 2.5 * p + Vec3(1, -2, 3);
  const Mesh c = implicit_fairing(s, o);
  double err = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) err = std::max(err, (c.V[v] - (2.5 * a.V[v] + Vec3(1, -2, 3))).norm());
  EXPECT_LT(err, 1e-9 * principal_diagonal(s));
}

TEST(Fairing, BadOptionsAreRejected) {
  const Mesh m = sphere(200);
  FairingOptions o;
  o.wavelength_percent = -1;
  EXPECT_THROW(implicit_fairing(m, o), std::invalid_argument);
  o.wavelength_percent = 5;
  o.steps = 0;
  EXPECT_THROW(implicit_fairing(m, o), std::invalid_argument);
  o.steps = 4;
  o.wavelength_percent = 0;  // off: the mesh itself
  EXPECT_EQ(implicit_fairing(m, o).V, m.V);
}
