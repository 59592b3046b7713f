// Building blocks and invariants of the curvature stage: exact clipping against closed forms and an
// independent quadrature, the hierarchy against direct per-vertex clipping, the eigen-structure conventions,
// rotation / reordering / thread-count invariance, the curvature index, and the eq. 8.16 filter.
#include "curvature/curvature.hpp"
#include "mesh/random.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace {

using namespace umbi;
namespace cv = umbi::curvature;
namespace syn = umbi::synthetic;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

double axis_angle(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * kDeg;
}

Mesh surface(syn::Shape s, int nv, syn::Sampling sampling = syn::Sampling::regular, const Vec3& axes = syn::SurfaceOptions{}.axes) {
  syn::SurfaceOptions o;
  o.shape = s;
  o.vertices = nv;
  o.sampling = sampling;
  o.axes = axes;
  return syn::make_surface(o);
}

// ---- exact clipping primitives --------------------------------------------------------------------------

TEST(CurvatureClip, SegmentBallClosedForms) {
  // Chord of a unit ball at distance 0.6 from the centre: 2·0.8 = 1.6 of a length-4 segment.
  EXPECT_NEAR(cv::segment_ball_fraction(Vec3(-2, 0, 0), Vec3(2, 0, 0), Vec3(0, 0.6, 0), 1.0), 0.4, 1e-15);
  // One endpoint inside: from the centre outwards, 1 of 3.
  EXPECT_NEAR(cv::segment_ball_fraction(Vec3(0, 0, 0), Vec3(0, 0, 3), Vec3(0, 0, 0), 1.0), 1.0 / 3.0, 1e-15);
  // Entirely inside, entirely outside, line missing the ball, segment stopping short of it.
  EXPECT_DOUBLE_EQ(cv::segment_ball_fraction(Vec3(0.1, 0, 0), Vec3(0, 0.2, 0), Vec3(0, 0, 0), 1.0), 1.0);
  EXPECT_EQ(cv::segment_ball_fraction(Vec3(-2, 1.5, 0), Vec3(2, 1.5, 0), Vec3(0, 0, 0), 1.0), 0.0);
  EXPECT_EQ(cv::segment_ball_fraction(Vec3(2, 0, 0), Vec3(5, 0, 0), Vec3(0, 0, 0), 1.0), 0.0);
}

