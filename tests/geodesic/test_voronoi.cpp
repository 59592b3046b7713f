// Geodesic Voronoi diagram invariants: analytic cells (antipodal seeds on a sphere, two seeds on a plane), Euler
// counts of Voronoi vertices and adjacencies on genus-0 surfaces (2k − 4, 3k − 6), connected cells, bit-identical
// results under the `reorder` relabelling, coverage by virtual seeds on real meshes with holes / genus / several
// components, bounded fronts, and input validation.
#include "helpers.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "../common/reorder.hpp"

#include <cstdio>
#include <filesystem>
#include <numeric>
#include <set>
#include <string>

namespace {

using namespace geo_test;

std::vector<geo::SurfacePoint> locate_all(const Mesh& m, const std::vector<Vec3>& pts) {
  std::vector<geo::SurfacePoint> s;
  for (const Vec3& p : pts) s.push_back(geo::closest_surface_point(m, p));
  return s;
}

// ---- analytic cells ----------------------------------------------------------------------------------------

TEST(GeodesicVoronoi, AntipodalSeedsSplitTheSphereAtTheGreatCircle) {
  const syn::SurfaceOptions so = shape_options(syn::Shape::sphere, 10000, syn::Sampling::jittered);
  const Mesh m = syn::make_surface(so);
  const Topology t = Topology::build(m);
  const Vec3 n = Vec3(0.2, 0.1, 1.0).normalized();  // tilted so that the equator does not follow mesh edges
  const auto seeds = locate_all(m, {n, -n});
  for (geo::Method method : {geo::Method::fast_marching, geo::Method::bottleneck_chord, geo::Method::dijkstra}) {
    geo::GeodesicOptions o;
    o.method = method;
    const geo::GeodesicField f = geo::propagate(m, t, seeds, o);
    double worst = 0, area0 = 0;  // worst: largest |n·x| of a vertex on the wrong side
    for (std::size_t v = 0; v < m.nv(); ++v) {
      const int expected = n.dot(m.V[v]) > 0 ? 0 : 1;
      if (f.vertex_seed[v] != expected) worst = std::max(worst, std::abs(n.dot(m.V[v])));
    }
    for (std::size_t fi = 0; fi < m.nf(); ++fi)
      if (f.face_seed[fi] == 0) area0 += face_area(m, fi);
    const double frac = area0 / surface_area(m);
    std::printf("%-16s worst misplaced |n.x| = %.4f (mean edge %.4f), cell 0 area fraction %.4f\n", geo::method_name(method),
                worst, mean_edge_length(m), frac);
    if (method == geo::Method::dijkstra) continue;  // reported only
    // The seeds are located on the mesh (≤ 1e-3 off the sphere), so the bisector is within about an edge.
    EXPECT_LT(worst, 0.5 * mean_edge_length(m)) << geo::method_name(method);
    EXPECT_NEAR(frac, 0.5, 0.005) << geo::method_name(method);
  }
}

TEST(GeodesicVoronoi, TwoSeedsOnAPlaneMeetOnTheBisector) {
  const syn::SurfaceOptions so = shape_options(syn::Shape::plane, 10000, syn::Sampling::jittered);
  const Mesh m = syn::make_surface(so);
  const Topology t = Topology::build(m);
  const auto seeds = locate_all(m, {Vec3(-0.41, -0.13, 0), Vec3(0.37, 0.29, 0)});
  const Vec3 a = geo::position(m, seeds[0]), b = geo::position(m, seeds[1]);
  const geo::GeodesicField f = geo::propagate(m, t, seeds);
  double worst = 0, max_err = 0;  // worst: largest | |x−a| − |x−b| | of a mislabelled vertex
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const double da = (m.V[v] - a).norm(), db = (m.V[v] - b).norm();
    if (f.vertex_seed[v] != (da <= db ? 0 : 1)) worst = std::max(worst, std::abs(da - db));
    else max_err = std::max(max_err, std::abs(f.distance[v] - std::min(da, db)));
  }
  std::printf("plane, 2 seeds: worst mislabelled |da - db| = %.3g (mean edge %.3g), max |d - exact| labelled right %.3g\n",
              worst, mean_edge_length(m), max_err);
  EXPECT_LT(worst, 0.05 * mean_edge_length(m));
  // Exact away from the bisector; next to it a triangle whose third vertex belongs to the other cell falls back to
  // edge updates, and that Dijkstra-like error accumulates along the boundary (measured 0.39 mean edge).
  EXPECT_LT(max_err, 0.5 * mean_edge_length(m));
}

