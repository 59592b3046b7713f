// Attack tests: exact invariants (counts, Euler characteristic, grids, bijections, inverse transforms) and
// statistically sound bounds for the random ones, on the analytic surfaces of umbi::synthetic: geodesic sphere
// (closed, χ = 2), torus (χ = 0), open cylinder and flat patch (boundary), ellipsoid, regular and jittered.
#include "attacks/attacks.hpp"
#include "mesh/openmesh_bridge.hpp"
#include "mesh/topology.hpp"
#include "synthetic/synthetic.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace umbi::attacks {
namespace {

using synthetic::Sampling;
using synthetic::Shape;

Mesh surface(Shape shape, int vertices, Sampling sampling = Sampling::regular) {
  synthetic::SurfaceOptions o;
  o.shape = shape;
  o.vertices = vertices;
  o.sampling = sampling;
  return synthetic::make_surface(o);
}

// Frequency-n geodesic unit sphere, 10n² + 2 vertices: n = 16 gives 2562 vertices, 5120 faces.
Mesh icosphere(int n) { return surface(Shape::sphere, 10 * n * n + 2); }

const Mesh& sphere() {
  static const Mesh m = icosphere(16);
  return m;
}

// The sphere turned by a fixed generic rotation, so that no two face centroids share a coordinate (the
// icosphere's symmetry would otherwise make whole rings of faces tie along an axis).
const Mesh& generic_sphere() {
  static const Mesh m = [] {
    Similarity T;
    T.R = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(0.3, Vec3::UnitX())).toRotationMatrix();
    return apply_similarity(sphere(), T).mesh;
  }();
  return m;
}

// Mean |umbrella Laplacian| over the vertices: zero on a flat patch, small on a smooth fine sphere, large
// where noise makes the surface rough.
double roughness(const Mesh& m) {
  const Topology t = Topology::build(m);
  double s = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    Vec3 mean = Vec3::Zero();
    for (int k = t.vv_offset[v]; k < t.vv_offset[v + 1]; ++k) mean += m.V[t.vv[k]];
    mean /= t.valence(static_cast<int>(v));
    s += (mean - m.V[v]).norm();
  }
  return s / static_cast<double>(m.nv());
}

// Manifold (no edge with more than two faces, and OpenMesh accepts every face, so no pinched vertex either),
// one component, with the given Euler characteristic and number of boundary loops.
void expect_manifold(const Mesh& m, long chi, int boundary_loops) {
  const Topology t = Topology::build(m);
  EXPECT_EQ(t.nonmanifold_edges, 0u);
  const auto s = summarize_topology(m, t);
  EXPECT_EQ(s.euler_characteristic, chi);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.boundary_loops, boundary_loops);
  EXPECT_NO_THROW(to_openmesh(m));
}
void expect_closed_genus0_manifold(const Mesh& m) { expect_manifold(m, 2, 0); }

// Faces as a set, each rotated so its smallest index comes first (rotation keeps the orientation).
std::set<Face> canonical_faces(const std::vector<Face>& F) {
  std::set<Face> s;
  for (const auto& f : F) {
    const int k = static_cast<int>(std::min_element(f.begin(), f.end()) - f.begin());
    s.insert({f[k], f[(k + 1) % 3], f[(k + 2) % 3]});
  }
  return s;
}