// Independent reference for triangle ∩ ball: scanline quadrature in the triangle's plane, each scanline's
// length inside both the triangle and the disk computed exactly (midpoint rule, n lines).
double area_by_scanlines(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& c, double r, int n) {
  const Vec3 e1 = (p1 - p0).normalized();
  const Vec3 nrm = (p1 - p0).cross(p2 - p0).normalized();
  const Vec3 e2 = nrm.cross(e1);
  auto uv = [&](const Vec3& p) { return Eigen::Vector2d((p - p0).dot(e1), (p - p0).dot(e2)); };
  const Eigen::Vector2d P[3] = {uv(p0), uv(p1), uv(p2)};
  const double h = nrm.dot(c - p0), rho2 = r * r - h * h;
  if (rho2 <= 0) return 0.0;
  const Eigen::Vector2d C = uv(c - h * nrm);
  const double vlo = std::min({P[0].y(), P[1].y(), P[2].y()}), vhi = std::max({P[0].y(), P[1].y(), P[2].y()});
  double area = 0;
  const double dv = (vhi - vlo) / n;
  for (int i = 0; i < n; ++i) {
    const double v = vlo + (i + 0.5) * dv;
    double ulo = 1e300, uhi = -1e300;
    for (int k = 0; k < 3; ++k) {
      const auto &a = P[k], &b = P[(k + 1) % 3];
      if ((a.y() - v) * (b.y() - v) > 0 || a.y() == b.y()) continue;
      const double u = a.x() + (v - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
      ulo = std::min(ulo, u);
      uhi = std::max(uhi, u);
    }
    const double dy = v - C.y();
    if (dy * dy >= rho2 || uhi < ulo) continue;
    const double half = std::sqrt(rho2 - dy * dy);
    area += std::max(0.0, std::min(uhi, C.x() + half) - std::max(ulo, C.x() - half)) * dv;
  }
  return area;
}

TEST(CurvatureClip, TriangleBallClosedForms) {
  const Vec3 a(-10, -10, 0), b(10, -10, 0), c(0, 10, 0);
  // Disk well inside the triangle, ball centre 0.6 off the plane: π(1 − 0.36).
  EXPECT_NEAR(cv::triangle_ball_area(a, b, c, Vec3(0, 0, 0.6), 1.0), kPi * 0.64, 1e-13);
  // Centre on an edge (half-disk) and on a 90° corner (quarter disk).
  EXPECT_NEAR(cv::triangle_ball_area(a, b, c, Vec3(0, -10, 0), 1.0), 0.5 * kPi, 1e-13);
  EXPECT_NEAR(cv::triangle_ball_area(Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(0, 5, 0), Vec3(0, 0, 0), 1.0), 0.25 * kPi, 1e-13);
  // Triangle inside the ball: its own area, whatever its orientation.
  EXPECT_NEAR(cv::triangle_ball_area(Vec3(0.1, 0, 0), Vec3(0, 0.2, 0.1), Vec3(0, 0, 0.3), Vec3(0, 0, 0), 1.0),
              0.5 * (Vec3(0, 0.2, 0.1) - Vec3(0.1, 0, 0)).cross(Vec3(0, 0, 0.3) - Vec3(0.1, 0, 0)).norm(), 1e-15);
  EXPECT_NEAR(cv::triangle_ball_area(Vec3(0, 0, 0.3), Vec3(0, 0.2, 0.1), Vec3(0.1, 0, 0), Vec3(0, 0, 0), 1.0),
              0.5 * (Vec3(0, 0.2, 0.1) - Vec3(0.1, 0, 0)).cross(Vec3(0, 0, 0.3) - Vec3(0.1, 0, 0)).norm(), 1e-15);
  // Plane out of reach, and a disk beside the triangle.
  EXPECT_EQ(cv::triangle_ball_area(a, b, c, Vec3(0, 0, 1.5), 1.0), 0.0);
  EXPECT_NEAR(cv::triangle_ball_area(a, b, c, Vec3(30, 0, 0), 1.0), 0.0, 1e-15);
}

TEST(CurvatureClip, TriangleBallMatchesQuadrature) {
  Rng rng(7);
  double worst = 0;
  int cut = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Vec3 p[3];
    for (auto& q : p) q = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double r = rng.uniform(0.2, 1.5);
    const double exact = cv::triangle_ball_area(p[0], p[1], p[2], c, r);
    const double full = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(full > 1e-3)) continue;
    const double ref = area_by_scanlines(p[0], p[1], p[2], c, r, 20000);
    if (exact > 1e-6 && exact < full - 1e-6) ++cut;
    worst = std::max(worst, std::abs(exact - ref) / full);
    EXPECT_GE(exact, 0.0);
    EXPECT_LE(exact, full * (1 + 1e-12));
  }
  std::printf("[curvature] triangle∩ball exact vs scanline quadrature: max |Δ|/area %.2e over %d cut triangles\n", worst, cut);
  EXPECT_GT(cut, 50);  // the sample exercises partial clipping, not only trivial cases
  EXPECT_LT(worst, 1e-6);
}

// ---- hierarchy against direct clipping --------------------------------------------------------------------

// Direct eq. 8.4: every triangle and every interior edge of the mesh clipped against the ball, no culling.
cv::CurvatureField direct(const Mesh& m, const Topology& t, double r) {
  cv::CurvatureField f;
  f.radius = r;
  f.tensor.assign(m.nv(), Eigen::Matrix3d::Zero());
  f.area.assign(m.nv(), 0.0);
  std::vector<double> beta(t.num_edges());
  for (std::size_t e = 0; e < t.num_edges(); ++e) beta[e] = signed_dihedral_angle(m, t, e);
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const Vec3 c = m.V[v];
    double area = 0;
    for (const auto& F : m.F) area += cv::triangle_ball_area(m.V[F[0]], m.V[F[1]], m.V[F[2]], c, r);
    Eigen::Matrix3d T = Eigen::Matrix3d::Zero();
    for (std::size_t e = 0; e < t.num_edges(); ++e) {
      const Vec3 &a = m.V[t.edges[e][0]], &b = m.V[t.edges[e][1]];
      T += cv::segment_ball_fraction(a, b, c, r) * cv::edge_tensor(a, b, beta[e]);
    }
    f.area[v] = area;
    f.tensor[v] = T / area;
  }
  cv::analyse(f, vertex_normals(m));
  return f;
}