// ---- Euler counts on genus 0 ---------------------------------------------------------------------------------

// Cells are connected through same-seed mesh edges (each front grows from its seed only).
int disconnected_cells(const Mesh& m, const Topology& t, const geo::GeodesicField& f, int k) {
  std::vector<int> parent(m.nv());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : t.edges)
    if (f.vertex_seed[e[0]] == f.vertex_seed[e[1]]) parent[find(e[0])] = find(e[1]);
  std::vector<std::set<int>> roots(k);
  for (std::size_t v = 0; v < m.nv(); ++v)
    if (f.vertex_seed[v] >= 0) roots[f.vertex_seed[v]].insert(find(static_cast<int>(v)));
  int bad = 0;
  for (const auto& r : roots) bad += r.size() != 1;
  return bad;
}

TEST(GeodesicVoronoi, EulerCountsOnGenusZero) {
  for (syn::Shape shape : {syn::Shape::sphere, syn::Shape::ellipsoid}) {
    const syn::SurfaceOptions so = shape_options(shape, 10000, syn::Sampling::jittered);
    const Mesh m = syn::make_surface(so);
    const Topology t = Topology::build(m);
    const auto all = geo::farthest_point_samples(m, t, 32, geo::closest_surface_point(m, Vec3(0.3, 2.0, 0.5)));
    ASSERT_EQ(all.size(), 32u);
    for (int k : {6, 12, 20, 32}) {
      const std::vector<geo::SurfacePoint> seeds(all.begin(), all.begin() + k);
      const geo::GeodesicField f = geo::propagate(m, t, seeds);
      const auto vv = geo::voronoi_vertices(m, f);
      const auto adj = geo::voronoi_adjacency(m, t, f);
      std::printf("%-9s k=%2d: %zu Voronoi vertices (2k-4 = %d), %zu adjacencies (3k-6 = %d)\n", syn::shape_name(shape),
                  k, vv.size(), 2 * k - 4, adj.size(), 3 * k - 6);
      EXPECT_EQ(static_cast<int>(vv.size()), 2 * k - 4) << syn::shape_name(shape) << " k=" << k;
      EXPECT_EQ(static_cast<int>(adj.size()), 3 * k - 6) << syn::shape_name(shape) << " k=" << k;
      EXPECT_EQ(disconnected_cells(m, t, f, k), 0);
      // Every Voronoi vertex is a Delaunay triangle: its three seeds are pairwise adjacent.
      std::set<std::pair<int, int>> pairs;
      for (const auto& e : adj) pairs.insert({e.a, e.b});
      for (const auto& v : vv) {
        EXPECT_TRUE(pairs.count({v.seeds[0], v.seeds[1]}) && pairs.count({v.seeds[1], v.seeds[2]}) &&
                    pairs.count({v.seeds[0], v.seeds[2]}));
        EXPECT_GT(v.radius, 0);
        EXPECT_EQ(f.vertex_seed[m.F[v.face][0]] + f.vertex_seed[m.F[v.face][1]] + f.vertex_seed[m.F[v.face][2]],
                  v.seeds[0] + v.seeds[1] + v.seeds[2]);
      }
    }
  }
}

// ---- reorder invariance ----------------------------------------------------------------------------------------

using umbi::testing::Reordered;
using umbi::testing::reorder;
geo::SurfacePoint map_point(const Reordered& r, const geo::SurfacePoint& p) {
  geo::SurfacePoint q;
  q.face = r.fmap[p.face];
  for (int c = 0; c < 3; ++c) q.barycentric[c] = p.barycentric[(c + r.rot[p.face]) % 3];
  return q;
}