TEST(TestMeshes, AsAssumedBelow) {
  expect_closed_genus0_manifold(sphere());
  EXPECT_EQ(sphere().nv(), 2562u);
  EXPECT_EQ(sphere().nf(), 5120u);
  EXPECT_GT(signed_volume(sphere()), 0.0);
  expect_manifold(surface(Shape::torus, 2000, Sampling::jittered), 0, 0);
  expect_manifold(surface(Shape::cylinder, 1000), 0, 2);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Noise, BoundedZeroMeanUniformAndSeeded) {
  const Mesh& m = sphere();
  for (const NoiseUnit unit : {NoiseUnit::diagonal, NoiseUnit::mean_edge}) {
    NoiseOptions o;
    o.strength = 0.5;
    o.relative_to = unit;
    const double a = 0.005 * (unit == NoiseUnit::diagonal ? bbox_diagonal(m) : mean_edge_length(m));
    const AttackResult r = noise(m, o, 42);
    ASSERT_EQ(r.mesh.nv(), m.nv());
    ASSERT_EQ(r.mesh.F, m.F);
    Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
    double max_abs = 0;
    for (std::size_t v = 0; v < m.nv(); ++v) {
      const Vec3 d = r.mesh.V[v] - m.V[v];
      max_abs = std::max(max_abs, d.cwiseAbs().maxCoeff());
      sum += d;
      sum2 += d.cwiseProduct(d);
    }
    const double n = static_cast<double>(m.nv());
    EXPECT_LE(max_abs, a * (1 + 1e-12));
    EXPECT_GT(max_abs, 0.99 * a);  // 7686 uniform draws: P(all below 0.99a) = 0.99^7686 ≈ 1e-34
    // Mean of n uniform [−a, a] draws has standard deviation a/√(3n); 5σ bound per axis (P ≈ 6e-7).
    const double sigma_mean = a / std::sqrt(3 * n);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(sum[k] / n), 5 * sigma_mean) << "axis " << k;
      // Second moment a²/3; its estimator has relative standard deviation √(4/(5n)) ≈ 1.8 %: 5σ = 9 %.
      EXPECT_NEAR(sum2[k] / n / (a * a / 3), 1.0, 5 * std::sqrt(0.8 / n)) << "axis " << k;
    }
  }
  NoiseOptions o;
  const auto a = noise(m, o, 7), b = noise(m, o, 7), c = noise(m, o, 8);
  EXPECT_EQ(fingerprint(a.mesh), fingerprint(b.mesh));
  EXPECT_EQ(a.mesh.V, b.mesh.V);
  EXPECT_NE(a.mesh.V, c.mesh.V);
  o.strength = 0;
  EXPECT_EQ(noise(m, o, 7).mesh.V, m.V);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Smoothing, ZeroLambdaAndZeroIterationsAreIdentity) {
  const Mesh noisy = noise(sphere(), NoiseOptions{0.5, NoiseUnit::diagonal}, 3).mesh;
  EXPECT_EQ(smoothing(noisy, SmoothingOptions{20, 0.0, 0.0}).mesh.V, noisy.V);
  EXPECT_EQ(smoothing(noisy, SmoothingOptions{0, 0.5, -0.53}).mesh.V, noisy.V);
}

TEST(Smoothing, LowersRoughnessOfNoisySphere) {
  const Mesh noisy = noise(sphere(), NoiseOptions{0.5, NoiseUnit::diagonal}, 3).mesh;
  const double r0 = roughness(noisy), r_clean = roughness(sphere());
  double prev = r0;
  for (int it : {1, 5, 20}) {
    const double r = roughness(smoothing(noisy, SmoothingOptions{it, 0.1, 0.0}).mesh);
    EXPECT_LT(r, prev) << it << " iterations";
    prev = r;
  }
  // 20 sweeps at λ = 0.1 remove most of the noise: roughness within a factor of 2 of the clean sphere's.
  EXPECT_LT(prev, 2 * r_clean) << "noisy " << r0 << " clean " << r_clean;
  const double r_taubin = roughness(smoothing(noisy, SmoothingOptions{20, 0.3, -0.33}).mesh);
  EXPECT_LT(r_taubin, 0.5 * r0);
}

TEST(Smoothing, LaplacianShrinksSphereTaubinMuchLess) {
  // The umbrella operator moves each vertex towards its neighbours' mean, inside a convex surface: the volume
  // drops. Taubin's μ step re-inflates, so its volume loss is far smaller at the same λ and iteration count.
  const double v0 = signed_volume(sphere());
  const double v_lap = signed_volume(smoothing(sphere(), SmoothingOptions{50, 0.5, 0.0}).mesh);
  const double v_tau = signed_volume(smoothing(sphere(), SmoothingOptions{50, 0.5, -0.53}).mesh);
  EXPECT_LT(v_lap, v0);
  EXPECT_LT(std::abs(v_tau - v0), 0.25 * (v0 - v_lap)) << v0 << " " << v_lap << " " << v_tau;
}