double max_rel_tensor_diff(const cv::CurvatureField& a, const cv::CurvatureField& b) {
  double d = 0;
  for (std::size_t v = 0; v < a.size(); ++v) {
    d = std::max(d, (a.tensor[v] - b.tensor[v]).norm() / std::max(1e-300, b.tensor[v].norm()));
    d = std::max(d, std::abs(a.area[v] - b.area[v]) / b.area[v]);
  }
  return d;
}

TEST(CurvatureHierarchy, EqualsDirectClipping) {
  // A closed generic surface with noise (both signs of β) and an open tube (boundary edges), at a radius below
  // an edge length, a few edge lengths, and one covering most of the mesh.
  Mesh blob = surface(syn::Shape::blob, 800, syn::Sampling::jittered);
  Rng rng(3);
  const double h = mean_edge_length(blob);
  for (auto& p : blob.V) p += 0.2 * h * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  syn::SurfaceOptions co;
  co.shape = syn::Shape::cylinder;
  co.vertices = 600;
  const Mesh tube = syn::make_surface(co);
  for (const Mesh* m : {static_cast<const Mesh*>(&blob), &tube}) {
    const Topology t = Topology::build(*m);
    cv::MultiScaleEstimator est(*m, t);
    for (double pct : {0.3, 3.0, 12.0, 60.0}) {
      const double r = pct * 0.01 * est.diagonal();
      const auto fast = est.at_radius(r);
      const auto ref = direct(*m, t, r);
      const double d = max_rel_tensor_diff(fast, ref);
      double dk = 0;
      for (std::size_t v = 0; v < m->nv(); ++v)
        dk = std::max(dk, std::max(std::abs(fast.kmin[v] - ref.kmin[v]), std::abs(fast.kmax[v] - ref.kmax[v])) /
                              std::max(std::abs(ref.kmin[v]), std::abs(ref.kmax[v])));
      std::printf("[curvature] hierarchy vs direct, %s r=%.1f%%: max rel diff tensor/area %.2e, curvatures %.2e\n",
                  m == &blob ? "noisy blob" : "open tube", pct, d, dk);
      EXPECT_LE(d, 1e-9);
      EXPECT_LE(dk, 1e-9);
    }
  }
}

TEST(CurvatureHierarchy, SameBitsAtOneThread) {
  const Mesh m = surface(syn::Shape::torus, 3000, syn::Sampling::jittered);
  const Topology t = Topology::build(m);
  cv::MultiScaleEstimator est(m, t);
  const auto many = est.at_percent(4.0);
  cv::CurvatureField one;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = est.at_percent(4.0);
  }
  for (std::size_t v = 0; v < m.nv(); ++v) {
    ASSERT_EQ(many.tensor[v], one.tensor[v]) << "vertex " << v;
    ASSERT_EQ(many.kmin[v], one.kmin[v]);
    ASSERT_EQ(many.dmax[v], one.dmax[v]);
  }
}

// ---- band-limited large scales (SamplingOptions) ----------------------------------------------------------

TEST(CurvatureSampling, ExactWhereNotWorthIt) {
  const Mesh m = surface(syn::Shape::torus, 3000, syn::Sampling::jittered);
  const Topology t = Topology::build(m);
  cv::MultiScaleEstimator est(m, t);
  for (double pct : {2.0, 40.0}) {
    const double r = pct * 0.01 * est.diagonal();
    const auto exact = est.at_radius(r);
    // spacing 0, and a sample that would stand for fewer vertices than min_vertices: the exact field, bit for bit.
    for (const cv::SamplingOptions so : {cv::SamplingOptions{}, cv::SamplingOptions{.spacing = 0.125, .min_vertices = 1e9}}) {
      const auto f = est.at_radius(r, so);
      for (std::size_t v = 0; v < m.nv(); ++v) ASSERT_EQ(f.tensor[v], exact.tensor[v]) << "r=" << pct << "% vertex " << v;
    }
  }
  EXPECT_THROW(est.at_radius(1.0, cv::SamplingOptions{.spacing = -1}), std::invalid_argument);
  EXPECT_THROW(est.at_radius(1.0, cv::SamplingOptions{.spacing = 0.1, .min_vertices = 0}), std::invalid_argument);
}