void expect_reorder_invariant(const Mesh& m, const std::vector<geo::SurfacePoint>& seeds, const std::string& what) {
  const Topology t = Topology::build(m);
  const Reordered r = reorder(m, 0x5eed);
  const Topology rt = Topology::build(r.mesh);
  std::vector<geo::SurfacePoint> rseeds;
  for (const auto& s : seeds) rseeds.push_back(map_point(r, s));
  for (geo::Method method : {geo::Method::fast_marching, geo::Method::bottleneck_chord, geo::Method::dijkstra}) {
    geo::GeodesicOptions o;
    o.method = method;
    const geo::GeodesicField a = geo::propagate(m, t, seeds, o), b = geo::propagate(r.mesh, rt, rseeds, o);
    std::size_t dist_diff = 0, vlab_diff = 0, flab_diff = 0;
    for (std::size_t v = 0; v < m.nv(); ++v) {
      dist_diff += a.distance[v] != b.distance[r.vmap[v]];
      vlab_diff += a.vertex_seed[v] != b.vertex_seed[r.vmap[v]];
    }
    for (std::size_t f = 0; f < m.nf(); ++f) flab_diff += a.face_seed[f] != b.face_seed[r.fmap[f]];
    EXPECT_EQ(dist_diff, 0u) << what << " " << geo::method_name(method);
    EXPECT_EQ(vlab_diff, 0u) << what << " " << geo::method_name(method);
    EXPECT_EQ(flab_diff, 0u) << what << " " << geo::method_name(method);
    const auto va = geo::voronoi_vertices(m, a), vb = geo::voronoi_vertices(r.mesh, b);
    ASSERT_EQ(va.size(), vb.size()) << what;
    for (std::size_t i = 0; i < va.size(); ++i) {
      EXPECT_EQ(va[i].seeds, vb[i].seeds) << what;
      EXPECT_EQ(r.fmap[va[i].face], vb[i].face) << what;
      EXPECT_TRUE(va[i].position == vb[i].position) << what;
    }
    const auto ea = geo::voronoi_adjacency(m, t, a), eb = geo::voronoi_adjacency(r.mesh, rt, b);
    ASSERT_EQ(ea.size(), eb.size()) << what;
    for (std::size_t i = 0; i < ea.size(); ++i)
      EXPECT_TRUE(ea[i].a == eb[i].a && ea[i].b == eb[i].b && ea[i].crossing_edges == eb[i].crossing_edges &&
                  ea[i].length == eb[i].length)
          << what;
  }
  // Farthest-point sampling picks the same surface points.
  const auto fa = geo::farthest_point_samples(m, t, 8, seeds[0]), fb = geo::farthest_point_samples(r.mesh, rt, 8, rseeds[0]);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_TRUE(geo::position(m, fa[i]) == geo::position(r.mesh, fb[i])) << what << " " << i;
}

TEST(GeodesicInvariance, ReorderGivesIdenticalResultsOnJitteredEllipsoid) {
  const syn::SurfaceOptions so = shape_options(syn::Shape::ellipsoid, 10000, syn::Sampling::jittered);
  const Mesh m = syn::make_surface(so);
  std::vector<Vec3> pts;
  for (int i = 0; i < 12; ++i) pts.push_back(syn::project_to_surface(so, Vec3(3 * std::cos(i * 1.7), 2 * std::sin(i * 2.3), std::cos(i * 0.9 + 0.4))));
  expect_reorder_invariant(m, locate_all(m, pts), "ellipsoid");
}

std::string shared(const std::string& name) { return std::string(UMBI_TEST_SHARED_DATA) + "/" + name; }

TEST(GeodesicInvariance, ReorderGivesIdenticalResultsOnARealMesh) {
  if (!std::filesystem::exists(shared("fertility.off"))) GTEST_SKIP() << "no " << shared("fertility.off");
  const Mesh m = load_mesh(shared("fertility.off")).mesh;
  const Topology t = Topology::build(m);
  expect_reorder_invariant(m, geo::farthest_point_samples(m, t, 10, geo::vertex_point(m, t, 0)), "fertility");
}

// ---- coverage -----------------------------------------------------------------------------------------------------

void expect_covered(const Mesh& m, const std::vector<geo::SurfacePoint>& start, double max_radius, const std::string& what) {
  const Topology t = Topology::build(m);
  const auto seeds = geo::add_virtual_seeds(m, t, start, max_radius);
  ASSERT_GT(seeds.size(), start.size()) << what;
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_EQ(seeds[i].face, start[i].face) << what;
  const geo::GeodesicField f = geo::propagate(m, t, seeds);
  double worst = 0;
  std::size_t unlabelled = 0;
  for (std::size_t v = 0; v < m.nv(); ++v)
    if (t.vf_offset[v + 1] > t.vf_offset[v]) worst = std::max(worst, f.distance[v]), unlabelled += f.vertex_seed[v] < 0;
  for (int s : f.face_seed) unlabelled += s < 0;
  std::printf("%-10s %zu vertices: %zu start + %zu virtual seeds cover within %.4g (max distance %.4g)\n", what.c_str(),
              m.nv(), start.size(), seeds.size() - start.size(), max_radius, worst);
  EXPECT_LE(worst, max_radius) << what;
  EXPECT_EQ(unlabelled, 0u) << what;
  // The last virtual seed was needed: without it some vertex is farther than max_radius.
  const std::vector<geo::SurfacePoint> fewer(seeds.begin(), seeds.end() - 1);
  const geo::GeodesicField g = geo::propagate(m, t, fewer);
  EXPECT_GT(*std::max_element(g.distance.begin(), g.distance.end()), max_radius) << what;
}