TEST(Smoothing, BoundaryVerticesStayFixed) {
  const Mesh g = surface(Shape::plane, 1600);  // 40×40 grid on [−1, 1]², z = 0
  ASSERT_EQ(g.nv(), 1600u);
  Mesh bumpy = g;
  for (auto& p : bumpy.V) p.z() = 0.05 * std::sin(9 * p.x()) * std::cos(7 * p.y());
  const Mesh s = smoothing(bumpy, SmoothingOptions{10, 0.5, 0.0}).mesh;
  int boundary = 0, moved = 0;
  for (std::size_t v = 0; v < g.nv(); ++v) {
    const bool on_rim = std::abs(g.V[v].x()) > 1 - 1e-12 || std::abs(g.V[v].y()) > 1 - 1e-12;
    if (on_rim) {
      ++boundary;
      EXPECT_EQ(s.V[v], bumpy.V[v]) << "boundary vertex " << v;
    } else if ((s.V[v] - bumpy.V[v]).norm() > 1e-6) {
      ++moved;
    }
  }
  EXPECT_EQ(boundary, 4 * 39);
  EXPECT_GT(moved, 38 * 38 / 2);
  // A flat patch stays in its plane: the umbrella step is a convex combination of coplanar points.
  const Mesh flat = smoothing(g, SmoothingOptions{10, 0.5, -0.53}).mesh;
  for (std::size_t v = 0; v < g.nv(); ++v) EXPECT_EQ(flat.V[v].z(), 0.0);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Decimation, HitsTargetAndStaysClosedManifold) {
  const Mesh& m = sphere();
  for (double pct : {15.0, 50.0, 90.0}) {
    const AttackResult r = decimation(m, DecimationOptions{pct});
    const double target = std::round(m.nv() * (1 - pct / 100));
    EXPECT_LE(std::abs(static_cast<double>(r.mesh.nv()) - target), 0.01 * m.nv()) << pct << "%: " << r.mesh.nv();
    expect_closed_genus0_manifold(r.mesh);
    // Survivors keep their positions (half-edge collapses) and the map is consistent with the output.
    ASSERT_EQ(r.vertex_map.size(), m.nv());
    std::size_t kept = 0;
    for (std::size_t v = 0; v < m.nv(); ++v)
      if (r.vertex_map[v] >= 0) {
        ++kept;
        EXPECT_EQ(r.mesh.V[r.vertex_map[v]], m.V[v]);
      }
    EXPECT_EQ(kept, r.mesh.nv());
    // No fold-over: on a sphere every face keeps facing outward.
    std::size_t inward = 0;
    for (std::size_t f = 0; f < r.mesh.nf(); ++f) {
      const auto& t = r.mesh.F[f];
      if (face_normal_area(r.mesh, f).dot(r.mesh.V[t[0]] + r.mesh.V[t[1]] + r.mesh.V[t[2]]) <= 0) ++inward;
    }
    EXPECT_EQ(inward, 0u) << pct << "%";
  }
}

