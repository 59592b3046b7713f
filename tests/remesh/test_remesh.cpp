// Regular remeshing (§8.3.3) of the curved triangles of the geodesic partition (§8.3.2).
#include "../common/shared_data.hpp"
#include "attacks/attacks.hpp"
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "mesh/topology.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include "../common/surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace umbi;
namespace geo = umbi::geodesic;
namespace syn = umbi::synthetic;
namespace part = umbi::partition;

std::string shared(const std::string& name) { return umbi::testing::shared_mesh(name); }

Mesh sphere(int nv) { return umbi::testing::analytic_surface(syn::Shape::sphere, nv); }

// Seeds strictly inside faces (barycentric (0.5, 0.3, 0.2) on the faces of farthest-point samples), so that a
// relabelled mesh can be given exactly the same surface points.
std::vector<geo::SurfacePoint> seeds_of(const Mesh& m, const Topology& t, int k) {
  auto s = geo::farthest_point_samples(m, t, k, geo::vertex_point(m, t, 0));
  for (auto& p : s) p.barycentric = Vec3(0.5, 0.3, 0.2);
  return s;
}

struct Remeshed {
  Mesh m;
  Topology t;
  part::Partition p;
  std::vector<remesh::RemeshedPatch> r;
};
Remeshed run(const Mesh& m, const std::vector<geo::SurfacePoint>& seeds, int level = 4, const part::PartitionOptions& po = {},
             remesh::RemeshOptions ro = {}) {
  Remeshed x;
  x.m = m;
  x.t = Topology::build(x.m);
  x.p = part::partition(x.m, x.t, seeds, po);
  ro.level = level;
  x.r = remesh::remesh(x.m, x.p, ro);
  return x;
}

int lattice_index(int i, int j, int n) { return j * (n + 1) - j * (j - 1) / 2 + i; }
// Point at step s from lattice corner ca to cb (corners (0,0), (n,0), (0,n)).
int side_point(int ca, int cb, int s, int n) {
  const int C[3][2] = {{0, 0}, {n, 0}, {0, n}};
  return lattice_index(((n - s) * C[ca][0] + s * C[cb][0]) / n, ((n - s) * C[ca][1] + s * C[cb][1]) / n, n);
}
int corner_of(const remesh::RemeshedPatch& R, int seed) {
  for (int c = 0; c < 3; ++c)
    if (R.seeds[c] == seed) return c;
  return -1;
}

// For every pair of patches that are each other's neighbour across a side (from the partition, independently
// of the remesher's bookkeeping), the largest distance between corresponding boundary lattice points.
struct Seams {
  int pairs = 0, coincide = 0, interior_coincide = 0;  // all points of the side / all but its two corners
  double worst = 0;  // mesh units, over the pairs that do not coincide
};
Seams seams(const Remeshed& x, double tol) {
  Seams s;
  // (n + 1)(n + 2)/2 points ⇒ n + 3/2 = √(2·nv + 1/4).
  const int n = static_cast<int>(std::lround(std::sqrt(2.0 * static_cast<double>(x.r[0].mesh.nv()) + 0.25) - 1.5));
  for (int a = 0; a < static_cast<int>(x.p.patches.size()); ++a)
    for (int k = 0; k < 3; ++k) {
      const auto& P = x.p.patches[a];
      const int b = P.edge_neighbor[k];
      if (b <= a) continue;
      const int s0 = P.seeds[(k + 1) % 3], s1 = P.seeds[(k + 2) % 3];
      const auto& Q = x.p.patches[b];
      int kq = -1;
      for (int j = 0; j < 3; ++j)
        if (Q.seeds[j] != s0 && Q.seeds[j] != s1) kq = j;
      if (kq < 0 || Q.edge_neighbor[kq] != a) continue;
      ++s.pairs;
      const auto &A = x.r[a], &B = x.r[b];
      double d = 0;
      for (int st = 0; st <= n; ++st)
        d = std::max(d, (A.mesh.V[side_point(corner_of(A, s0), corner_of(A, s1), st, n)] -
                         B.mesh.V[side_point(corner_of(B, s0), corner_of(B, s1), st, n)]).norm());
      double di = 0;
      for (int st = 1; st < n; ++st)
        di = std::max(di, (A.mesh.V[side_point(corner_of(A, s0), corner_of(A, s1), st, n)] -
                           B.mesh.V[side_point(corner_of(B, s0), corner_of(B, s1), st, n)]).norm());
      s.interior_coincide += di <= tol;
      if (d <= tol) ++s.coincide;
      else s.worst = std::max(s.worst, d);
    }
  return s;
}

