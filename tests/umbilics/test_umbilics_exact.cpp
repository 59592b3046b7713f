// Umbilic detection on exact tensor fields (no estimator): the analytic ground truth and the invariants.
#include "umbilics/umbilics.hpp"

#include "fields.hpp"
#include "mesh/io.hpp"
#include "mesh/topology.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <complex>
#include <cstdio>

namespace umbi::umbilics {
namespace {

using testing::deviator_field;
using testing::exact_field;
using testing::height_field;
using testing::height_grid;
using testing::HeightDerivs;
using testing::random_field;

ScaleUmbilics detect(const Mesh& m, const curvature::CurvatureField& f, DetectOptions o = {}) {
  const Topology t = Topology::build(m);
  return detect_at_scale(m, t, f, o, summarize_topology(m, t).euler_characteristic);
}

// Largest distance from each analytic umbilic to the nearest detected one (inf when counts differ).
double max_error(const std::vector<Umbilic>& found, const std::vector<Vec3>& truth) {
  if (found.size() != truth.size()) return INFINITY;
  double worst = 0;
  for (const Vec3& p : truth) {
    double best = INFINITY;
    for (const Umbilic& u : found) best = std::min(best, (u.position - p).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

struct EllipsoidCase {
  Vec3 axes;
  int vertices;
  synthetic::Sampling sampling;
};

class ExactEllipsoid : public ::testing::TestWithParam<EllipsoidCase> {};

// Exact tensors on a triaxial ellipsoid: exactly the four analytic umbilics, all wedges with δ > 0, no
// cancellation needed, Poincaré–Hopf residual 0, sub-vertex position.
TEST_P(ExactEllipsoid, FindsExactlyTheFourWedges) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::ellipsoid;
  o.axes = GetParam().axes;
  o.vertices = GetParam().vertices;
  o.sampling = GetParam().sampling;
  const Mesh m = synthetic::make_surface(o);
  const ScaleUmbilics s = detect(m, exact_field(o, m));
  const std::vector<Vec3> truth = synthetic::ellipsoid_umbilics(o.axes);
  ASSERT_EQ(truth.size(), 4u);
  EXPECT_EQ(s.raw.size(), 4u);
  ASSERT_EQ(s.simplified.size(), 4u);
  EXPECT_EQ(s.wedges, 4);
  EXPECT_EQ(s.trisectors, 0);
  EXPECT_EQ(s.residual, 0.0);
  EXPECT_EQ(s.folded_vertices, 0);
  for (const Umbilic& u : s.simplified) {
    EXPECT_TRUE(u.wedge);
    EXPECT_GT(u.delta, 0);
    EXPECT_EQ(u.index(), 0.5);
    // At an umbilic κ equals both principal curvatures; on the ellipsoid κ = H there.
    EXPECT_NEAR(u.kappa, u.H, 1e-3 * std::abs(u.H));
    EXPECT_GT(u.barycentric.minCoeff(), 0.0);
    EXPECT_NEAR(u.barycentric.sum(), 1.0, 1e-12);
  }
  const double diag = bbox_diagonal(m);
  const double err = max_error(s.simplified, truth) / diag * 100;
  const double edge_pct = mean_edge_length(m) / diag * 100;
  std::printf("axes (%g,%g,%g) V=%zu %s: max position error %.4f %% of diagonal (mean edge %.3f %%)\n", o.axes.x(),
              o.axes.y(), o.axes.z(), m.nv(), synthetic::shape_name(o.shape), err, edge_pct);
  // Well below the 0.2 % target (0.05 % at 10k vertices) and a small fraction of the edge length: the zero is found inside the triangle.
  EXPECT_LT(err, 0.05 * edge_pct);
  // The triangle's own zero of eq. 8.6, without the least-squares refinement, is already sub-vertex.
  DetectOptions plain;
  plain.refine_edges = plain.refine_ball = 0;
  const ScaleUmbilics p = detect(m, exact_field(o, m), plain);
  ASSERT_EQ(p.simplified.size(), 4u);
  const double err_plain = max_error(p.simplified, truth) / diag * 100;
  std::printf("  without refinement: %.4f %%\n", err_plain);
  EXPECT_LT(err_plain, 0.05 * edge_pct);
}

INSTANTIATE_TEST_SUITE_P(
    AxesSizesSampling, ExactEllipsoid,
    ::testing::Values(EllipsoidCase{{3, 2, 1}, 2500, synthetic::Sampling::regular},
                      EllipsoidCase{{3, 2, 1}, 10000, synthetic::Sampling::regular},
                      EllipsoidCase{{3, 2, 1}, 10000, synthetic::Sampling::jittered},
                      EllipsoidCase{{1.6, 1.2, 1}, 2500, synthetic::Sampling::jittered},
                      EllipsoidCase{{1.6, 1.2, 1}, 10000, synthetic::Sampling::regular},
                      EllipsoidCase{{1.6, 1.2, 1}, 10000, synthetic::Sampling::jittered}));

// A torus of revolution has no umbilic (1/r ≠ cos v/(R + r cos v) everywhere) and χ = 0.
TEST(ExactTorus, HasNoUmbilic) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::torus;
  o.vertices = 6000;
  for (auto sampling : {synthetic::Sampling::regular, synthetic::Sampling::jittered}) {
    o.sampling = sampling;
    const Mesh m = synthetic::make_surface(o);
    const ScaleUmbilics s = detect(m, exact_field(o, m));
    EXPECT_EQ(s.euler_characteristic, 0);
    EXPECT_TRUE(s.raw.empty()) << s.raw.size() << " raw umbilics";
    EXPECT_EQ(s.residual, 0.0);
  }
}

// Poincaré–Hopf (eq. 8.15) holds for ANY field on a closed mesh, before and after cancellation: the edge
// turnings cancel pairwise and the holonomies sum to 2πχ. Random fields give hundreds of umbilics of both types.
TEST(PoincareHopf, HoldsForRandomFieldsOnClosedMeshes) {
  for (auto shape : {synthetic::Shape::ellipsoid, synthetic::Shape::torus, synthetic::Shape::blob}) {
    synthetic::SurfaceOptions o;
    o.shape = shape;
    o.vertices = 3000;
    o.sampling = synthetic::Sampling::jittered;
    const Mesh m = synthetic::make_surface(o);
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      DetectOptions plain;
      plain.simplify = false;
      const ScaleUmbilics raw = detect(m, random_field(m, seed), plain);
      const ScaleUmbilics s = detect(m, random_field(m, seed));
      const long chi = synthetic::euler_characteristic(shape);
      EXPECT_EQ(s.euler_characteristic, chi);
      EXPECT_EQ(s.folded_vertices, 0);
      EXPECT_GT(raw.raw.size(), 100u);
      EXPECT_EQ(raw.residual, 0.0) << synthetic::shape_name(shape) << " seed " << seed;
      EXPECT_EQ(s.residual, 0.0) << synthetic::shape_name(shape) << " seed " << seed;
      EXPECT_LT(s.simplified.size(), raw.raw.size());
      EXPECT_EQ(s.wedges - s.trisectors, 2 * chi);
    }
  }
}

// A real mesh whose area-weighted normals fold some one-rings over (max-planck-decimated: 68 vertices):
// those vertices switch to intrinsic angles and Poincaré–Hopf still holds exactly for a random field.
TEST(PoincareHopf, HoldsOnRealMeshWithFoldedOneRings) {
  const std::string path = std::string(UMBI_TEST_SHARED_DATA) + "/max-planck-decimated.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared mesh collection not found: " << path;
  const Mesh m = load_mesh(path).mesh;
  for (std::uint64_t seed : {1u, 2u}) {
    const ScaleUmbilics s = detect(m, random_field(m, seed));
    EXPECT_EQ(s.euler_characteristic, 2);
    EXPECT_GT(s.folded_vertices, 0);
    EXPECT_EQ(s.unresolved_folds, 0);
    EXPECT_GT(s.raw.size(), 1000u);
    EXPECT_EQ(s.residual, 0.0);
  }
}

// z = x³ − 3xy² (monkey saddle): at the origin (T11 − T22)/2 ≈ 6x, T12 ≈ −6y, so δ = −36 < 0: a trisector
// with three separatrices at 0 and ±60° (the three valleys' bisectors, by the surface's 3-fold symmetry).
TEST(HeightField, MonkeySaddleIsATrisector) {
  const Mesh m = height_grid(41, 0.5, 0.0123, -0.0077, [](double x, double y) { return x * x * x - 3 * x * y * y; });
  const curvature::CurvatureField f = height_field(m, [](double x, double y) {
    return HeightDerivs{3 * x * x - 3 * y * y, -6 * x * y, 6 * x, -6 * y, -6 * x};
  });
  const ScaleUmbilics s = detect(m, f);
  ASSERT_EQ(s.raw.size(), 1u);
  const Umbilic& u = s.raw[0];
  EXPECT_FALSE(u.wedge);
  EXPECT_EQ(u.index(), -0.5);
  EXPECT_STREQ(u.type_name(), "trisector");
  EXPECT_LT(u.delta, 0);
  EXPECT_NEAR(u.delta, -36, 0.5);
  EXPECT_LT(u.position.head<2>().norm(), 1e-3);  // grid spacing is 0.025
  EXPECT_NEAR(u.kappa, 0, 1e-3);
  ASSERT_EQ(u.separatrix_angles.size(), 3u);
  // Separatrices in world angles, modulo π: {0, π/3, 2π/3}.
  const Vec3 ab = m.V[m.F[u.triangle][1]] - m.V[m.F[u.triangle][0]];
  const double frame = std::atan2(ab.y(), ab.x());
  std::vector<double> world;
  for (double th : u.separatrix_angles) world.push_back(std::fmod(th + frame + 4 * M_PI, M_PI));
  std::sort(world.begin(), world.end());
  for (int k = 0; k < 3; ++k) {
    const double want = k * M_PI / 3;
    double d = std::abs(world[k] - want);
    d = std::min(d, M_PI - d);
    if (k == 0) d = std::min(d, std::abs(world[2] - M_PI));
    EXPECT_LT(d, 0.02) << "separatrix " << k;
  }
}

// z = x³ + xy²: (T11 − T22)/2 ≈ 2x, T12 ≈ 2y, δ = 4 > 0: a wedge; eq. 8.12 reads 2u³ + 2u = 0, one real root
// (θ = 0: the x-axis, the surface's mirror line).
TEST(HeightField, CubicWedge) {
  const Mesh m = height_grid(41, 0.5, -0.0111, 0.0093, [](double x, double y) { return x * x * x + x * y * y; });
  const curvature::CurvatureField f = height_field(m, [](double x, double y) {
    return HeightDerivs{3 * x * x + y * y, 2 * x * y, 6 * x, 2 * y, 2 * x};
  });
  const ScaleUmbilics s = detect(m, f);
  ASSERT_EQ(s.raw.size(), 1u);
  const Umbilic& u = s.raw[0];
  EXPECT_TRUE(u.wedge);
  EXPECT_EQ(u.index(), 0.5);
  EXPECT_NEAR(u.delta, 4, 0.1);
  EXPECT_LT(u.position.head<2>().norm(), 1e-3);
  ASSERT_EQ(u.separatrix_angles.size(), 1u);
  const Vec3 ab = m.V[m.F[u.triangle][1]] - m.V[m.F[u.triangle][0]];
  const double world = std::remainder(u.separatrix_angles[0] + std::atan2(ab.y(), ab.x()), M_PI);
  EXPECT_LT(std::abs(world), 0.02);
}

// eq. 8.12 against a brute-force search of the radial directions: with (T11 − T22)/2 = a·x + b·y and
// T12 = c·x + d·y, the deviator's angle φ(θ) along the ray θ, an eigenvector is radial where φ ≡ 2θ (mod π),
// i.e. where sin(φ(θ) − 2θ) changes sign.
TEST(Separatrices, CubicRootsMatchAngularSampling) {
  Rng rng(42);
  int cases = 0, three = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double a = rng.uniform(-1, 1), b = rng.uniform(-1, 1), c = rng.uniform(-1, 1);
    const double d = trial % 10 == 0 ? 0.0 : rng.uniform(-1, 1);  // d = 0: a root at θ = −π/2 (u = ∞)
    const std::vector<double> roots = separatrix_angles(a, b, c, d);
    auto h = [&](double th) {
      const double phi = std::atan2(c * std::cos(th) + d * std::sin(th), a * std::cos(th) + b * std::sin(th));
      return std::sin(phi - 2 * th);
    };
    constexpr int N = 20000;
    std::vector<double> brute;
    const double t0 = -M_PI / 2 - 1e-4;  // start just before −π/2 so a root there is bracketed
    for (int i = 0; i < N; ++i) {
      const double x0 = t0 + M_PI * i / N, x1 = t0 + M_PI * (i + 1) / N;
      if ((h(x0) < 0) != (h(x1) < 0)) brute.push_back(0.5 * (x0 + x1));
    }
    for (double& x : brute)
      if (x < -M_PI / 2) x += M_PI;
    std::sort(brute.begin(), brute.end());
    // Near-double roots are ill-posed for both; skip cases where sampled roots almost touch.
    bool close = false;
    for (std::size_t i = 0; i + 1 < brute.size(); ++i) close |= brute[i + 1] - brute[i] < 1e-2;
    if (close) continue;
    ++cases;
    three += brute.size() == 3;
    ASSERT_EQ(roots.size(), brute.size()) << "a=" << a << " b=" << b << " c=" << c << " d=" << d;
    for (std::size_t i = 0; i < roots.size(); ++i) {  // as sets of lines, i.e. modulo π
      double diff = INFINITY;
      for (double x : brute) {
        const double dd = std::abs(std::remainder(roots[i] - x, M_PI));
        diff = std::min(diff, dd);
      }
      EXPECT_LT(diff, 2e-3) << "a=" << a << " b=" << b << " c=" << c << " d=" << d << " root " << roots[i];
    }
  }
  EXPECT_GT(cases, 350);
  EXPECT_GT(three, 20);  // both the 1-root and 3-root regimes are exercised
}

// The two zeros of D(ζ) = (ζ − p1)·conj(ζ − p2) are a wedge at p1 and a trisector at p2 (index sum 0).
// In neighbouring triangles they cancel (§8.2.3); far apart both stay.
TEST(Simplification, CancelsAdjacentWedgeTrisectorPairOnly) {
  const Mesh m = height_grid(41, 1.0, 0, 0, [](double, double) { return 0.0; });  // spacing 0.05
  for (double sep : {0.06, 0.8}) {
    const std::complex<double> p1(0.013, 0.021), p2 = p1 + std::complex<double>(sep, 0.004);
    const curvature::CurvatureField f =
        deviator_field(m, 0.5, [&](std::complex<double> z) { return 0.3 * (z - p1) * std::conj(z - p2); });
    const ScaleUmbilics s = detect(m, f);
    ASSERT_EQ(s.raw.size(), 2u) << "sep " << sep;
    int w = 0;
    for (const Umbilic& u : s.raw) {
      const std::complex<double> at = u.wedge ? p1 : p2;
      // Linear interpolation of a quadratic field: within a grid step for the close pair, finer apart.
      EXPECT_LT(std::abs(std::complex<double>(u.position.x(), u.position.y()) - at), sep < 0.1 ? 0.05 : 0.01);
      w += u.wedge;
    }
    EXPECT_EQ(w, 1);
    if (sep < 0.1)
      EXPECT_TRUE(s.simplified.empty());
    else
      EXPECT_EQ(s.simplified.size(), 2u);
    EXPECT_EQ(s.wedges - s.trisectors, 0);  // cancellation keeps w − t
  }
}

// Hand-made selection inputs: a fake mesh of which only the bounding box (diagonal 10) matters to
// select_robust, and an umbilic of given position, type and mean curvature on its one face.
Mesh selection_box() {
  Mesh m;
  m.V = {Vec3(0, 0, 0), Vec3(10, 0, 0)};
  m.F = {{0, 1, 1}};
  return m;
}
Umbilic umb(Vec3 p, bool wedge, double H) {
  Umbilic u;
  u.position = p;
  u.wedge = wedge;
  u.H = H;
  u.triangle = 0;
  return u;
}

// Selection on hand-made scale lists: a point seen at every scale beats one seen at two; NMS keeps the
// larger |H| of two nearby robust points; types must agree to count.
TEST(Selection, ScoresAndNonMaximumSuppression) {
  const Mesh m = selection_box();
  std::vector<ScaleUmbilics> scales(15);
  for (int s = 0; s < 15; ++s) {
    scales[s].radius_percent = s;
    const double jitter = 0.01 * (s % 3);
    scales[s].simplified.push_back(umb(Vec3(1 + jitter, 0, 0), true, 2.0));        // robust, strong
    scales[s].simplified.push_back(umb(Vec3(1.3, 0, jitter), true, 1.0));          // robust, 3 % away, weaker
    scales[s].simplified.push_back(umb(Vec3(5, 5, 0), s % 2 == 0, 0.5));           // type flips: score 8
    if (s < 2) scales[s].simplified.push_back(umb(Vec3(8, 0, 0), false, 9.0));     // transient, strong
  }
  SelectOptions o;
  o.match_percent = 1.0;  // 0.1 units
  o.match_edges = 0;      // the fake mesh has no meaningful edge length
  o.nms_percent = 5.0;    // 0.5 units
  o.min_score = 4;
  o.score_slack = 3;  // keep scores >= 12
  o.refine_edges = 0;  // no mesh to fit
  o.candidate_min_edges = 0;
  o.candidate_min_percent = 0;
  o.candidate_max_percent = 100;
  o.vote_min_edges = o.vote_min_percent = 0;  // every scale votes
  o.rank_by_score = false;                    // the chapter's literal |H| order
  const std::vector<Umbilic> sel = select_robust(m, scales, o);
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_NEAR(sel[0].position.x(), 1.0, 0.03);
  EXPECT_EQ(sel[0].score, 15);
  EXPECT_DOUBLE_EQ(sel[0].H, 2.0);
  o.score_slack = 8;  // keep scores >= 7: the flipping point (score 8) joins
  o.nms_percent = 2.0;  // 0.2 units: the 1.3 point is no longer suppressed
  const std::vector<Umbilic> sel2 = select_robust(m, scales, o);
  ASSERT_EQ(sel2.size(), 3u);
  EXPECT_EQ(sel2[0].score, 15);
  EXPECT_NEAR(sel2[1].position.x(), 1.3, 1e-9);
  EXPECT_EQ(sel2[2].score, 8);
}

// Only scales of at least vote_min_percent vote; rank_by_score puts the more persistent point first in the
// NMS even against a larger |H|; max_selected caps the output in rank order.
TEST(Selection, VotingScalesRankAndCap) {
  const Mesh m = selection_box();
  std::vector<ScaleUmbilics> scales(15);
  for (int s = 0; s < 15; ++s) {
    scales[s].radius_percent = s;
    scales[s].simplified.push_back(umb(Vec3(1, 0, 0), true, 1.0));                     // P: every scale
    if (s <= 5) scales[s].simplified.push_back(umb(Vec3(1.3, 0, 0), true, 5.0));       // Q: small scales
    scales[s].simplified.push_back(umb(Vec3(8, 0, 0), false, 0.5));                    // R: every scale, far
  }
  SelectOptions o;
  o.match_percent = 1.0;  // 0.1 units: P and Q (0.3 apart) do not confirm each other
  o.match_edges = 0;
  o.nms_percent = 5.0;    // 0.5 units: P and Q compete, R is alone
  o.refine_edges = 0;
  o.candidate_min_edges = o.candidate_min_percent = 0;
  o.candidate_max_percent = 100;
  o.vote_min_edges = 0;
  o.min_score = 3;
  o.score_slack = 9;
  // Scales 5..14 vote: P and R score 10, Q 1 (scale 5 only) and is dropped.
  o.vote_min_percent = 5;
  o.rank_by_score = true;
  std::vector<Umbilic> sel = select_robust(m, scales, o);
  ASSERT_EQ(sel.size(), 2u);
  EXPECT_EQ(sel[0].position, Vec3(1, 0, 0));
  EXPECT_EQ(sel[0].score, 10);
  EXPECT_FALSE(sel[1].wedge);
  EXPECT_EQ(sel[1].score, 10);
  // Every scale votes: P 15, Q 6 >= 15 − 9, both candidates; by score P wins its neighbourhood...
  o.vote_min_percent = 0;
  sel = select_robust(m, scales, o);
  ASSERT_EQ(sel.size(), 2u);
  EXPECT_EQ(sel[0].position, Vec3(1, 0, 0));
  EXPECT_EQ(sel[0].score, 15);
  // ... by |H| alone Q does (and the order is by |H|: Q, R).
  o.rank_by_score = false;
  sel = select_robust(m, scales, o);
  ASSERT_EQ(sel.size(), 2u);
  EXPECT_EQ(sel[0].position, Vec3(1.3, 0, 0));
  EXPECT_EQ(sel[0].score, 6);
  EXPECT_EQ(sel[1].position, Vec3(8, 0, 0));
  // The cap keeps the first in rank order.
  o.max_selected = 1;
  sel = select_robust(m, scales, o);
  ASSERT_EQ(sel.size(), 1u);
  EXPECT_EQ(sel[0].position, Vec3(1.3, 0, 0));
}

// The detector's alternative seed sets: the selection itself first, then each selected point excluded (with
// its copies at the other scales: its neighbourhood's runner-up wins, or nobody), then each near miss (one
// vote short, away from every selected point) added; the cap counts alternatives.
TEST(Selection, HypothesesUndoOneDecisionEach) {
  const Mesh m = selection_box();
  std::vector<ScaleUmbilics> scales(15);
  for (int s = 0; s < 15; ++s) {
    scales[s].radius_percent = s;
    scales[s].simplified.push_back(umb(Vec3(1, 0, 0), true, 2.0));                     // A: score 15
    if (s >= 1) scales[s].simplified.push_back(umb(Vec3(1.3, 0, 0), true, 1.0));       // B: 14, A's runner-up
    scales[s].simplified.push_back(umb(Vec3(8, 0, 0), false, 0.5));                    // C: 15, alone
    if (s >= 3) scales[s].simplified.push_back(umb(Vec3(5, 5, 0), true, 0.7));         // D: 12, a near miss
    if (s >= 3) scales[s].simplified.push_back(umb(Vec3(1, 0.35, 0), false, 3.0));     // E: 12, next to A
  }
  SelectOptions o;
  o.match_percent = 1.0;  // 0.1 units
  o.match_edges = 0;
  o.nms_percent = 5.0;    // 0.5 units
  o.refine_edges = 0;
  o.candidate_min_edges = o.candidate_min_percent = 0;
  o.candidate_max_percent = 100;
  o.vote_min_edges = o.vote_min_percent = 0;
  o.min_score = 3;
  o.score_slack = 2;  // keep scores >= 13: A, B, C; D and E one short
  const auto positions = [](const std::vector<Umbilic>& u) {
    std::vector<Vec3> p;
    for (const auto& x : u) p.push_back(x.position);
    return p;
  };
  const auto sets = select_hypotheses(m, scales, o, 10);
  ASSERT_EQ(sets.size(), 4u);
  const auto base = select_robust(m, scales, o);
  ASSERT_EQ(sets[0].size(), base.size());
  for (std::size_t i = 0; i < base.size(); ++i) {
    EXPECT_EQ(sets[0][i].position, base[i].position);
    EXPECT_EQ(sets[0][i].score, base[i].score);
  }
  EXPECT_EQ(positions(sets[0]), (std::vector<Vec3>{Vec3(1, 0, 0), Vec3(8, 0, 0)}));
  EXPECT_EQ(positions(sets[1]), (std::vector<Vec3>{Vec3(8, 0, 0), Vec3(1.3, 0, 0)}));  // A out: B wins (rank order)
  EXPECT_EQ(positions(sets[2]), (std::vector<Vec3>{Vec3(1, 0, 0)}));                   // C out: nobody
  EXPECT_EQ(positions(sets[3]), (std::vector<Vec3>{Vec3(1, 0, 0), Vec3(8, 0, 0), Vec3(5, 5, 0)}));  // D in, not E
  EXPECT_EQ(sets[3][2].score, 12);
  EXPECT_EQ(select_hypotheses(m, scales, o, 1).size(), 2u);
  EXPECT_EQ(select_hypotheses(m, scales, o, 0).size(), 1u);
}

TEST(Repeatability, MapsThroughTransformAndRequiresSameType) {
  std::vector<Umbilic> a(3);
  a[0].position = Vec3(0, 0, 0);
  a[1].position = Vec3(1, 0, 0);
  a[2].position = Vec3(0, 1, 0);
  a[2].wedge = false;
  std::vector<Umbilic> b = a;
  auto shift = [](const Vec3& p) { return Vec3(p + Vec3(5, 0, 0)); };
  for (Umbilic& u : b) u.position = shift(u.position) + Vec3(0.01, 0, 0);
  EXPECT_DOUBLE_EQ(repeatability(a, b, 0.05, shift), 1.0);
  EXPECT_DOUBLE_EQ(repeatability(a, b, 0.05), 0.0);
  b[2].wedge = true;
  EXPECT_NEAR(repeatability(a, b, 0.05, shift), 2.0 / 3, 1e-12);
  b.pop_back();
  b.push_back(b[0]);  // a duplicate cannot be matched twice
  EXPECT_NEAR(repeatability(a, b, 0.05, shift), 2.0 / 3, 1e-12);
}

}  // namespace
}  // namespace umbi::umbilics