TEST(Decimation, KeepsTorusAndOpenCylinderTopologyWithoutFoldOvers) {
  // χ and the boundary are invariants of manifold-preserving collapses, for genus 1 and with a boundary.
  synthetic::SurfaceOptions to;
  to.shape = Shape::torus;
  to.vertices = 3000;
  to.sampling = Sampling::jittered;
  const Mesh torus = synthetic::make_surface(to);
  const Mesh tube = surface(Shape::cylinder, 3000);
  for (double pct : {50.0, 90.0}) {
    const Mesh a = decimation(torus, DecimationOptions{pct}).mesh;
    EXPECT_LE(std::abs(a.nv() - std::round(torus.nv() * (1 - pct / 100))), 0.01 * torus.nv()) << a.nv();
    expect_manifold(a, 0, 0);
    // Fold-overs: a face whose normal opposes the exact torus normal at its centroid. (Without the
    // normal-flipping guard this jittered torus gets 1–2 such faces; with it, none.)
    int inward = 0;
    for (std::size_t f = 0; f < a.nf(); ++f) {
      const Vec3 c = (a.V[a.F[f][0]] + a.V[a.F[f][1]] + a.V[a.F[f][2]]) / 3;
      inward += face_normal_area(a, f).dot(synthetic::exact_curvature(to, c).normal) <= 0;
    }
    EXPECT_EQ(inward, 0) << pct << "%";
    const Mesh b = decimation(tube, DecimationOptions{pct}).mesh;
    EXPECT_LE(std::abs(b.nv() - std::round(tube.nv() * (1 - pct / 100))), 0.01 * tube.nv()) << b.nv();
    expect_manifold(b, 0, 2);
  }
}

TEST(Decimation, FallbackPassAndImpossibleTargets) {
  // An aspect-ratio limit this strict stalls the first pass early; the second pass (without it) must still
  // reach the target and keep the mesh closed and manifold.
  const AttackResult r = decimation(sphere(), DecimationOptions{60.0, 60.0, 1.3});
  EXPECT_LE(std::abs(r.mesh.nv() - std::round(0.4 * sphere().nv())), 0.01 * sphere().nv()) << r.mesh.nv();
  expect_closed_genus0_manifold(r.mesh);
  // A tetrahedron cannot lose a vertex and stay a closed manifold: OpenMesh refuses every collapse.
  Mesh tet;
  tet.V = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  tet.F = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  ASSERT_GT(signed_volume(tet), 0);
  EXPECT_THROW(decimation(tet, DecimationOptions{50.0}), std::runtime_error);
  EXPECT_EQ(decimation(tet, DecimationOptions{10.0}).mesh.nv(), 4u);  // rounds to zero removals
}

TEST(Decimation, Deterministic) {
  const auto a = decimation(sphere(), DecimationOptions{30.0});
  const auto b = decimation(sphere(), DecimationOptions{30.0});
  EXPECT_EQ(fingerprint(a.mesh), fingerprint(b.mesh));
  EXPECT_EQ(a.vertex_map, b.vertex_map);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Subdivision, CountsFollowVPlusEAndFourF) {
  // Two steps on the frequency-4 sphere (162 V, 480 E, 320 F): V = 162 → 642 → 2562 and F = 320 → 1280 →
  // 5120, the counts of the frequency-16 sphere.
  for (const auto scheme : {SubdivisionScheme::loop, SubdivisionScheme::midpoint}) {
    const AttackResult r = subdivision(icosphere(4), SubdivisionOptions{scheme, 2});
    EXPECT_EQ(r.mesh.nv(), 2562u) << (scheme == SubdivisionScheme::loop ? "loop" : "midpoint");
    EXPECT_EQ(r.mesh.nf(), 5120u);
    expect_closed_genus0_manifold(r.mesh);
    EXPECT_GT(signed_volume(r.mesh), 0.0);  // orientation kept
  }
  // Direct check of V' = V + E, F' = 4F on one step, both schemes, on a non-regular (decimated) input.
  const Mesh irregular = decimation(sphere(), DecimationOptions{40.0}).mesh;
  const std::size_t e = Topology::build(irregular).num_edges();
  for (const auto scheme : {SubdivisionScheme::loop, SubdivisionScheme::midpoint}) {
    const Mesh r = subdivision(irregular, SubdivisionOptions{scheme, 1}).mesh;
    EXPECT_EQ(r.nv(), irregular.nv() + e);
    EXPECT_EQ(r.nf(), 4 * irregular.nf());
    expect_closed_genus0_manifold(r);
  }
  // Genus 1 and an open tube: the same counts, χ and boundary kept.
  const Mesh torus = surface(Shape::torus, 800, Sampling::jittered);
  const Mesh tube = surface(Shape::cylinder, 800);
  for (const auto scheme : {SubdivisionScheme::loop, SubdivisionScheme::midpoint}) {
    for (const Mesh* in : {&torus, &tube}) {
      const std::size_t ne = Topology::build(*in).num_edges();
      const Mesh r = subdivision(*in, SubdivisionOptions{scheme, 1}).mesh;
      EXPECT_EQ(r.nv(), in->nv() + ne);
      EXPECT_EQ(r.nf(), 4 * in->nf());
      expect_manifold(r, 0, in == &tube ? 2 : 0);
    }
  }
}

