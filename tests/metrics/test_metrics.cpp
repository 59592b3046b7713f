// BVH queries against brute force, and the METRO distance against analytic configurations (concentric
// spheres, rigid translation, identity) plus its invariants (symmetry, thread-count independence).
#include "mesh/random.hpp"
#include "metrics/bvh.hpp"
#include "metrics/metrics.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

using namespace umbi;
using namespace umbi::metrics;

namespace {

Mesh blob_mesh(int vertices = 3000) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::blob;
  o.vertices = vertices;
  o.sampling = synthetic::Sampling::jittered;
  return synthetic::make_surface(o);
}

Mesh sphere_mesh(double R, int vertices) {
  synthetic::SurfaceOptions o;
  o.radius = R;
  o.vertices = vertices;
  return synthetic::make_surface(o);
}

Vec3 random_point(Rng& rng, double half) {
  return Vec3(rng.uniform(-half, half), rng.uniform(-half, half), rng.uniform(-half, half));
}

// Reference closest point: the plane projection when it falls inside, else the best of the three edges.
Vec3 reference_closest(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - (p - a).dot(n) * n;
  auto inside = [&](const Vec3& u, const Vec3& v) { return (v - u).cross(q - u).dot(n) >= 0; };
  if (inside(a, b) && inside(b, c) && inside(c, a)) return q;
  Vec3 best = a;
  for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const double s = std::clamp((p - u).dot(v - u) / (v - u).squaredNorm(), 0.0, 1.0);
    const Vec3 x = u + s * (v - u);
    if ((p - x).squaredNorm() < (p - best).squaredNorm()) best = x;
  }
  return best;
}

}  // namespace

TEST(Metrics, ClosestPointOnTriangleMatchesReference) {
  Rng rng(7);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = random_point(rng, 1), b = random_point(rng, 1), c = random_point(rng, 1), p = random_point(rng, 2);
    Vec3 bary;
    const Vec3 q = closest_point_on_triangle(p, a, b, c, &bary);
    worst = std::max(worst, std::abs((p - q).norm() - (p - reference_closest(p, a, b, c)).norm()));
    ASSERT_NEAR((bary[0] * a + bary[1] * b + bary[2] * c - q).norm(), 0.0, 1e-12);
    ASSERT_GE(bary.minCoeff(), -1e-12);
    ASSERT_NEAR(bary.sum(), 1.0, 1e-12);
  }
  EXPECT_LT(worst, 1e-12);
  // Vertex regions return the vertex bit-exactly (so a mesh's vertices are at distance exactly 0 from it).
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle(b, a, b, c), b);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 3), a, b, c), a);
  // Degenerate triangle: falls back to the edges.
  EXPECT_NEAR((closest_point_on_triangle(Vec3(0.5, 1, 0), a, b, Vec3(2, 0, 0)) - Vec3(0.5, 0, 0)).norm(), 0, 1e-15);
}

TEST(Metrics, BvhClosestMatchesBruteForce) {
  const Mesh m = blob_mesh();
  for (int leaf : {1, 4, 16}) {
    const TriangleBVH bvh(m, BVHOptions{leaf});
    EXPECT_EQ(bvh.num_faces(), m.nf());
    Rng rng(11);
    for (int i = 0; i < 1000; ++i) {
      // Mix of points near the surface (where pruning is delicate) and far away.
      const Vec3 p = i % 2 ? random_point(rng, 3.0) : Vec3(m.V[rng.below(m.nv())] + random_point(rng, 0.05));
      double brute = std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < m.nf(); ++f) {
        const auto& t = m.F[f];
        brute = std::min(brute, (p - closest_point_on_triangle(p, m.V[t[0]], m.V[t[1]], m.V[t[2]])).norm());
      }
      const ClosestHit h = bvh.closest(p);
      ASSERT_NEAR(h.dist, brute, 1e-12) << "leaf " << leaf << " query " << i;
      ASSERT_NEAR((p - h.point).norm(), h.dist, 1e-12);
      const auto& t = m.F[h.face];
      ASSERT_NEAR((h.barycentric[0] * m.V[t[0]] + h.barycentric[1] * m.V[t[1]] + h.barycentric[2] * m.V[t[2]] - h.point).norm(),
                  0.0, 1e-12);
    }
  }
  // Bounded query: nothing within a radius smaller than the true distance.
  const TriangleBVH bvh(m);
  const ClosestHit far = bvh.closest(Vec3(10, 0, 0));
  EXPECT_EQ(bvh.closest(Vec3(10, 0, 0), 0.5 * far.dist).face, -1);
  EXPECT_EQ(bvh.closest(Vec3(10, 0, 0), 2.0 * far.dist).dist, far.dist);
}