namespace umbi::umbilics {
namespace {

// The writers: CSV headers with the documented columns, one row per umbilic, types spelled out.
TEST(Writers, CsvColumnsAndRows) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::ellipsoid;
  o.vertices = 2500;
  const Mesh m = synthetic::make_surface(o);
  std::vector<ScaleUmbilics> scales{detect(m, exact_field(o, m)), detect(m, random_field(m, 5))};
  const std::string dir = ::testing::TempDir();
  write_umbilics_csv(dir + "/umb.csv", scales[0].simplified);
  write_umbilics_raw_csv(dir + "/umb_raw.csv", scales);
  write_umbilics_ply(dir + "/umb.ply", scales[1].simplified);
  auto lines = [](const std::string& p) {
    std::vector<std::string> out;
    std::FILE* f = std::fopen(p.c_str(), "r");
    char buf[4096];
    while (f && std::fgets(buf, sizeof buf, f)) out.emplace_back(buf);
    if (f) std::fclose(f);
    return out;
  };
  const auto a = lines(dir + "/umb.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a[0].rfind("x,y,z,triangle,type,index,score,H,kappa,", 0), 0u);
  EXPECT_NE(a[1].find(",wedge,0.5,"), std::string::npos);
  const auto b = lines(dir + "/umb_raw.csv");
  EXPECT_EQ(b.size(), 1 + scales[0].raw.size() + scales[1].raw.size());
  EXPECT_EQ(b[0].rfind("radius_percent,simplified,x,y,z,", 0), 0u);
  std::size_t trisector_rows = 0, kept = 0;
  for (std::size_t i = 1; i < b.size(); ++i) {
    trisector_rows += b[i].find(",trisector,-0.5,") != std::string::npos;
    kept += b[i].rfind("0,1,", 0) == 0;
  }
  EXPECT_EQ(trisector_rows, static_cast<std::size_t>(std::count_if(scales[1].raw.begin(), scales[1].raw.end(),
                                                                   [](const Umbilic& u) { return !u.wedge; })));
  EXPECT_EQ(kept, scales[0].simplified.size() + scales[1].simplified.size());
  EXPECT_GT(lines(dir + "/umb.ply").size(), 0u);
}

}  // namespace
}  // namespace umbi::umbilics