TEST(CurvatureSampling, CloseToExactAndThreadIndependent) {
  const cv::SamplingOptions kEighth{.spacing = 0.125};
  // A jittered ellipsoid at the two largest scales of §8.2.4 (16 and 32 % of the diagonal; at 8 % a sample would
  // stand for fewer than min_vertices of its 10k vertices): most vertices are interpolated, the field stays
  // within a few % of eq. 8.4, and the interpolation changes no bit with the thread count. Measured: tensor
  // median 0.30 / 0.49 %, max 4.8 / 7.7 %; curvatures (relative to the larger |κ|) median 0.25 / 0.23 %.
  const Mesh m = surface(syn::Shape::ellipsoid, 10000, syn::Sampling::jittered, Vec3(3, 2, 1));
  const Topology t = Topology::build(m);
  cv::MultiScaleEstimator est(m, t);
  for (double pct : {16.0, 32.0}) {
    const double r = pct * 0.01 * est.diagonal();
    const auto exact = est.at_radius(r);
    const auto many = est.at_radius(r, kEighth);
    cv::CurvatureField one;
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
      one = est.at_radius(r, kEighth);
    }
    for (std::size_t v = 0; v < m.nv(); ++v) ASSERT_EQ(many.tensor[v], one.tensor[v]) << "r=" << pct << "% vertex " << v;
    std::vector<double> rel, dk;
    std::size_t interpolated = 0;
    for (std::size_t v = 0; v < m.nv(); ++v) {
      rel.push_back((many.tensor[v] - exact.tensor[v]).norm() / exact.tensor[v].norm());
      interpolated += rel.back() > 1e-12;  // the samples themselves differ by rounding only
      dk.push_back(std::max(std::abs(many.kmin[v] - exact.kmin[v]), std::abs(many.kmax[v] - exact.kmax[v])) /
                   std::max(std::abs(exact.kmin[v]), std::abs(exact.kmax[v])));
    }
    std::sort(rel.begin(), rel.end());
    std::sort(dk.begin(), dk.end());
    std::printf("[curvature] band-limited r=%.0f%%: %zu of %zu vertices interpolated, rel tensor diff median %.2e max %.2e, "
                "curvatures median %.2e\n", pct, interpolated, m.nv(), rel[rel.size() / 2], rel.back(), dk[dk.size() / 2]);
    EXPECT_GT(interpolated, m.nv() / 2);  // it does interpolate
    EXPECT_LT(interpolated, m.nv());      // ... but not the samples
    EXPECT_LE(rel[rel.size() / 2], 0.01);
    EXPECT_LE(rel.back(), 0.1);
    EXPECT_LE(dk[dk.size() / 2], 0.02);
  }
}

TEST(CurvatureSampling, RotationAndRenumberingPickTheSameField) {
  // The band-limited field is a function of the shape: rotated, translated and renumbered, the mesh gets the
  // same samples and so the same tensors (rotated), to rounding. Samples picked by median splits along the world
  // axes were not: rotated, other vertices were exact and the interpolated ones moved by ~1 % (and with them
  // the watermark's seeds, an RST attack being read as a re-sampling).
  const cv::SamplingOptions kEighth{.spacing = 0.125};
  const Mesh m = surface(syn::Shape::ellipsoid, 10000, syn::Sampling::jittered, Vec3(3, 2, 1));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 shift(0.3, -1.1, 2.0);
  std::vector<int> perm(m.nv());
  std::iota(perm.begin(), perm.end(), 0);
  Rng rng(9);
  for (std::size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
  Mesh mr;
  mr.V.resize(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) mr.V[perm[v]] = R * m.V[v] + shift;
  for (const auto& F : m.F) mr.F.push_back({perm[F[0]], perm[F[1]], perm[F[2]]});
  const cv::MultiScaleEstimator est(m, Topology::build(m)), estr(mr, Topology::build(mr));
  const double r = 0.32 * est.diagonal();
  const auto f = est.at_radius(r, kEighth), fr = estr.at_radius(r, kEighth), exact = est.at_radius(r);
  double d = 0, off = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    d = std::max(d, (R * f.tensor[v] * R.transpose() - fr.tensor[perm[v]]).norm() / f.tensor[v].norm());
    off = std::max(off, (f.tensor[v] - exact.tensor[v]).norm() / exact.tensor[v].norm());
  }
  std::printf("[curvature] band-limited, rotated and renumbered: max rel diff %.2e (from eq. 8.4 itself: up to %.2e)\n", d, off);
  EXPECT_LE(d, 1e-9);
  EXPECT_GT(off, 1e-6);  // it is the band-limited field, not the exact one
}