// The running-maximum Hausdorff (any-hit test first) gives exactly the maximum of closest() over the points,
// bit for bit, whatever their order; any_within2 agrees with the exact distance on both sides of it.
TEST(Metrics, BvhMaxDistanceEqualsMaxOfClosest) {
  const Mesh m = blob_mesh();
  const TriangleBVH bvh(m);
  Rng rng(29);
  std::vector<Vec3> pts;
  for (int i = 0; i < 3000; ++i)
    pts.push_back(i % 50 == 0 ? random_point(rng, 2.0) : Vec3(m.V[rng.below(m.nv())] + random_point(rng, 0.02)));
  double h = 0;
  for (const Vec3& p : pts) h = std::max(h, bvh.closest(p).dist);
  EXPECT_EQ(std::sqrt(bvh.max_distance2(pts)), h);
  std::reverse(pts.begin(), pts.end());
  EXPECT_EQ(std::sqrt(bvh.max_distance2(pts)), h);
  EXPECT_EQ(bvh.max_distance2(pts, 4 * h * h), 4 * h * h);  // the floor
  for (int i = 0; i < 200; ++i) {
    const double d = bvh.closest(pts[i]).dist;
    EXPECT_TRUE(bvh.any_within2(pts[i], 1.01 * d * d + 1e-300));
    EXPECT_FALSE(bvh.any_within2(pts[i], 0.99 * d * d));
  }
}

TEST(Metrics, BvhRayMatchesBruteForce) {
  const Mesh m = blob_mesh();
  const TriangleBVH bvh(m);
  Rng rng(13);
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 o = random_point(rng, 2.0);
    // Half the rays aim at the surface (hits), the others go anywhere (mostly misses).
    Vec3 d = i % 2 ? random_point(rng, 1.0) : Vec3(m.V[rng.below(m.nv())] - o);
    if (i % 10 == 0) d = Vec3(d.x(), 0, 0);  // axis-parallel rays exercise the zero-slope slab case
    const double tmax = i % 3 ? std::numeric_limits<double>::infinity() : 1.0;
    RayHit brute;
    for (std::size_t f = 0; f < m.nf(); ++f) {
      double t;
      Vec3 bary;
      const auto& tr = m.F[f];
      if (ray_triangle(o, d, m.V[tr[0]], m.V[tr[1]], m.V[tr[2]], 0.0, tmax, t, bary) && t < brute.t)
        brute.t = t, brute.face = static_cast<int>(f), brute.barycentric = bary;
    }
    const RayHit h = bvh.intersect(o, d, tmax);
    ASSERT_EQ(h.hit(), brute.hit()) << i;
    if (!h.hit()) continue;
    ++hits;
    ASSERT_NEAR(h.t, brute.t, 1e-12) << i;
    const auto& tr = m.F[h.face];
    const Vec3 x = h.barycentric[0] * m.V[tr[0]] + h.barycentric[1] * m.V[tr[1]] + h.barycentric[2] * m.V[tr[2]];
    ASSERT_NEAR((x - (o + h.t * d)).norm(), 0.0, 1e-12);
    // The line query finds a hit at least as near (|t|) as the forward ray's.
    ASSERT_LE(std::abs(bvh.intersect_line(o, d).t), h.t + 1e-15);
  }
  EXPECT_GT(hits, 400);  // not vacuous: aimed rays mostly hit (some end at tmax = 1, on the target vertex)
  // A point pushed off a sphere along the normal comes back at |t| = offset (up to the chord error 1 − h of
  // the faceted unit sphere, which lies between radii h and 1), from either side.
  const Mesh s = sphere_mesh(1.0, 2000);
  double h = 1.0;
  for (std::size_t f = 0; f < s.nf(); ++f) h = std::min(h, face_normal_area(s, f).normalized().dot(s.V[s.F[f][0]]));
  const TriangleBVH sb(s);
  const Vec3 n = Vec3(1, 2, 3).normalized();
  const double out = sb.intersect_line(1.1 * n, n).t, in = sb.intersect_line(0.9 * n, n).t;
  EXPECT_GE(out, -0.1 - (1 - h));
  EXPECT_LE(out, -0.1);
  EXPECT_GE(in, 0.1 - (1 - h));
  EXPECT_LE(in, 0.1);
  EXPECT_FALSE(sb.intersect(Vec3(0, 0, 5), Vec3(0, 0, 1)).hit());
}