// Stitch all remeshed patches (vertices merged when bit-identical) and count the boundary edges left.
std::size_t stitched_boundary_edges(const std::vector<remesh::RemeshedPatch>& r) {
  std::map<std::array<double, 3>, int> id;
  Mesh all;
  for (const auto& R : r) {
    std::vector<int> loc(R.mesh.nv());
    for (std::size_t v = 0; v < R.mesh.nv(); ++v) {
      const std::array<double, 3> key{R.mesh.V[v].x(), R.mesh.V[v].y(), R.mesh.V[v].z()};
      auto it = id.find(key);
      if (it == id.end()) {
        it = id.emplace(key, static_cast<int>(all.V.size())).first;
        all.V.push_back(R.mesh.V[v]);
      }
      loc[v] = it->second;
    }
    for (const Face& f : R.mesh.F) all.F.push_back({loc[f[0]], loc[f[1]], loc[f[2]]});
  }
  const Topology t = Topology::build(all);
  std::size_t b = 0;
  for (const auto& ef : t.edge_faces) b += ef[1] < 0;
  return b;
}

struct Stats {
  double median = 0, p90 = 0, max = 0;
  double within = 0;  // fraction of patches with Hausdorff ≤ 0.2 % of the diagonal
};
Stats hausdorff_stats(const Remeshed& x) {
  const double diag = bbox_diagonal(x.m);
  std::vector<double> h;
  for (const auto& R : x.r) h.push_back(100 * R.hausdorff / diag);
  std::sort(h.begin(), h.end());
  Stats s;
  s.median = h[h.size() / 2];
  s.p90 = h[std::min(h.size() - 1, h.size() * 9 / 10)];
  s.max = h.back();
  s.within = static_cast<double>(std::count_if(h.begin(), h.end(), [](double v) { return v <= 0.2; })) / h.size();
  return s;
}

// ---- merged common sides ---------------------------------------------------------------------------------------

TEST(Remesh, SharedSidesCoincideAndStitchWatertight) {
  {
    const Mesh m = sphere(10000);
    const Topology t = Topology::build(m);
    const auto seeds = seeds_of(m, t, 40);
    // Without merge_corners: each shared side defined once (interior points of the side identical in both
    // patches); the corners stay each patch's own (a few edges apart around a seed).
    remesh::RemeshOptions r0;
    r0.merge_corners = false;
    const Remeshed d = run(m, seeds, 4, {}, r0);
    const double diag = bbox_diagonal(d.m);
    const Seams sd = seams(d, 1e-9 * diag);
    // Default (merge_corners): every corner goes to its seed too, so the stitched remesh is closed.
    const Remeshed x = run(m, seeds);
    const Seams s = seams(x, 1e-9 * diag);
    const std::size_t open = stitched_boundary_edges(x.r);
    std::printf("sphere k=40: %zu patches, %d neighbour pairs; without merge_corners: %d sides coincide inside, %d with "
                "corners; default: %d sides coincide (worst other %.3g %% diag), stitched boundary edges %zu\n",
                x.r.size(), s.pairs, sd.interior_coincide, sd.coincide, s.coincide, 100 * s.worst / diag, open);
    // A closed surface with a clean Delaunay triangulation: every side has its mutual neighbour (3m/2 pairs),
    // every side coincides, and the stitched remesh is closed.
    EXPECT_EQ(sd.pairs, static_cast<int>(3 * d.r.size() / 2));
    EXPECT_EQ(sd.interior_coincide, sd.pairs);
    EXPECT_EQ(s.pairs, static_cast<int>(3 * x.r.size() / 2));
    EXPECT_EQ(s.coincide, s.pairs);
    EXPECT_EQ(open, 0u);
  }
  const std::string path = shared("spot.obj");
  if (path.empty()) GTEST_SKIP() << "spot.obj not found";
  const Mesh m = load_mesh(path).mesh;
  const Topology t = Topology::build(m);
  const Remeshed x = run(m, seeds_of(m, t, 30));
  const double diag = bbox_diagonal(x.m);
  const Seams s = seams(x, 1e-9 * diag);
  const std::size_t open = stitched_boundary_edges(x.r);
  std::printf("spot k=30: %zu patches, %d neighbour pairs, %d sides coincide (%d inside; worst other "
              "%.3g %% diag), stitched boundary edges %zu of %zu lattice edges\n", x.r.size(), s.pairs, s.coincide,
              s.interior_coincide, 100 * s.worst / diag, open, x.r.size() * 3 * 16);
  // Real mesh: thin parts make a few neighbours touch along two pieces of boundary (not one curve); those
  // sides are left unmerged, and a corner farther than the merge tolerance from its seed is left where it is
  // (measured: 73 of 82 sides coincide point for point, 78 of 82 in their interior points).
  EXPECT_GE(s.coincide, 0.85 * s.pairs);
  EXPECT_GE(s.interior_coincide, 0.9 * s.pairs);
}