// ---- conventions ------------------------------------------------------------------------------------------

TEST(CurvatureConventions, SignsOrientationAndBoundary) {
  // Sphere: κ = +1/R with outward normals; flipped faces: κ = −1/R and normals inward.
  Mesh s = surface(syn::Shape::sphere, 2000);
  for (bool flipped : {false, true}) {
    if (flipped) flip_orientation(s);
    const Topology t = Topology::build(s);
    const auto f = cv::estimate(s, t, 0.3);
    const double sign = flipped ? -1.0 : 1.0;
    double dk = 0, dn = 0, frame = 0;
    bool ordered = true;
    for (std::size_t v = 0; v < s.nv(); ++v) {
      dk = std::max({dk, std::abs(f.kmin[v] - sign), std::abs(f.kmax[v] - sign)});
      dn = std::max(dn, 1.0 - f.normal[v].dot(s.V[v]) * sign);
      ordered = ordered && f.kmin[v] <= f.kmax[v];
      // Right-handed orthonormal frame (dmax, dmin, normal).
      frame = std::max({frame, std::abs(f.dmin[v].dot(f.normal[v].cross(f.dmax[v])) - 1.0),
                        std::abs(f.dmax[v].dot(f.normal[v])), std::abs(f.dmax[v].norm() - 1.0)});
    }
    // 2000 vertices, r = 0.3 ≈ 4 edge lengths: ≈ 7 % discretisation error, −r²/4 bias (see test_accuracy).
    EXPECT_LT(dk, 0.1) << (flipped ? "flipped" : "outward");
    EXPECT_LT(dn, 1e-4);
    EXPECT_LT(frame, 1e-12);
    EXPECT_TRUE(ordered);
  }
  // Flat patch: only boundary and β = 0 edges, so T' = 0, κ = 0, and the normal is the face normal.
  syn::SurfaceOptions po;
  po.shape = syn::Shape::plane;
  po.vertices = 900;
  const Mesh p = syn::make_surface(po);
  const auto fp = cv::estimate(p, Topology::build(p), 0.4);
  double tn = 0, kk = 0, nz = 0;
  for (std::size_t v = 0; v < p.nv(); ++v) {
    tn = std::max(tn, fp.tensor[v].norm());
    kk = std::max({kk, std::abs(fp.kmin[v]), std::abs(fp.kmax[v])});
    nz = std::max(nz, std::abs(fp.normal[v].z() - 1.0));
  }
  EXPECT_EQ(tn, 0.0);
  EXPECT_EQ(kk, 0.0);
  EXPECT_LT(nz, 1e-12);
}

TEST(CurvatureConventions, TensorEigenvectorsAreSwapped) {
  // On a cylinder every β ≠ 0 edge runs along the axis, so T' ∝ zzᵀ: its large eigenvalue 1/R has the axis —
  // the direction of MINIMUM curvature — as eigenvector (pitfall 1 of the issue).
  syn::SurfaceOptions o;
  o.shape = syn::Shape::cylinder;
  o.vertices = 4000;
  const Mesh m = syn::make_surface(o);
  const auto f = cv::estimate(m, Topology::build(m), 0.3);
  std::size_t checked = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    if (std::abs(m.V[v].z()) > 1.0) continue;
    ++checked;
    EXPECT_NEAR((f.tensor[v] * Vec3::UnitZ()).dot(Vec3::UnitZ()), f.kmax[v], 1e-12);
    EXPECT_LT(axis_angle(f.dmin[v], Vec3::UnitZ()), 1e-6);
    const Eigen::Matrix3d rebuilt = f.kmax[v] * f.dmin[v] * f.dmin[v].transpose() + f.kmin[v] * f.dmax[v] * f.dmax[v].transpose();
    EXPECT_LT((rebuilt - f.tensor[v]).norm(), 1e-9 * f.tensor[v].norm());
  }
  EXPECT_GT(checked, 1000u);
}