// Concentric faceted spheres R and sR with the same tessellation: every point of the faceted sphere R lies at a
// radius in [R·h, R], h = the smallest distance from the centre to a face plane of the unit mesh (the chord
// error is R(1 − h)), so each one-sided distance lies in [sR·h − R, sR − R·h].
TEST(Metrics, ConcentricSpheresDistanceIsRadiusGap) {
  const double R = 1.0, s = 1.05;
  const Mesh a = sphere_mesh(R, 10000), b = sphere_mesh(s * R, 10000);
  double h = 1.0;
  for (std::size_t f = 0; f < a.nf(); ++f) h = std::min(h, face_normal_area(a, f).normalized().dot(a.V[a.F[f][0]]) / R);
  const double lo = s * R * h - R, hi = s * R - R * h, gap = (s - 1) * R;
  ASSERT_GT(lo, 0.0);
  const DistanceResult d = surface_distance(a, b);
  for (double v : {d.rms_ab, d.rms_ba, d.hausdorff_ab, d.hausdorff_ba}) {
    EXPECT_GE(v, lo);
    EXPECT_LE(v, hi);
    EXPECT_NEAR(v, gap, 0.01 * gap + R * (1 - h));
  }
  EXPECT_GE(d.samples_ab, 200000u);
  EXPECT_EQ(d.samples, d.samples_ab + d.samples_ba);
  EXPECT_NEAR(d.diag, 2 * std::sqrt(3.0) * R, 1e-12);
  EXPECT_NEAR(d.rms_diag, 100 * d.rms / d.diag, 1e-12);
  // Converged: halving the sample count moves the RMS by far less than 1 %.
  DistanceOptions sparse;
  sparse.min_samples = 100000;
  EXPECT_NEAR(surface_distance(a, b, sparse).rms, d.rms, 1e-3 * d.rms);
}

TEST(Metrics, IdenticalMeshesAreAtDistanceZero) {
  const Mesh m = blob_mesh(5000);
  const TriangleBVH bvh(m);
  // Vertices: exactly 0 (vertex Voronoi regions return the vertex itself).
  for (double d : point_distances(m.V, bvh)) ASSERT_EQ(d, 0.0);
  // Face samples: zero up to the rounding of the sample position (a + u·e1 + v·e2 is not exactly on the plane).
  DistanceOptions o;
  o.min_samples = 50000;
  const DistanceResult r = surface_distance(m, m, o);
  EXPECT_LE(r.hausdorff, 1e-14 * r.diag);
  EXPECT_LE(r.rms, 1e-15 * r.diag);
}

// A rigid translation by t moves every point by exactly |t|, so the Hausdorff distance is ≤ |t|; on a closed
// convex surface the points whose normal is along t realise ≈ |t|.
TEST(Metrics, TranslationBoundsHausdorff) {
  const Mesh a = sphere_mesh(1.0, 5000);
  const Vec3 t(0.01, -0.02, 0.015);
  Mesh b = a;
  for (auto& v : b.V) v += t;
  DistanceOptions o;
  o.min_samples = 50000;
  const DistanceResult d = surface_distance(a, b, o);
  EXPECT_LE(d.hausdorff, t.norm() + 1e-12);
  EXPECT_GE(d.hausdorff, 0.9 * t.norm());
  EXPECT_LE(d.rms, d.hausdorff);
  EXPECT_GT(d.rms, 0.5 * t.norm());  // RMS of |t·n| over a sphere is |t|/√3 ≈ 0.577|t|
}

TEST(Metrics, SymmetryAndThreadCountIndependence) {
  const Mesh a = blob_mesh(2000), b = sphere_mesh(1.0, 3000);
  DistanceOptions o;
  o.min_samples = 30000;
  const DistanceResult ab = surface_distance(a, b, o), ba = surface_distance(b, a, o);
  EXPECT_EQ(ab.rms_ab, ba.rms_ba);
  EXPECT_EQ(ab.rms_ba, ba.rms_ab);
  EXPECT_EQ(ab.hausdorff_ab, ba.hausdorff_ba);
  EXPECT_EQ(ab.hausdorff_ba, ba.hausdorff_ab);
  EXPECT_EQ(ab.rms, ba.rms);
  EXPECT_EQ(ab.hausdorff, ba.hausdorff);
  EXPECT_GT(ab.hausdorff, 0.0);
  DistanceResult one;
  tbb::task_arena(1).execute([&] { one = surface_distance(a, b, o); });
  EXPECT_EQ(one.rms_ab, ab.rms_ab);  // bit-identical, not merely close
  EXPECT_EQ(one.rms_ba, ab.rms_ba);
  EXPECT_EQ(one.hausdorff, ab.hausdorff);
}

TEST(Metrics, RejectsEmptyMeshes) {
  const Mesh m = sphere_mesh(1.0, 500);
  EXPECT_THROW(surface_distance(m, Mesh{}), std::invalid_argument);
  EXPECT_THROW(surface_distance(Mesh{}, m), std::invalid_argument);
  EXPECT_THROW(TriangleBVH().closest(Vec3::Zero()), std::runtime_error);
}