// ---- accuracy ---------------------------------------------------------------------------------------------------

TEST(Remesh, HausdorffShrinksWithLevelAndSeeds) {
  // Sphere (analytic): the chord error of a lattice of spacing h on a sphere of radius ρ is h²/(8ρ) (here
  // h ≈ 0.04, ρ = 1: 2e-4, 0.006 % of the diagonal); what remains is the mesh's own chord error and the merge.
  // The bound, 0.2 % of the diagonal at L = 4, must hold for every patch.
  {
    const Mesh m = sphere(10000);
    const Topology t = Topology::build(m);
    const Remeshed x = run(m, seeds_of(m, t, 40));
    const Stats s = hausdorff_stats(x);
    std::printf("sphere k=40 L=4: Hausdorff %% diag median %.3f p90 %.3f max %.3f, within 0.2 %%: %.0f %%\n", s.median,
                s.p90, s.max, 100 * s.within);
    EXPECT_LT(s.max, 0.2);
  }
  // Spot is coarse (mean edge 1.8 % of the diagonal, so 0.2 % is below its own sampling): what must hold is
  // convergence — refining the lattice (L = 3 → 4) and the seeds (k = 20 → 40) both shrink the typical error,
  // the lattice by at least a quarter per level (measured: ×0.53 and ×0.59).
  const std::string path = shared("spot.obj");
  if (path.empty()) GTEST_SKIP() << "spot.obj not found";
  {
    const Mesh m = load_mesh(path).mesh;
    const Topology t = Topology::build(m);
    std::map<std::pair<int, int>, Stats> st;
    for (const int k : {20, 40}) {
      const auto seeds = seeds_of(m, t, k);
      for (const int L : {3, 4}) {
        const Stats s = hausdorff_stats(run(m, seeds, L));
        std::printf("spot k=%d L=%d: Hausdorff %% diag median %.3f p90 %.3f max %.3f, within 0.2 %%: %.0f %%\n", k, L,
                    s.median, s.p90, s.max, 100 * s.within);
        st[{k, L}] = s;
      }
    }
    const auto med = [&](int k, int L) { return st[std::make_pair(k, L)].median; };
    for (const int k : {20, 40}) EXPECT_LT(med(k, 4), 0.75 * med(k, 3)) << "k=" << k;
    EXPECT_LT(med(40, 4), 0.75 * med(20, 4));
  }
  // Horse (48k vertices, mean edge 0.39 % of the diagonal) with 60 seeds (+ virtual ones on the legs and ears):
  // the typical patch meets 0.2 % at L = 4 (measured: median 0.105 %, 94 of 138 patches).
  const std::string hp = shared("horse.off");
  if (hp.empty()) return;
  const Mesh m = load_mesh(hp).mesh;
  const Topology t = Topology::build(m);
  const Stats s = hausdorff_stats(run(m, seeds_of(m, t, 60)));
  std::printf("horse k=60 L=4: Hausdorff %% diag median %.3f p90 %.3f max %.3f, within 0.2 %%: %.0f %%\n", s.median,
              s.p90, s.max, 100 * s.within);
  EXPECT_LT(s.median, 0.2);
  EXPECT_GE(s.within, 0.6);
  EXPECT_LT(s.max, 5.0);
}