TEST(CurvatureConventions, PrincipalFrameOnDevelopableTensor) {
  // T' of an ideal cylinder point: eigenvalues {0, 0, 1}. The two zero eigenvalues are not separable, so the
  // normal must come from the reference normal, not from the solver's arbitrary basis (pitfall 2).
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const Eigen::Matrix3d T = Vec3::UnitZ() * Vec3::UnitZ().transpose();
  const auto p = cv::principal_frame(T, (n + Vec3(0, 0, 0.05)).normalized());
  EXPECT_LT(std::acos(std::min(1.0, p.normal.dot(n))) * kDeg, 3.0);
  EXPECT_LT(axis_angle(p.dmin, Vec3::UnitZ()), 1e-9);
  EXPECT_NEAR(p.kmax, 1.0, 1e-12);
  EXPECT_NEAR(p.kmin, 0.0, 1e-12);
  // A well separated tensor: the normal is exactly the eigenvector even if the reference is off by 30°.
  const Eigen::Matrix3d S = Eigen::Vector3d(2.0, 1.0, 0.0).asDiagonal();
  const auto q = cv::principal_frame(S, Vec3(0.5, 0, 1).normalized());
  EXPECT_NEAR(q.normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(q.kmax, 2.0, 1e-12);
  EXPECT_NEAR(q.kmin, 1.0, 1e-12);
  EXPECT_LT(axis_angle(q.dmin, Vec3::UnitX()), 1e-9);  // eigenvector of the larger eigenvalue = dmin
  EXPECT_LT(axis_angle(q.dmax, Vec3::UnitY()), 1e-9);
}

TEST(CurvatureIndex, RangeAndLandmarks) {
  EXPECT_DOUBLE_EQ(cv::curvature_index(1, 1), 0.0);    // convex umbilic
  EXPECT_DOUBLE_EQ(cv::curvature_index(-1, -1), 1.0);  // concave umbilic
  EXPECT_DOUBLE_EQ(cv::curvature_index(-1, 1), 0.5);   // minimal saddle
  EXPECT_DOUBLE_EQ(cv::curvature_index(0, 0), 0.5);    // flat
  EXPECT_NEAR(cv::curvature_index(0, 2), 0.25, 1e-15);  // convex cylinder
  EXPECT_NEAR(cv::curvature_index(-2, 0), 0.75, 1e-15);  // concave cylinder
  Rng rng(11);
  for (int i = 0; i < 1000; ++i) {
    double a = rng.uniform(-5, 5), b = rng.uniform(-5, 5);
    if (a > b) std::swap(a, b);
    const double s = cv::curvature_index(a, b);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
    EXPECT_NEAR(cv::curvature_index(-b, -a), 1.0 - s, 1e-12);  // flipping the orientation mirrors the index
  }
}

// ---- invariances ------------------------------------------------------------------------------------------

TEST(CurvatureInvariance, RotationAndVertexOrder) {
  const Mesh m = surface(syn::Shape::blob, 3000, syn::Sampling::jittered);
  const Topology t = Topology::build(m);
  const double r = 0.04 * bbox_diagonal(m);
  const auto f = cv::estimate(m, t, r);

  // Rotation: same principal curvatures, frame rotated (the hierarchy is rebuilt differently: rounding only).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Mesh mr = m;
  for (auto& p : mr.V) p = R * p;
  const auto fr = cv::estimate(mr, Topology::build(mr), r);
  double dk = 0, dn = 0, dd = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const double s = std::max(std::abs(f.kmin[v]), std::abs(f.kmax[v]));
    dk = std::max({dk, std::abs(f.kmin[v] - fr.kmin[v]) / s, std::abs(f.kmax[v] - fr.kmax[v]) / s});
    dn = std::max(dn, std::acos(std::min(1.0, (R * f.normal[v]).dot(fr.normal[v]))) * kDeg);
    if (f.kmax[v] - f.kmin[v] > 0.05 * s) dd = std::max(dd, axis_angle(R * f.dmax[v], fr.dmax[v]));
  }
  std::printf("[curvature] rotation: max rel dk %.2e, normal %.2e°, direction %.2e°\n", dk, dn, dd);
  EXPECT_LE(dk, 1e-9);
  EXPECT_LE(dn, 1e-4);  // degrees; acos near 1 resolves only ~1e-6°
  EXPECT_LE(dd, 1e-4);

  // Vertex reorder: a deterministic permutation of the vertices (faces re-indexed, rotated cyclically).
  std::vector<int> perm(m.nv());
  std::iota(perm.begin(), perm.end(), 0);
  Rng rng(5);
  for (std::size_t i = perm.size() - 1; i > 0; --i) std::swap(perm[i], perm[rng.below(i + 1)]);
  Mesh mp;
  mp.V.resize(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) mp.V[perm[v]] = m.V[v];
  for (const auto& F : m.F) mp.F.push_back({perm[F[1]], perm[F[2]], perm[F[0]]});
  std::reverse(mp.F.begin(), mp.F.end());
  const auto fp = cv::estimate(mp, Topology::build(mp), r);
  double dT = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const int w = perm[v];
    dT = std::max(dT, (f.tensor[v] - fp.tensor[w]).norm() / f.tensor[v].norm());
    const double s = std::max(std::abs(f.kmin[v]), std::abs(f.kmax[v]));
    dT = std::max({dT, std::abs(f.kmin[v] - fp.kmin[w]) / s, std::abs(f.kmax[v] - fp.kmax[w]) / s});
  }
  std::printf("[curvature] vertex reorder: max rel diff %.2e\n", dT);
  EXPECT_LE(dT, 1e-9);
}

