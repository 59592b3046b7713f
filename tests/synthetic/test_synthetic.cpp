// Analytic surfaces: the ground truth every estimator is tested against, so they are tested against
// closed forms themselves (volumes, Euler characteristic, Gauss–Bonnet, implicit equations, umbilic formula).
#include "mesh/topology.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace umbi;
using namespace umbi::synthetic;

namespace {

constexpr double kPi = std::numbers::pi;

SurfaceOptions opts(Shape s, int vertices = 4000, Sampling sampling = Sampling::regular) {
  SurfaceOptions o;
  o.shape = s;
  o.vertices = vertices;
  o.sampling = sampling;
  return o;
}

const Shape kAll[] = {Shape::sphere, Shape::ellipsoid, Shape::torus, Shape::blob, Shape::cylinder, Shape::plane};

// Residual of the shape's implicit equation at x (0 on the surface).
double residual(const SurfaceOptions& o, const Vec3& x) {
  switch (o.shape) {
    case Shape::sphere: return x.squaredNorm() / (o.radius * o.radius) - 1.0;
    case Shape::ellipsoid: return x.cwiseQuotient(o.axes).squaredNorm() - 1.0;
    case Shape::torus: {
      const double d = std::hypot(x.x(), x.y()) - o.torus_R;
      return (d * d + x.z() * x.z()) / (o.torus_r * o.torus_r) - 1.0;
    }
    case Shape::cylinder: return std::hypot(x.x(), x.y()) / o.radius - 1.0;
    case Shape::plane: return x.z();
    case Shape::blob: return (project_to_surface(o, x) - x).norm();
  }
  return 1.0;
}

Vec3 centroid(const Mesh& m, std::size_t f) {
  return (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
}

}  // namespace

TEST(Synthetic, ParseShapeRoundTripAndRejectsUnknown) {
  for (Shape s : kAll) EXPECT_EQ(parse_shape(shape_name(s)), s);
  EXPECT_THROW(parse_shape("klein_bottle"), std::invalid_argument);
}

TEST(Synthetic, VertexCountsNearRequest) {
  for (Shape s : kAll)
    for (int n : {1000, 10000}) {
      const Mesh m = make_surface(opts(s, n));
      EXPECT_NEAR(static_cast<double>(m.nv()), n, 0.1 * n) << shape_name(s) << " " << n;
    }
  // Geodesic spheres have exactly 10n² + 2 vertices and 20n² faces.
  const Mesh m = make_surface(opts(Shape::sphere, 10000));
  EXPECT_EQ(m.nv(), 10242u);
  EXPECT_EQ(m.nf(), 20480u);
}

TEST(Synthetic, TopologyMatchesShape) {
  for (Shape s : kAll)
    for (Sampling sm : {Sampling::regular, Sampling::jittered}) {
      const Mesh m = make_surface(opts(s, 3000, sm));
      const Topology t = Topology::build(m);
      const TopologySummary ts = summarize_topology(m, t);
      EXPECT_EQ(t.nonmanifold_edges, 0u) << shape_name(s);
      EXPECT_EQ(ts.components, 1) << shape_name(s);
      EXPECT_EQ(ts.euler_characteristic, euler_characteristic(s)) << shape_name(s);
      const int loops = s == Shape::cylinder ? 2 : s == Shape::plane ? 1 : 0;
      EXPECT_EQ(ts.boundary_loops, loops) << shape_name(s);
      // Every edge has its two faces running it in opposite directions: consistent orientation.
      for (std::size_t e = 0; e < t.num_edges(); ++e)
        if (!t.is_boundary_edge(e)) {
          EXPECT_NE(t.edge_faces[e][0], t.edge_faces[e][1]);
        }
      Mesh copy = m;
      EXPECT_EQ(remove_unreferenced_vertices(copy), 0u) << shape_name(s);
    }
}

TEST(Synthetic, OutwardOrientationAndAnalyticVolume) {
  SurfaceOptions s = opts(Shape::sphere, 10000);
  s.radius = 1.7;
  const double vs = signed_volume(make_surface(s));
  EXPECT_NEAR(vs, 4.0 / 3.0 * kPi * std::pow(1.7, 3), 0.01 * 4.0 / 3.0 * kPi * std::pow(1.7, 3));
  const SurfaceOptions e = opts(Shape::ellipsoid, 10000);
  const double ve = 4.0 / 3.0 * kPi * e.axes.prod();
  EXPECT_NEAR(signed_volume(make_surface(e)), ve, 0.01 * ve);
  const SurfaceOptions t = opts(Shape::torus, 10000);
  const double vt = 2 * kPi * kPi * t.torus_R * t.torus_r * t.torus_r;
  EXPECT_NEAR(signed_volume(make_surface(t)), vt, 0.01 * vt);
  EXPECT_GT(signed_volume(make_surface(opts(Shape::blob, 4000))), 0.0);
  // Open shapes: faces agree with the analytic outward normal.
  for (Shape sh : {Shape::cylinder, Shape::plane}) {
    const SurfaceOptions o = opts(sh, 2000);
    const Mesh m = make_surface(o);
    for (std::size_t f = 0; f < m.nf(); ++f)
      ASSERT_GT(face_normal_area(m, f).dot(exact_curvature(o, centroid(m, f)).normal), 0.0) << shape_name(sh);
  }
}

TEST(Synthetic, VerticesLieExactlyOnTheSurface) {
  for (Shape s : kAll)
    for (Sampling sm : {Sampling::regular, Sampling::jittered}) {
      const SurfaceOptions o = opts(s, 3000, sm);
      const Mesh m = make_surface(o);
      double worst = 0;
      for (const auto& v : m.V) worst = std::max(worst, std::abs(residual(o, v)));
      EXPECT_LE(worst, 1e-12) << shape_name(s) << (sm == Sampling::jittered ? " jittered" : " regular");
    }
}

TEST(Synthetic, JitterMovesVerticesWithoutFlips) {
  for (Shape s : kAll) {
    const SurfaceOptions reg = opts(s, 3000), jit = opts(s, 3000, Sampling::jittered);
    const Mesh a = make_surface(reg), b = make_surface(jit);
    ASSERT_EQ(a.nv(), b.nv());
    ASSERT_EQ(a.F, b.F);
    double move = 0;
    for (std::size_t v = 0; v < a.nv(); ++v) move += (a.V[v] - b.V[v]).norm();
    move /= static_cast<double>(a.nv());
    EXPECT_GT(move, 0.1 * mean_edge_length(a)) << shape_name(s);
    int flipped = 0;
    for (std::size_t f = 0; f < b.nf(); ++f)
      if (!(face_normal_area(b, f).dot(exact_curvature(jit, centroid(b, f)).normal) > 0)) ++flipped;
    EXPECT_EQ(flipped, 0) << shape_name(s);
    // Same seed → same bits; another seed → another sampling.
    EXPECT_EQ(fingerprint(make_surface(jit)), fingerprint(b));
    SurfaceOptions other = jit;
    other.jitter_seed = 2;
    EXPECT_NE(fingerprint(make_surface(other)), fingerprint(b));
  }
}

TEST(Synthetic, SphereCurvatureIsOneOverR) {
  SurfaceOptions o = opts(Shape::sphere, 2000);
  o.radius = 2.5;
  for (const auto& v : make_surface(o).V) {
    const Curvature c = exact_curvature(o, v);
    ASSERT_NEAR(c.kmin, 0.4, 1e-15);
    ASSERT_NEAR(c.kmax, 0.4, 1e-15);
    ASSERT_NEAR((c.normal - v / 2.5).norm(), 0.0, 1e-14);
  }
}

TEST(Synthetic, CylinderTorusPlaneClosedForms) {
  const SurfaceOptions cy = opts(Shape::cylinder);
  const Curvature cc = exact_curvature(cy, Vec3(0.0, 1.0, 0.3));
  EXPECT_DOUBLE_EQ(cc.kmin, 0.0);
  EXPECT_DOUBLE_EQ(cc.kmax, 1.0);
  EXPECT_NEAR(std::abs(cc.dmin.z()), 1.0, 1e-15);
  const SurfaceOptions to = opts(Shape::torus);
  // Outer equator (v = 0): κ = 1/r and 1/(R + r); inner equator (v = π): 1/r and −1/(R − r).
  const Curvature outer = exact_curvature(to, Vec3(1.4, 0, 0)), inner = exact_curvature(to, Vec3(0, -0.6, 0));
  EXPECT_NEAR(outer.kmax, 2.5, 1e-14);
  EXPECT_NEAR(outer.kmin, 1.0 / 1.4, 1e-14);
  EXPECT_NEAR(inner.kmax, 2.5, 1e-14);
  EXPECT_NEAR(inner.kmin, -1.0 / 0.6, 1e-13);
  const Curvature pl = exact_curvature(opts(Shape::plane), Vec3(0.2, 0.3, 0.1));
  EXPECT_EQ(pl.kmin, 0.0);
  EXPECT_EQ(pl.kmax, 0.0);
}

// Ellipsoid closed forms: at an axis end the principal curvatures are (axis)/(other axis)², and everywhere
// K = 1 / (a²b²c² (x²/a⁴ + y²/b⁴ + z²/c⁴)²).
TEST(Synthetic, EllipsoidCurvatureClosedForms) {
  const SurfaceOptions o = opts(Shape::ellipsoid, 2000, Sampling::jittered);
  const double a = o.axes.x(), b = o.axes.y(), c = o.axes.z();
  const Curvature px = exact_curvature(o, Vec3(a, 0, 0));
  EXPECT_NEAR(px.kmin, a / (b * b), 1e-14);
  EXPECT_NEAR(px.kmax, a / (c * c), 1e-14);
  EXPECT_NEAR(std::abs(px.dmax.z()), 1.0, 1e-14);  // the tighter bend is towards the short axis
  const Curvature pz = exact_curvature(o, Vec3(0, 0, -c));
  EXPECT_NEAR(pz.kmin, c / (a * a), 1e-14);
  EXPECT_NEAR(pz.kmax, c / (b * b), 1e-14);
  EXPECT_NEAR(pz.normal.z(), -1.0, 1e-15);
  double worst = 0;
  for (const auto& v : make_surface(o).V) {
    const double q = v.x() * v.x() / std::pow(a, 4) + v.y() * v.y() / std::pow(b, 4) + v.z() * v.z() / std::pow(c, 4);
    const double K = 1.0 / (a * a * b * b * c * c * q * q);
    worst = std::max(worst, std::abs(exact_curvature(o, v).gaussian() - K) / K);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(Synthetic, PrincipalFramesAreOrthonormalAndTangent) {
  for (Shape s : kAll) {
    const SurfaceOptions o = opts(s, 1000, Sampling::jittered);
    const Mesh m = make_surface(o);
    for (std::size_t f = 0; f < m.nf(); f += 7) {
      const Curvature c = exact_curvature(o, centroid(m, f));
      ASSERT_LE(c.kmin, c.kmax);
      ASSERT_NEAR(c.normal.norm(), 1.0, 1e-12);
      ASSERT_NEAR(c.dmin.norm(), 1.0, 1e-12);
      ASSERT_NEAR(c.dmax.norm(), 1.0, 1e-12);
      ASSERT_NEAR(c.dmin.dot(c.dmax), 0.0, 1e-12);
      ASSERT_NEAR(c.dmin.dot(c.normal), 0.0, 1e-12);
      ASSERT_NEAR(c.dmax.dot(c.normal), 0.0, 1e-12);
    }
  }
}

// Σ K·area over faces (K at the projected centroid) against Gauss–Bonnet ∫K dA = 2πχ.
TEST(Synthetic, GaussBonnetByQuadrature) {
  for (Shape s : {Shape::sphere, Shape::ellipsoid, Shape::blob, Shape::torus}) {
    const SurfaceOptions o = opts(s, 10000);
    const Mesh m = make_surface(o);
    double total = 0, total_abs = 0;
    for (std::size_t f = 0; f < m.nf(); ++f) {
      const double k = exact_curvature(o, centroid(m, f)).gaussian() * face_area(m, f);
      total += k, total_abs += std::abs(k);
    }
    const double expect = 2 * kPi * euler_characteristic(s);
    EXPECT_NEAR(total, expect, 0.01 * total_abs) << shape_name(s);
  }
}

TEST(Synthetic, EllipsoidUmbilicsAreTheOnlyUmbilics) {
  const SurfaceOptions o = opts(Shape::ellipsoid, 4000);
  const auto umb = ellipsoid_umbilics(o.axes);
  ASSERT_EQ(umb.size(), 4u);
  for (const auto& u : umb) {
    EXPECT_NEAR(residual(o, u), 0.0, 1e-14);
    EXPECT_NEAR(u.y(), 0.0, 0.0);
    const Curvature c = exact_curvature(o, u);
    EXPECT_LT(c.kmax - c.kmin, 1e-9);
  }
  // Elsewhere the principal curvatures differ, growing with the distance to the nearest umbilic.
  const Mesh m = make_surface(o);
  int checked = 0;
  for (const auto& v : m.V) {
    double d = 1e9;
    for (const auto& u : umb) d = std::min(d, (v - u).norm());
    if (d < 0.05) continue;
    const Curvature c = exact_curvature(o, v);
    ASSERT_GT(c.kmax - c.kmin, 1e-4) << v.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 3900);
  EXPECT_TRUE(ellipsoid_umbilics(Vec3(2, 2, 1)).empty());
  EXPECT_TRUE(ellipsoid_umbilics(Vec3(1, 1, 1)).empty());
}

// Closest-point projection: a point pushed off the surface along its normal by d < focal distance comes back.
TEST(Synthetic, ProjectionRecoversTheFootPoint) {
  for (Shape s : kAll) {
    const SurfaceOptions o = opts(s, 1000, Sampling::jittered);
    const Mesh m = make_surface(o);
    double worst = 0;
    for (std::size_t i = 0; i < m.nv(); i += 3) {
      const Vec3& x = m.V[i];
      const Curvature c = exact_curvature(o, x);
      if (s == Shape::cylinder && std::abs(std::abs(x.z()) - 0.5 * o.height) < 1e-9) continue;  // rim
      if (s == Shape::plane && x.head<2>().cwiseAbs().maxCoeff() > 0.5 * o.size - 1e-9) continue;
      for (double d : {0.02, -0.02}) worst = std::max(worst, (project_to_surface(o, x + d * c.normal) - x).norm());
    }
    EXPECT_LE(worst, 1e-10) << shape_name(s);
  }
}

// The blob's analytic Hessian against a finite difference of its normals along the principal directions.
TEST(Synthetic, BlobCurvatureMatchesNormalVariation) {
  const SurfaceOptions o = opts(Shape::blob, 500);
  const Mesh m = make_surface(o);
  const double h = 1e-6;
  double worst = 0;
  for (const auto& x : m.V) {
    const Curvature c = exact_curvature(o, x);
    for (const auto& [d, k] : {std::pair{c.dmin, c.kmin}, std::pair{c.dmax, c.kmax}}) {
      const Vec3 xp = project_to_surface(o, x + h * d), xm = project_to_surface(o, x - h * d);
      const Vec3 dn = exact_curvature(o, xp).normal - exact_curvature(o, xm).normal;
      worst = std::max(worst, std::abs(dn.dot(d) / (xp - xm).dot(d) - k));
    }
  }
  EXPECT_LT(worst, 1e-7);  // central difference at h = 1e-6: truncation ~1e-12, rounding ~1e-10
}

TEST(Synthetic, ExactGeodesicClosedForms) {
  SurfaceOptions s = opts(Shape::sphere);
  s.radius = 2.0;
  EXPECT_NEAR(exact_geodesic(s, Vec3(2, 0, 0), Vec3(0, 2, 0)), kPi, 1e-14);
  EXPECT_NEAR(exact_geodesic(s, Vec3(2, 0, 0), Vec3(-2, 0, 0)), 2 * kPi, 1e-14);
  const SurfaceOptions c = opts(Shape::cylinder);
  // Points at azimuth 170° and −170°: the shorter way round is 20°.
  const double a = 170.0 / 180.0 * kPi;
  EXPECT_NEAR(exact_geodesic(c, Vec3(std::cos(a), std::sin(a), 0), Vec3(std::cos(a), -std::sin(a), 1.0)),
              std::hypot(20.0 / 180.0 * kPi, 1.0), 1e-14);
  EXPECT_NEAR(exact_geodesic(opts(Shape::plane), Vec3(0, 0, 0), Vec3(0.3, 0.4, 0)), 0.5, 1e-15);
  EXPECT_THROW(exact_geodesic(opts(Shape::torus), Vec3(1, 0, 0), Vec3(0, 1, 0)), std::invalid_argument);
}