// Every patch within 0.2 % of the diagonal at L = 4 on real meshes (issue's bound): with the seeds as given it
// holds for the typical patch only (horse above: the lattice of a patch over a leg or an ear is too coarse), so
// remesh_to_tolerance adds accuracy seeds (each failing patch's vertex farthest from all seeds) until it holds.
// Genus 0, 1 and 4; 2.9k–48k vertices. Measured (30 farthest-point seeds): horse 8 rounds → 170 seeds,
// max-planck 4 → 77, rocker-arm 8 → 239, fertility 9 → 280, spot 10 → 235, bunny-libigl 10 → 435.
void expect_tolerance_reached(const std::vector<const char*>& names) {
  int done = 0;
  for (const char* name : names) {
    const std::string path = shared(name);
    if (path.empty()) continue;
    const Mesh m = load_mesh(path).mesh;
    const Topology t = Topology::build(m);
    const double diag = bbox_diagonal(m);
    const auto seeds = geo::farthest_point_samples(m, t, 30, geo::vertex_point(m, t, 0));
    const remesh::TolerantRemesh x = remesh::remesh_to_tolerance(m, t, seeds, {}, {});
    int nonbij = 0;
    for (const auto& P : x.partition.patches) nonbij += !P.bijective;
    std::printf("%s: %d rounds, %d accuracy seeds, %zu seeds, %zu patches, max Hausdorff %.3f %% of the diagonal, "
                "non-bijective %d\n", name, x.rounds, x.accuracy_seeds, x.partition.seeds.size(), x.patches.size(),
                100 * x.max_hausdorff / diag, nonbij);
    EXPECT_TRUE(x.within) << name;
    for (std::size_t k = 0; k < x.patches.size(); ++k)
      EXPECT_LE(x.patches[k].hausdorff, 0.002 * diag) << name << " patch " << k;
    EXPECT_EQ(nonbij, 0) << name;
    EXPECT_EQ(x.partition.unassigned_faces, 0) << name;
    EXPECT_EQ(x.partition.virtual_seeds, static_cast<int>(x.partition.seeds.size() - seeds.size())) << name;
    EXPECT_GT(x.accuracy_seeds, 0) << name;  // 30 seeds are not enough on any of them: the refinement is doing it
    ++done;
  }
  if (done == 0) GTEST_SKIP() << "shared meshes not found";
}
TEST(Remesh, ToleranceReachedOnRealMeshes) { expect_tolerance_reached({"horse.off", "max-planck-remesh10k.obj", "rocker-arm.obj"}); }
// Coarse meshes (2.9k–4.5k vertices, mean edge ~1.5 % of the diagonal): more rounds, hundreds of small patches.
TEST(Remesh, ToleranceReachedOnCoarseMeshes) { expect_tolerance_reached({"fertility.off", "spot.obj", "bunny-libigl.off"}); }

// ---- reorder invariance through the attack -----------------------------------------------------------------------

void expect_reorder_invariant(const Mesh& m, const char* name) {
  const Topology t = Topology::build(m);
  const auto seeds = seeds_of(m, t, 30);
  const Remeshed a = run(m, seeds);
  attacks::AttackOptions ao;
  ao.type = "reorder";
  const attacks::AttackResult ar = attacks::apply_attack(m, ao, 777);
  ASSERT_EQ(ar.vertex_map.size(), m.nv());
  // The same surface points on the attacked mesh: the face with the same vertices, barycentrics permuted.
  std::map<std::array<int, 3>, int> face_of;
  for (std::size_t f = 0; f < ar.mesh.nf(); ++f) {
    std::array<int, 3> key = ar.mesh.F[f];
    std::sort(key.begin(), key.end());
    face_of[key] = static_cast<int>(f);
  }
  std::vector<geo::SurfacePoint> s2;
  for (const auto& s : seeds) {
    std::array<int, 3> key{};
    for (int c = 0; c < 3; ++c) key[c] = ar.vertex_map[m.F[s.face][c]];
    std::sort(key.begin(), key.end());
    geo::SurfacePoint q;
    q.face = face_of.at(key);
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d)
        if (ar.mesh.F[q.face][d] == ar.vertex_map[m.F[s.face][c]]) q.barycentric[d] = s.barycentric[c];
    s2.push_back(q);
  }
  const Remeshed b = run(ar.mesh, s2);
  ASSERT_EQ(a.p.patches.size(), b.p.patches.size()) << name;
  ASSERT_EQ(a.p.seeds.size(), b.p.seeds.size()) << name;
  int face_sets_differ = 0;
  std::size_t lattice_differ = 0;
  for (std::size_t i = 0; i < a.p.patches.size(); ++i) {
    std::vector<std::array<int, 3>> fa, fb;
    for (int f : a.p.patches[i].faces) {
      std::array<int, 3> key{};
      for (int c = 0; c < 3; ++c) key[c] = ar.vertex_map[m.F[f][c]];
      std::sort(key.begin(), key.end());
      fa.push_back(key);
    }
    for (int f : b.p.patches[i].faces) {
      std::array<int, 3> key = ar.mesh.F[f];
      std::sort(key.begin(), key.end());
      fb.push_back(key);
    }
    std::sort(fa.begin(), fa.end());
    std::sort(fb.begin(), fb.end());
    face_sets_differ += fa != fb;
    EXPECT_EQ(a.r[i].seeds, b.r[i].seeds) << "patch " << i;
    for (std::size_t v = 0; v < a.r[i].mesh.nv(); ++v) lattice_differ += a.r[i].mesh.V[v] != b.r[i].mesh.V[v];
  }
  std::printf("%s reorder attack: %zu patches (%d virtual seeds), %d face sets differ, %zu lattice points differ\n",
              name, a.p.patches.size(), a.p.virtual_seeds, face_sets_differ, lattice_differ);
  EXPECT_EQ(face_sets_differ, 0) << name;
  EXPECT_EQ(lattice_differ, 0u) << name;
}