// ---- eq. 8.16 filter --------------------------------------------------------------------------------------

TEST(CurvatureFilter, ZeroStepsIsIdentity) {
  const Mesh m = surface(syn::Shape::ellipsoid, 2000);
  const Topology t = Topology::build(m);
  const auto f = cv::estimate(m, t, 0.2);
  cv::FilterOptions o;
  o.steps = 0;
  const auto g = cv::filter(m, t, f, o);
  for (std::size_t v = 0; v < m.nv(); ++v) {
    ASSERT_EQ(g.tensor[v], f.tensor[v]);
    ASSERT_EQ(g.dmax[v], f.dmax[v]);
    ASSERT_EQ(g.normal[v], f.normal[v]);
    ASSERT_EQ(g.kmin[v], f.kmin[v]);
  }
  o.steps = -1;
  EXPECT_THROW(cv::filter(m, t, f, o), std::invalid_argument);
}

TEST(CurvatureFilter, ReducesDirectionNoise) {
  // Noisy ellipsoid (3, 2, 1): vertices moved along random directions by 0.15 edge lengths, small radius so that
  // the raw field is noisy; two steps of eq. 8.16 must bring the directions and normals closer to the exact ones.
  syn::SurfaceOptions o;
  o.shape = syn::Shape::ellipsoid;
  o.vertices = 10000;
  Mesh m = syn::make_surface(o);
  Rng rng(17);
  const double h = mean_edge_length(m);
  for (auto& p : m.V) p += 0.15 * h * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  const Topology t = Topology::build(m);
  const auto raw = cv::estimate(m, t, 2.5 * h);
  const auto smooth = cv::filter(m, t, raw, cv::FilterOptions{});
  double draw = 0, dsm = 0, nraw = 0, nsm = 0;
  long n = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const auto ex = syn::exact_curvature(o, m.V[v]);
    nraw += std::acos(std::min(1.0, raw.normal[v].dot(ex.normal))) * kDeg;
    nsm += std::acos(std::min(1.0, smooth.normal[v].dot(ex.normal))) * kDeg;
    if (ex.kmax - ex.kmin < 0.1 * ex.kmax) continue;
    draw += axis_angle(raw.dmax[v], ex.dmax);
    dsm += axis_angle(smooth.dmax[v], ex.dmax);
    ++n;
    // The filtered frame stays orthonormal and carries the original curvatures.
    EXPECT_NEAR(smooth.dmax[v].dot(smooth.normal[v]), 0.0, 1e-12);
    EXPECT_NEAR(smooth.dmin[v].dot(smooth.normal[v].cross(smooth.dmax[v])), 1.0, 1e-12);
    const auto p = cv::principal_frame(smooth.tensor[v], smooth.normal[v]);
    EXPECT_NEAR(p.kmax, raw.kmax[v], 1e-9 * std::abs(raw.kmax[v]) + 1e-12);
  }
  draw /= n;
  dsm /= n;
  nraw /= m.nv();
  nsm /= m.nv();
  std::printf("[curvature] filter (2 steps, nu 0.5) on a noisy ellipsoid: direction error %.2f° -> %.2f°, normal %.2f° -> %.2f°\n",
              draw, dsm, nraw, nsm);
  EXPECT_LT(dsm, 0.8 * draw);
  EXPECT_LT(nsm, nraw);
}

}  // namespace