// vertex_point picks its face by the corners' positions: after a relabelling (and corner rotation) of the mesh,
// the surface point of the same vertex is on the same face, with the weight on the same corner.
TEST(GeodesicInvariance, VertexPointFaceIsIndexFree) {
  if (!std::filesystem::exists(shared("spot.obj"))) GTEST_SKIP() << "no " << shared("spot.obj");
  const Mesh m = load_mesh(shared("spot.obj")).mesh;
  const Topology t = Topology::build(m);
  const umbi::testing::Reordered r = umbi::testing::reorder(m, 4242);
  const Topology t2 = Topology::build(r.mesh);
  std::vector<int> face_of(m.nf());
  for (std::size_t f = 0; f < m.nf(); ++f) face_of[r.fmap[f]] = static_cast<int>(f);
  int differ = 0;
  for (int v = 0; v < static_cast<int>(m.nv()); v += 7) {
    const geo::SurfacePoint a = geo::vertex_point(m, t, v), b = geo::vertex_point(r.mesh, t2, r.vmap[v]);
    differ += face_of[b.face] != a.face || geo::position(m, a) != geo::position(r.mesh, b);
  }
  EXPECT_EQ(differ, 0);
}

// ... and after a similarity (rotation, scale, translation; same vertex and face order) as well: the face is
// chosen by similarity invariants (area, angle at the vertex, edge lengths), not as the lexicographically
// smallest by position, which a rotation reorders (a virtual seed then sat in another face and a partition circle grew one step more).
TEST(GeodesicInvariance, VertexPointFaceSurvivesASimilarity) {
  if (!std::filesystem::exists(shared("spot.obj"))) GTEST_SKIP() << "no " << shared("spot.obj");
  const Mesh m = load_mesh(shared("spot.obj")).mesh;
  const Topology t = Topology::build(m);
  Mesh moved = m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (Vec3& p : moved.V) p = 1.7 * (R * p) + Vec3(3, -2, 5);
  const Topology t2 = Topology::build(moved);
  int differ = 0, lexicographic_would_differ = 0;
  for (int v = 0; v < static_cast<int>(m.nv()); ++v) {
    differ += geo::vertex_point(m, t, v).face != geo::vertex_point(moved, t2, v).face;
    // The former rule, for contrast: the incident face whose sorted corners are lexicographically smallest.
    const auto lex_face = [&](const Mesh& x) {
      int best = -1;
      std::array<Vec3, 3> bk{};
      for (int i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
        const int f = t.vf[i];
        std::array<Vec3, 3> c{x.V[x.F[f][0]], x.V[x.F[f][1]], x.V[x.F[f][2]]};
        const auto lt = [](const Vec3& a, const Vec3& b) { return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3); };
        std::sort(c.begin(), c.end(), lt);
        if (best < 0 || std::lexicographical_compare(c.begin(), c.end(), bk.begin(), bk.end(), lt)) { best = f; bk = c; }
      }
      return best;
    };
    lexicographic_would_differ += lex_face(m) != lex_face(moved);
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(lexicographic_would_differ, static_cast<int>(m.nv()) / 10);  // the bug this guards against
}

TEST(GeodesicCoverage, VirtualSeedsCoverBunnyWithHoles) {
  if (!std::filesystem::exists(shared("stanford-bunny.obj"))) GTEST_SKIP() << "no " << shared("stanford-bunny.obj");
  const Mesh m = load_mesh(shared("stanford-bunny.obj")).mesh;
  const Topology t = Topology::build(m);
  ASSERT_GT(summarize_topology(m, t).boundary_loops, 0);
  expect_covered(m, {geo::vertex_point(m, t, 0), geo::vertex_point(m, t, static_cast<int>(m.nv() / 2))},
                 0.15 * bbox_diagonal(m), "bunny");
}

TEST(GeodesicCoverage, VirtualSeedsCoverFertilityGenus4) {
  if (!std::filesystem::exists(shared("fertility.off"))) GTEST_SKIP() << "no " << shared("fertility.off");
  const Mesh m = load_mesh(shared("fertility.off")).mesh;
  const Topology t = Topology::build(m);
  ASSERT_EQ(summarize_topology(m, t).genus, 4);
  expect_covered(m, {geo::vertex_point(m, t, 0)}, 0.1 * bbox_diagonal(m), "fertility");
}