TEST(Remesh, ReorderAttackGivesTheSamePatchesAndLattices) {
  // The whole chain (coverage rounds with their virtual seeds included: bunny adds some) after the attack.
  expect_reorder_invariant(sphere(4000), "sphere");
  for (const char* name : {"spot.obj", "bunny-libigl.off"}) {
    const std::string path = shared(name);
    if (!path.empty()) expect_reorder_invariant(load_mesh(path).mesh, name);
  }
}

// ---- stability under small seed moves ---------------------------------------------------------------------------

// Each seed moved by `percent` % of the diagonal in a random tangent direction, projected back onto the surface.
std::vector<geo::SurfacePoint> moved(const Mesh& m, const std::vector<geo::SurfacePoint>& s, double percent,
                                     std::uint64_t seed) {
  Rng rng(seed);
  const double r = 0.01 * percent * bbox_diagonal(m);
  std::vector<geo::SurfacePoint> out;
  for (const auto& p : s) {
    const Vec3 x = geo::position(m, p), n = face_normal_area(m, p.face).normalized();
    Vec3 u = n.cross(std::abs(n.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0)).normalized();
    const Vec3 w = n.cross(u);
    const double th = 2 * M_PI * rng.uniform();
    out.push_back(geo::closest_surface_point(m, x + r * (std::cos(th) * u + std::sin(th) * w)));
  }
  return out;
}

// RMS over patches with the same seed triple in both runs, in % of the diagonal.
struct Motion {
  double rms = 0, median_patch = 0;
  int matched = 0;
};
Motion lattice_motion(const Remeshed& a, const Remeshed& b) {
  std::map<std::array<int, 3>, int> of;
  for (std::size_t i = 0; i < b.r.size(); ++i) of[b.r[i].seeds] = static_cast<int>(i);
  const double diag = bbox_diagonal(a.m);
  double sum = 0;
  std::size_t cnt = 0;
  std::vector<double> per;
  Motion mo;
  for (const auto& R : a.r) {
    auto it = of.find(R.seeds);
    if (it == of.end()) continue;
    const auto& S = b.r[it->second];
    double ps = 0;
    for (std::size_t v = 0; v < R.mesh.nv(); ++v) ps += (R.mesh.V[v] - S.mesh.V[v]).squaredNorm();
    sum += ps;
    cnt += R.mesh.nv();
    per.push_back(100 * std::sqrt(ps / R.mesh.nv()) / diag);
    ++mo.matched;
  }
  if (cnt == 0) return mo;
  std::sort(per.begin(), per.end());
  mo.rms = 100 * std::sqrt(sum / cnt) / diag;
  mo.median_patch = per[per.size() / 2];
  return mo;
}

TEST(Remesh, LatticeFollowsSmallSeedMoves) {
  const std::string path = shared("spot.obj");
  const Mesh m = path.empty() ? sphere(4000) : load_mesh(path).mesh;
  const Topology t = Topology::build(m);
  const auto seeds = seeds_of(m, t, 30);
  part::PartitionOptions po;
  po.max_virtual_rounds = 0;  // the same seed set in both runs
  const Remeshed a = run(m, seeds, 4, po);
  for (const double pct : {0.1, 0.2, 0.5}) {
    const Remeshed b = run(m, moved(m, seeds, pct, 99), 4, po);
    const Motion mo = lattice_motion(a, b);
    std::printf("seeds moved by %.1f %% diag: %d/%zu patches kept, lattice RMS motion %.3f %% diag (median patch %.3f)\n",
                pct, mo.matched, a.r.size(), mo.rms, mo.median_patch);
    // The lattice follows the face-level patch boundaries, so it moves by up to about one mesh edge when they
    // change (spot: mean edge 1.8 % of the diagonal), not across the patch (its side is ~25 %).
    EXPECT_GE(mo.matched, static_cast<int>(0.8 * a.r.size()));
    EXPECT_LT(mo.median_patch, 100 * mean_edge_length(m) / bbox_diagonal(m));
  }
}

}  // namespace