TEST(Subdivision, MidpointKeepsOriginalsLoopMovesThem) {
  const Mesh& m = sphere();
  const AttackResult mid = subdivision(m, SubdivisionOptions{SubdivisionScheme::midpoint, 1});
  const AttackResult loop = subdivision(m, SubdivisionOptions{SubdivisionScheme::loop, 1});
  double loop_moved = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    EXPECT_EQ(mid.mesh.V[mid.vertex_map[v]], m.V[v]);
    loop_moved = std::max(loop_moved, (loop.mesh.V[loop.vertex_map[v]] - m.V[v]).norm());
  }
  EXPECT_GT(loop_moved, 1e-5);
  // New midpoint vertices are edge midpoints: exactly on a chord, strictly inside the unit sphere.
  const Topology t = Topology::build(m);
  for (std::size_t e = 0; e < t.num_edges(); ++e)
    EXPECT_EQ(mid.mesh.V[m.nv() + e], 0.5 * (m.V[t.edges[e][0]] + m.V[t.edges[e][1]]));
  // Loop points are convex combinations of the control points: all inside the unit ball.
  for (const auto& p : loop.mesh.V) EXPECT_LE(p.norm(), 1.0 + 1e-12);
  // Midpoint leaves the surface unchanged: same area, same volume (up to rounding).
  EXPECT_NEAR(surface_area(mid.mesh), surface_area(m), 1e-9);
  EXPECT_NEAR(signed_volume(mid.mesh), signed_volume(m), 1e-9);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Rst, InverseRecoversOriginalAndDrawsAreInRange) {
  const Mesh& m = sphere();
  const double diag = bbox_diagonal(m);
  // Haar measure on SO(3): E[tr R] = 0, E[(tr R)²] = 1 (variances 1 and 2), and R·e_z uniform on S², so
  // E[z] = 0, E[z²] = 1/3 (variances 1/3 and 4/45). 5σ bounds on the means of 2000 draws.
  const int draws = 2000;
  double tr = 0, tr2 = 0, z = 0, z2 = 0;
  for (std::uint64_t seed = 0; seed < static_cast<std::uint64_t>(draws); ++seed) {
    const Similarity T = random_similarity(RstOptions{}, diag, seed);
    EXPECT_LT((T.R.transpose() * T.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(T.R.determinant(), 1.0, 1e-12);
    EXPECT_GE(T.s, 0.5);
    EXPECT_LE(T.s, 2.0);
    EXPECT_LE(T.t.cwiseAbs().maxCoeff(), diag);
    tr += T.R.trace();
    tr2 += T.R.trace() * T.R.trace();
    z += T.R(2, 2);
    z2 += T.R(2, 2) * T.R(2, 2);
  }
  const double n = draws;
  EXPECT_NEAR(tr / n, 0.0, 5 * std::sqrt(1 / n));
  EXPECT_NEAR(tr2 / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(z / n, 0.0, 5 * std::sqrt(1 / (3 * n)));
  EXPECT_NEAR(z2 / n, 1.0 / 3, 5 * std::sqrt(4 / (45 * n)));

  for (std::uint64_t seed : {1u, 2u, 99u}) {
    const AttackResult r = rst(m, RstOptions{}, seed);
    ASSERT_TRUE(r.transform.has_value());
    EXPECT_EQ(r.mesh.F, m.F);
    double err = 0;
    for (std::size_t v = 0; v < m.nv(); ++v) err = std::max(err, (r.transform->inverse(r.mesh.V[v]) - m.V[v]).norm());
    EXPECT_LE(err, 1e-9 * diag);
    // Lengths scale by exactly s; the 4×4 form agrees with apply().
    EXPECT_NEAR(mean_edge_length(r.mesh) / mean_edge_length(m), r.transform->s, 1e-12);
    const Eigen::Vector4d h = r.transform->matrix() * m.V[5].homogeneous();
    EXPECT_LT((h.head<3>() - r.mesh.V[5]).norm(), 1e-12 * diag);
  }
  EXPECT_NE(rst(m, RstOptions{}, 1).mesh.V, rst(m, RstOptions{}, 2).mesh.V);
  EXPECT_EQ(rst(m, RstOptions{}, 1).mesh.V, rst(m, RstOptions{}, 1).mesh.V);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Quantization, CoordinatesOnTheGrid) {
  const Mesh m = noise(sphere(), NoiseOptions{1.0, NoiseUnit::diagonal}, 5).mesh;
  const BBox box = bounding_box(m);
  for (int bits : {3, 8, 20}) {
    const Mesh q = quantization(m, QuantizationOptions{bits}).mesh;
    const double levels = std::ldexp(1.0, bits) - 1;
    double max_dev = 0;
    for (int k = 0; k < 3; ++k) {
      const double step = (box.hi[k] - box.lo[k]) / levels;
      std::set<double> distinct;
      for (std::size_t v = 0; v < m.nv(); ++v) {
        const double u = (q.V[v][k] - box.lo[k]) / step;
        EXPECT_NEAR(u, std::round(u), 1e-6) << bits << " bits";
        EXPECT_GE(std::round(u), 0);
        EXPECT_LE(std::round(u), levels);
        EXPECT_LE(std::abs(q.V[v][k] - m.V[v][k]), 0.5 * step * (1 + 1e-9));
        max_dev = std::max(max_dev, std::abs(q.V[v][k] - m.V[v][k]));
        distinct.insert(q.V[v][k]);
      }
      EXPECT_LE(distinct.size(), static_cast<std::size_t>(levels + 1));
    }
    if (bits == 20) {
      EXPECT_LT(max_dev, 1e-6 * bbox_diagonal(m));  // many bits: hardly any change
    }
    if (bits == 3) {
      EXPECT_EQ(q.F, m.F);  // connectivity untouched even when the grid is coarse
    }
  }
  // Quantising twice changes nothing more (the grid points are fixed points, bbox extremes included).
  const Mesh q1 = quantization(m, QuantizationOptions{6}).mesh;
  const Mesh q2 = quantization(q1, QuantizationOptions{6}).mesh;
  for (std::size_t v = 0; v < m.nv(); ++v) EXPECT_LT((q2.V[v] - q1.V[v]).norm(), 1e-12);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Cropping, RemovesRequestedAreaFractionWithAPlane) {
  const Mesh& m = generic_sphere();
  const double total = surface_area(m);
  for (const CropAxis axis : {CropAxis::x, CropAxis::y, CropAxis::z}) {
    for (const CropSide side : {CropSide::high, CropSide::low}) {
      for (double pct : {5.0, 20.0, 50.0}) {
        const AttackResult r = cropping(m, CroppingOptions{pct, axis, side}, 0);
        const double removed = 1 - surface_area(r.mesh) / total;
        EXPECT_NEAR(removed, pct / 100, 0.02 * pct / 100) << "axis " << int(axis) << " side " << int(side);
        // A plane separates removed from kept faces: every kept centroid lies on the kept side of every
        // removed one. Recover the removed faces through vertex_map.
        const int k = static_cast<int>(axis);
        const double sign = side == CropSide::high ? 1 : -1;
        std::set<Face> kept = canonical_faces(r.mesh.F);
        double max_kept = -1e9, min_removed = 1e9;
        for (const auto& f : m.F) {
          const Face g{r.vertex_map[f[0]], r.vertex_map[f[1]], r.vertex_map[f[2]]};
          const double c = sign * (m.V[f[0]][k] + m.V[f[1]][k] + m.V[f[2]][k]) / 3;
          const bool is_kept = g[0] >= 0 && g[1] >= 0 && g[2] >= 0 && kept.count(*canonical_faces({g}).begin());
          (is_kept ? max_kept : min_removed) = is_kept ? std::max(max_kept, c) : std::min(min_removed, c);
        }
        EXPECT_LT(max_kept, min_removed);
        // No unreferenced vertex left, one boundary loop for a cap cut off a sphere.
        std::vector<char> used(r.mesh.nv(), 0);
        for (const auto& f : r.mesh.F)
          for (int v : f) used[v] = 1;
        EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
        const auto s = summarize_topology(r.mesh, Topology::build(r.mesh));
        EXPECT_EQ(s.boundary_loops, 1);
        EXPECT_EQ(s.euler_characteristic, 1);
      }
    }
  }
  // An irregular, non-spherical surface: the fraction holds as well.
  const Mesh ell = surface(Shape::ellipsoid, 4000, Sampling::jittered);
  for (const CropAxis axis : {CropAxis::x, CropAxis::y, CropAxis::z})
    for (double pct : {5.0, 20.0, 50.0}) {
      const AttackResult r = cropping(ell, CroppingOptions{pct, axis, CropSide::low}, 0);
      EXPECT_NEAR(1 - surface_area(r.mesh) / surface_area(ell), pct / 100, 0.02 * pct / 100) << int(axis);
    }
  // Random axis and side: drawn from the seed, reproducible, still the requested fraction.
  std::set<std::uint64_t> outcomes;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const AttackResult r = cropping(m, CroppingOptions{20.0}, seed);
    EXPECT_NEAR(1 - surface_area(r.mesh) / total, 0.2, 0.004);
    EXPECT_EQ(fingerprint(r.mesh), fingerprint(cropping(m, CroppingOptions{20.0}, seed).mesh));
    outcomes.insert(fingerprint(r.mesh));
  }
  EXPECT_GE(outcomes.size(), 3u);  // 6 possible (axis, side) pairs; 12 seeds all landing on ≤ 2 is ~1e-5
  EXPECT_EQ(cropping(m, CroppingOptions{0.0, CropAxis::z, CropSide::high}, 0).mesh.nf(), m.nf());
}

// ---------------------------------------------------------------------------------------------------------
TEST(Reorder, SameGeometryDifferentOrder) {
  const Mesh& m = sphere();
  const AttackResult r = reorder(m, 11);
  ASSERT_EQ(r.mesh.nv(), m.nv());
  ASSERT_EQ(r.mesh.nf(), m.nf());
  // vertex_map is a permutation and carries the positions.
  std::vector<int> seen(m.nv(), 0);
  int fixed_points = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    ASSERT_GE(r.vertex_map[v], 0);
    ++seen[r.vertex_map[v]];
    EXPECT_EQ(r.mesh.V[r.vertex_map[v]], m.V[v]);
    fixed_points += r.vertex_map[v] == static_cast<int>(v);
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(m.nv()));
  EXPECT_LT(fixed_points, 10);  // a uniform permutation has 1 fixed point on average
  // Faces mapped back are the same oriented set.
  std::vector<int> inverse(m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) inverse[r.vertex_map[v]] = static_cast<int>(v);
  std::vector<Face> back;
  for (const auto& f : r.mesh.F) back.push_back({inverse[f[0]], inverse[f[1]], inverse[f[2]]});
  EXPECT_EQ(canonical_faces(back), canonical_faces(m.F));
  EXPECT_NE(back, m.F);  // the face order (or corner rotation) did change
  int rotated = 0;
  for (std::size_t f = 0; f < m.nf(); ++f) rotated += back[f] != m.F[f];
  EXPECT_GT(rotated, static_cast<int>(m.nf()) / 2);
  EXPECT_NEAR(signed_volume(r.mesh), signed_volume(m), 1e-12);
  EXPECT_NE(reorder(m, 12).vertex_map, r.vertex_map);
  EXPECT_EQ(reorder(m, 11).vertex_map, r.vertex_map);
}

// ---------------------------------------------------------------------------------------------------------
TEST(Dispatch, ValidationRejectsImpossibleValues) {
  auto opts = [](std::string type, double strength) {
    AttackOptions o;
    o.type = std::move(type);
    o.strength = strength;
    return o;
  };
  auto rejects = [](const AttackOptions& o) {
    EXPECT_THROW(validate_attack_options(o), std::invalid_argument) << o.type << " " << o.strength;
  };
  rejects(opts("blur", 1));
  rejects(opts("noise", -0.1));
  rejects(opts("noise", std::nan("")));
  rejects(opts("decimation", 100));
  rejects(opts("decimation", 150));
  rejects(opts("cropping", 100));
  rejects(opts("quantization", 0));
  rejects(opts("quantization", 31));
  rejects(opts("quantization", 8.5));
  rejects(opts("smoothing", 2.5));
  rejects(opts("smoothing", -1));
  rejects(opts("subdivision", 1.5));
  rejects(opts("subdivision", 7));
  AttackOptions o = opts("subdivision", 1);
  o.scheme = "butterfly";
  rejects(o);
  o = opts("noise", 0.1);
  o.relative_to = "radius";
  rejects(o);
  o = opts("cropping", 10);
  o.axis = "w";
  rejects(o);
  o = opts("smoothing", 10);
  o.lambda = 1.5;
  rejects(o);
  o.lambda = 0.1;
  o.taubin_mu = 0.5;
  rejects(o);
  o = opts("rst", 0);
  o.scale_min = 0;
  rejects(o);
  o.scale_min = 3;  // above scale_max
  rejects(o);

  // The same values inside their ranges pass, and strength is ignored where it means nothing.
  for (const auto& good : {opts("noise", 0.25), opts("decimation", 99.9), opts("cropping", 0), opts("quantization", 1),
                           opts("quantization", 30), opts("smoothing", 130), opts("subdivision", 0), opts("rst", -5),
                           opts("reorder", std::nan("")), opts("none", -1)})
    EXPECT_NO_THROW(validate_attack_options(good)) << good.type << " " << good.strength;
}

TEST(Dispatch, EveryTypeRunsDeterministically) {
  const Mesh m = icosphere(8);  // 642 vertices
  const std::vector<std::pair<std::string, double>> cells = {
      {"none", 0}, {"noise", 0.25}, {"smoothing", 5}, {"decimation", 20}, {"subdivision", 1},
      {"rst", 0},  {"cropping", 10}, {"quantization", 8}, {"reorder", 0}};
  ASSERT_EQ(cells.size(), attack_types().size());
  for (const auto& [type, strength] : cells) {
    AttackOptions o;
    o.type = type;
    o.strength = strength;
    const AttackResult a = apply_attack(m, o, 1234), b = apply_attack(m, o, 1234);
    EXPECT_EQ(fingerprint(a.mesh), fingerprint(b.mesh)) << type;
    EXPECT_EQ(a.vertex_map, b.vertex_map) << type;
    EXPECT_EQ(a.vertex_map.size(), m.nv()) << type;
    EXPECT_EQ(a.transform.has_value(), type == "rst") << type;
    for (const auto& p : a.mesh.V) ASSERT_TRUE(p.allFinite()) << type;
    for (const auto& f : a.mesh.F)
      for (int v : f) ASSERT_TRUE(v >= 0 && v < static_cast<int>(a.mesh.nv())) << type;
    if (type == "none") {
      EXPECT_EQ(a.mesh.V, m.V);
    }
    if (type == "decimation") {
      EXPECT_NEAR(a.mesh.nv(), 0.8 * m.nv(), 0.01 * m.nv());
    }
  }
}

}  // namespace
}  // namespace umbi::attacks