TEST(GeodesicCoverage, ComponentWithoutSeedGetsOne) {
  Mesh a = syn::make_surface(shape_options(syn::Shape::sphere, 2000, syn::Sampling::jittered));
  const Mesh b = a;
  const int off = static_cast<int>(a.nv());
  for (const Vec3& p : b.V) a.V.push_back(p + Vec3(5, 0, 0));
  for (const Face& f : b.F) a.F.push_back({f[0] + off, f[1] + off, f[2] + off});
  const Topology t = Topology::build(a);
  const std::vector<geo::SurfacePoint> start = {geo::vertex_point(a, t, 0)};
  const geo::GeodesicField before = geo::propagate(a, t, start);
  EXPECT_EQ(before.vertex_seed[off], -1);
  EXPECT_TRUE(std::isinf(before.distance[off]));
  // Radius larger than the sphere: the only missing seed is the second component's.
  const auto seeds = geo::add_virtual_seeds(a, t, start, 10.0);
  ASSERT_EQ(seeds.size(), 2u);
  EXPECT_GE(seeds[1].face, static_cast<int>(b.nf()));
  const geo::GeodesicField f = geo::propagate(a, t, seeds);
  for (std::size_t v = 0; v < a.nv(); ++v) EXPECT_EQ(f.vertex_seed[v], v < b.nv() ? 0 : 1);
}

// ---- bounded fronts, validation ----------------------------------------------------------------------------------

TEST(GeodesicFronts, BoundedFrontStopsAtMaxDistance) {
  const syn::SurfaceOptions so = shape_options(syn::Shape::sphere, 10000, syn::Sampling::jittered);
  const Mesh m = syn::make_surface(so);
  const Topology t = Topology::build(m);
  const std::vector<geo::SurfacePoint> seeds = {geo::closest_surface_point(m, Vec3(0, 0, 1))};
  const geo::GeodesicField full = geo::propagate(m, t, seeds);
  geo::GeodesicOptions o;
  o.max_distance = 0.8;
  const geo::GeodesicField part = geo::propagate(m, t, seeds, o);
  std::size_t reached = 0, mismatched = 0;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    if (part.vertex_seed[v] >= 0) {
      ++reached;
      EXPECT_LE(part.distance[v], 0.8);
      EXPECT_GE(part.distance[v], full.distance[v]);
    }
    if (full.distance[v] <= 0.8) mismatched += part.distance[v] != full.distance[v];
  }
  // The cap = 1 − cos(0.8) of the sphere's area fraction (1 − cos θ)/2.
  const double expected = 0.5 * (1 - std::cos(0.8)) * static_cast<double>(m.nv());
  EXPECT_NEAR(static_cast<double>(reached), expected, 0.03 * expected);
  EXPECT_EQ(mismatched, 0u);
}

TEST(GeodesicFronts, RejectsBadInput) {
  const Mesh m = syn::make_surface(shape_options(syn::Shape::sphere, 500, syn::Sampling::regular));
  const Topology t = Topology::build(m);
  EXPECT_THROW(geo::propagate(m, t, {geo::SurfacePoint{static_cast<int>(m.nf()), Vec3(1, 0, 0)}}), std::invalid_argument);
  EXPECT_THROW(geo::propagate(m, t, {geo::SurfacePoint{0, Vec3(0, 0, 0)}}), std::invalid_argument);
  EXPECT_THROW(geo::propagate(m, t, {geo::SurfacePoint{0, Vec3(NAN, 0, 1)}}), std::invalid_argument);
  const Mesh other = syn::make_surface(shape_options(syn::Shape::sphere, 2000, syn::Sampling::regular));
  EXPECT_THROW(geo::propagate(other, t, {}), std::invalid_argument);
  EXPECT_THROW(geo::add_virtual_seeds(m, t, {}, 0.0), std::invalid_argument);
  EXPECT_THROW(geo::farthest_point_samples(m, t, 0, geo::vertex_point(m, t, 0)), std::invalid_argument);
  EXPECT_THROW(geo::vertex_point(m, t, -1), std::invalid_argument);
  // No seed: nothing reached, nothing labelled.
  const geo::GeodesicField f = geo::propagate(m, t, {});
  EXPECT_TRUE(std::all_of(f.face_seed.begin(), f.face_seed.end(), [](int s) { return s < 0; }));
}

}  // namespace
