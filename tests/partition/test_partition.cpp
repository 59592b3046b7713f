// Partition into curved triangles (§8.3.2) and regular remeshing (§8.3.3).
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "mesh/topology.hpp"
#include "metrics/bvh.hpp"
#include "partition/harmonic.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include "../common/reorder.hpp"
#include "../common/shared_data.hpp"
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <set>
#include <string>

namespace {

using namespace umbi;
namespace geo = umbi::geodesic;
namespace syn = umbi::synthetic;
namespace part = umbi::partition;

struct Case {
  Mesh m;
  Topology t;
  std::vector<geo::SurfacePoint> seeds;
  part::Partition p;
  double seconds = 0;
};

Case run(Mesh m, int k, const part::PartitionOptions& o = {}) {
  Case c;
  c.m = std::move(m);
  c.t = Topology::build(c.m);
  const auto t0 = std::chrono::steady_clock::now();
  c.seeds = geo::farthest_point_samples(c.m, c.t, k, geo::vertex_point(c.m, c.t, 0));
  c.p = part::partition(c.m, c.t, c.seeds, o);
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

Mesh surface(syn::Shape s, int nv) {
  syn::SurfaceOptions o;
  o.shape = s;
  o.vertices = nv;
  o.sampling = syn::Sampling::jittered;
  return syn::make_surface(o);
}

std::string shared(const std::string& name) { return umbi::testing::shared_mesh(name); }

// Every face in exactly one patch; counts of non-disk and non-bijective patches.
struct Check {
  int non_disk = 0, non_bijective = 0, unassigned = 0;
  int remnants = 0;  // patches farther from one of their seeds than they are wide (PartitionOptions::drop_remnants)
};
Check check(const Case& c) {
  Check k;
  for (const auto& P : c.p.patches) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int f : P.faces)
      for (int v : c.m.F[f]) { lo = lo.cwiseMin(c.m.V[v]); hi = hi.cwiseMax(c.m.V[v]); }
    double reach = 0;
    for (int s : P.seeds) {
      const Vec3 x = geo::position(c.m, c.p.seeds[s]);
      double r = 1e300;
      for (int f : P.faces)
        for (int v : c.m.F[f]) r = std::min(r, (c.m.V[v] - x).norm());
      reach = std::max(reach, r);
    }
    k.remnants += reach > (hi - lo).norm();
  }
  std::vector<int> count(c.m.nf(), 0);
  for (std::size_t i = 0; i < c.p.patches.size(); ++i) {
    const auto& P = c.p.patches[i];
    for (int f : P.faces) {
      ++count[f];
      EXPECT_EQ(c.p.face_patch[f], static_cast<int>(i));
    }
    k.non_disk += !part::patch_topology(c.m, P.faces).disk();
    k.non_bijective += !P.bijective;
  }
  for (int x : count) {
    EXPECT_LE(x, 1);
    k.unassigned += x == 0;
  }
  return k;
}

void report(const char* name, const Case& c, const Check& k) {
  double ang = 0, area = 0;
  for (const auto& P : c.p.patches) {
    ang = std::max(ang, P.angle_distortion);
    area = std::max(area, P.area_distortion);
  }
  std::printf("%-22s nv=%zu k=%zu virtual=%d patches=%zu failed=%d uncovered=%d unassigned=%d non_disk=%d "
              "non_bijective=%d max_angle=%.3f max_area=%.3f  %.2fs\n",
              name, c.m.nv(), c.seeds.size(), c.p.virtual_seeds, c.p.patches.size(), c.p.failed_patches,
              c.p.uncovered_faces, k.unassigned, k.non_disk, k.non_bijective, ang, area, c.seconds);
}

TEST(Harmonic, PlanarDiskMapsToScaledIdentity) {
  // A flat disk of radius ρ: the identity / ρ is harmonic and sends the boundary to the unit circle, so the
  // harmonic map is within the boundary's arc-length discretisation of it (up to a rotation): |uv| ≈ |p| / ρ.
  syn::SurfaceOptions so;
  so.shape = syn::Shape::plane;
  so.vertices = 4000;
  so.sampling = syn::Sampling::regular;  // no obtuse triangles: the weight clamp is inactive
  const Mesh m = syn::make_surface(so);
  const double rho = 0.8;
  std::vector<int> faces;
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const Vec3 b = (m.V[m.F[f][0]] + m.V[m.F[f][1]] + m.V[m.F[f][2]]) / 3.0;
    if (b.head<2>().norm() < rho) faces.push_back(static_cast<int>(f));
  }
  const part::DiskMap d = part::harmonic_disk_map(m, faces);
  ASSERT_TRUE(d.ok) << d.reason;
  EXPECT_EQ(d.boundary_loops, 1);
  EXPECT_EQ(d.flipped, 0);
  // Boundary vertices sit within an edge of the circle |p| = ρ (the cut is jagged) and go exactly to |uv| = 1,
  // so the radial error is bounded by a few edge lengths / ρ.
  const double h = mean_edge_length(m);
  double err = 0;
  for (std::size_t i = 0; i < d.vertices.size(); ++i)
    err = std::max(err, std::abs(d.uv[i].norm() - m.V[d.vertices[i]].head<2>().norm() / rho));
  std::printf("planar disk: max | |uv| - |p|/rho | = %.4f (h/rho = %.4f)\n", err, h / rho);
  EXPECT_LT(err, 2.0 * h / rho);
  const auto sv = part::face_singular_values(m, d);
  // Faces along the jagged cut (ears with three vertices on the circle) are slivers by construction; the
  // interior (two edge lengths inside the cut) must be nearly conformal: area-weighted σ1/σ2 and σ1σ2 ≈ 1.
  double ang = 0, area = 0, wsum = 0;
  for (std::size_t i = 0; i < sv.size(); ++i) {
    bool interior = true;
    for (int c = 0; c < 3; ++c) interior = interior && m.V[m.F[d.faces[i]][c]].head<2>().norm() < rho - 2 * h;
    if (!interior) continue;
    const double a = face_area(m, d.faces[i]);
    ang += a * sv[i].x() / sv[i].y();
    area += a * sv[i].x() * sv[i].y();
    wsum += a;
  }
  std::printf("planar disk interior: mean sigma1/sigma2 = %.4f, mean sigma1*sigma2 = %.4f\n", ang / wsum, area / wsum);
  EXPECT_LT(ang / wsum, 1.1);
  EXPECT_NEAR(area / wsum, 1.0, 0.2);
}

TEST(Harmonic, RejectsAHandle) {
  const Mesh m = surface(syn::Shape::torus, 2000);
  std::vector<int> all(m.nf());
  std::iota(all.begin(), all.end(), 0);
  const part::DiskMap d = part::harmonic_disk_map(m, all);
  EXPECT_FALSE(d.ok);
}

TEST(Partition, SphereEulerDisksBijective) {
  const int k = 20;
  const Case c = run(surface(syn::Shape::sphere, 10000), k);
  const Check ck = check(c);
  report("sphere", c, ck);
  EXPECT_EQ(c.p.virtual_seeds, 0);
  EXPECT_EQ(static_cast<int>(c.p.patches.size()), 2 * k - 4);
  EXPECT_EQ(ck.unassigned, 0);
  EXPECT_EQ(ck.non_disk, 0);
  EXPECT_EQ(ck.non_bijective, 0);
}

TEST(Partition, TorusEuler) {
  const int k = 30;
  const Case c = run(surface(syn::Shape::torus, 10000), k);
  const Check ck = check(c);
  report("torus", c, ck);
  EXPECT_EQ(static_cast<int>(c.p.seeds.size() * 2), static_cast<int>(c.p.patches.size()));  // 2k − 4 + 4g, g = 1
  EXPECT_EQ(ck.unassigned, 0);
  EXPECT_EQ(ck.non_disk, 0);
  EXPECT_EQ(ck.non_bijective, 0);
}

TEST(Partition, RealMeshesCoverageGenusBijectivity) {
  // Genus 0 (spot, bunny, max-planck, hand-small, fandisk, hand, armadillo, igea), 1 (rocker-arm), 4 (fertility);
  // stanford-bunny is the raw scan with 5 holes (coverage and bijectivity; Euler's count is for closed surfaces).
  // With horse (below), every mesh of the shared collection.
  struct M { const char* file; int k; bool closed = true; };
  const M list[] = {{"spot.obj", 30}, {"rocker-arm.obj", 30}, {"fertility.off", 60}, {"bunny-libigl.off", 30},
                    {"max-planck-decimated.obj", 30}, {"hand-small.off", 30}, {"fandisk.obj", 30},
                    {"max-planck-remesh10k.obj", 30}, {"hand.off", 30}, {"armadillo.obj", 30}, {"igea.off", 30},
                    {"stanford-bunny.obj", 30, false}};
  int done = 0;
  for (const M& mm : list) {
    const std::string path = shared(mm.file);
    if (path.empty()) continue;
    const Case c = run(load_mesh(path).mesh, mm.k);
    const Check ck = check(c);
    report(mm.file, c, ck);
    const TopologySummary ts = summarize_topology(c.m, c.t);
    std::printf("   genus=%d boundary_loops=%d components=%d euler_expected=%d\n", ts.genus, ts.boundary_loops,
                ts.components, static_cast<int>(2 * c.p.seeds.size()) - 4 + 4 * ts.genus);
    EXPECT_EQ(ck.unassigned, 0) << mm.file;
    EXPECT_EQ(c.p.unassigned_faces, 0) << mm.file;
    EXPECT_EQ(ck.non_bijective, 0) << mm.file;
    EXPECT_EQ(ck.remnants, 0) << mm.file;
    // Euler (2k − 4 + 4g curved triangles, k counting virtual seeds): exact where the Voronoi diagram is clean,
    // within 10 % where thin parts make junctions merge (measured: fertility 126 vs 136, hand-small 57 vs 62).
    const double expected = 2.0 * static_cast<double>(c.p.seeds.size()) - 4 + 4 * ts.genus;
    if (mm.closed) {
      EXPECT_NEAR(static_cast<double>(c.p.patches.size()), expected, 0.1 * expected) << mm.file;
    }
    // Curved triangles are topological disks (measured: at most 2 exceptions per mesh, merged pieces).
    EXPECT_LE(ck.non_disk, 2) << mm.file;
    ++done;
  }
  if (done == 0) GTEST_SKIP() << "shared meshes not found";
}

// PartitionOptions::min_claim_share drops the curved triangles whose claim is a sliver of their own circle patch,
// and only those: the same seeds with and without the rule. The coverage rounds still see the slivers' claims,
// so the virtual seeds are the same.
TEST(Partition, SliverClaimsAreDroppedAndOnlyThey) {
  const std::string path = shared("bunny-libigl.off");
  if (path.empty()) GTEST_SKIP() << "bunny-libigl.off not found";
  // Random vertices, unlike farthest points, leave near-cocircular quadruples (farthest points leave none here).
  Case a;
  a.m = load_mesh(path).mesh;
  a.t = Topology::build(a.m);
  Rng rng(2);
  for (int i = 0; i < 30; ++i) a.seeds.push_back(geo::vertex_point(a.m, a.t, static_cast<int>(rng.below(a.m.nv()))));
  part::PartitionOptions o;
  a.p = part::partition(a.m, a.t, a.seeds, o);
  o.min_claim_share = 0.025;
  const part::Partition b = part::partition(a.m, a.t, a.seeds, o);
  const auto area = [&](const std::vector<int>& faces) {
    double s = 0;
    for (int f : faces) s += face_area(a.m, f);
    return s;
  };
  // The claim's share of the circle patch (the circle map: `circle` beside a triangle map).
  const auto share = [&](const part::Patch& P) { return area(P.claimed) / area((P.triangle_map ? P.circle : P.disk).faces); };
  std::set<std::array<int, 3>> kept, before;
  for (const auto& P : a.p.patches) before.insert(P.seeds);
  for (const auto& P : b.patches) {
    kept.insert(P.seeds);
    EXPECT_GE(share(P), o.min_claim_share);
  }
  int small = 0;
  for (const auto& P : a.p.patches) {
    const double r = share(P);
    if (r >= 2 * o.min_claim_share) {
      EXPECT_TRUE(kept.count(P.seeds)) << "a claim of " << r << " of its circle was dropped";
    }
    if (r < o.min_claim_share) {
      ++small;
      EXPECT_FALSE(kept.count(P.seeds)) << "a sliver of " << r << " of its circle was kept";
    }
  }
  for (const auto& s : kept) EXPECT_TRUE(before.count(s)) << "the rule made a patch";
  std::printf("bunny-libigl, 30 random seeds (%zu with the virtual ones): %zu patches, %d of them slivers; with the "
              "rule %zu patches, %d dropped as slivers\n", a.p.seeds.size(), a.p.patches.size(), small,
              b.patches.size(), b.sliver_patches);
  EXPECT_GE(small, 1);  // a sliver that kept faces without the rule
  EXPECT_GE(b.sliver_patches, small);
  EXPECT_EQ(a.p.sliver_patches, 0);
  ASSERT_EQ(b.seeds.size(), a.p.seeds.size());
  for (std::size_t i = 0; i < a.p.seeds.size(); ++i) {
    EXPECT_EQ(b.seeds[i].face, a.p.seeds[i].face) << "seed " << i;
    EXPECT_EQ(b.seeds[i].barycentric, a.p.seeds[i].barycentric) << "seed " << i;
  }
  EXPECT_EQ(b.unassigned_faces, a.p.unassigned_faces);
}

TEST(Partition, HorseEveryHarmonicMapBijectiveAndFullCoverage) {
  const std::string path = shared("horse.off");
  if (path.empty()) GTEST_SKIP() << "horse.off not found";
  const Case c = run(load_mesh(path).mesh, 30);
  const Check ck = check(c);
  report("horse.off", c, ck);
  EXPECT_EQ(ck.non_bijective, 0);
  EXPECT_EQ(ck.unassigned, 0);
  EXPECT_EQ(c.p.unassigned_faces, 0);
}

// ---- reorder invariance -------------------------------------------------------------------------------------

using umbi::testing::Reordered;
using umbi::testing::reorder;

void expect_same_partition_after_reorder(const Mesh& m, int k, const char* name, part::PartitionOptions o = {}) {
  const Case a = run(m, k);
  const Reordered r = reorder(a.m, 12345);
  const Topology t2 = Topology::build(r.mesh);
  std::vector<geo::SurfacePoint> s2;
  for (const auto& s : a.p.seeds) {  // the same seeds (virtual ones included, so no round is re-decided)
    geo::SurfacePoint q;
    q.face = r.fmap[s.face];
    for (int c = 0; c < 3; ++c) q.barycentric[c] = s.barycentric[(c + r.rot[s.face]) % 3];
    s2.push_back(q);
  }
  o.max_virtual_rounds = 0;
  const part::Partition b = part::partition(r.mesh, t2, s2, o);
  part::Partition a0 = part::partition(a.m, a.t, a.p.seeds, o);
  ASSERT_EQ(a0.patches.size(), b.patches.size()) << name;
  int differ = 0;
  for (std::size_t f = 0; f < a.m.nf(); ++f) differ += a0.face_patch[f] != b.face_patch[r.fmap[f]];
  EXPECT_EQ(differ, 0) << name;
  // Bit-identical remeshed vertices (canonical lattice order), hence identical watermark carriers.
  const auto ra = remesh::remesh(a.m, a0), rb = remesh::remesh(r.mesh, b);
  std::size_t diff_v = 0;
  for (std::size_t i = 0; i < ra.size(); ++i)
    for (std::size_t v = 0; v < ra[i].mesh.nv(); ++v) diff_v += ra[i].mesh.V[v] != rb[i].mesh.V[v];
  EXPECT_EQ(diff_v, 0u) << name;
  std::printf("%s reorder: %zu patches, %d faces differ, %zu remeshed vertices differ\n", name, b.patches.size(),
              differ, diff_v);
}

TEST(Partition, ReorderGivesTheSamePartitionAndRemesh) {
  expect_same_partition_after_reorder(surface(syn::Shape::blob, 6000), 24, "blob");
  const std::string path = shared("spot.obj");
  if (!path.empty()) expect_same_partition_after_reorder(load_mesh(path).mesh, 30, "spot");
  // Circle maps cut at the geodesic circle, centred at the equidistant points (the rim points and pieces are
  // built from positions only).
  part::PartitionOptions clip;
  clip.clip_circles = true;
  clip.triangle_maps = false;
  expect_same_partition_after_reorder(surface(syn::Shape::blob, 6000), 24, "blob, clipped circles", clip);
}

// PartitionOptions::cover_radius_percent: farthest-point virtual seeds before the coverage rounds. On an
// elongated ellipsoid seeded at one end only: the given seeds come first and unchanged, virtual seeds fill the
// rest, every vertex ends within the radius of a seed, and the first virtual seed is the far tip — an
// extremity, which stays where it is when a given seed moves. (The ones after it are placed between the
// earlier ones, a chain along the axis here: moving a given seed by a few edges moved all of them, so the
// stability is that of the extremities, which is what the watermark's protrusions get.)
TEST(Partition, CoverRadiusVirtualSeedsReachEverywhereFromTheExtremities) {
  syn::SurfaceOptions so;
  so.shape = syn::Shape::ellipsoid;
  so.axes = Vec3(4.0, 1.0, 1.0);
  so.vertices = 6000;
  so.sampling = syn::Sampling::jittered;
  const Mesh m = syn::make_surface(so);
  const Topology t = Topology::build(m);
  std::vector<int> byx(m.nv());
  std::iota(byx.begin(), byx.end(), 0);
  std::sort(byx.begin(), byx.end(), [&](int a, int b) { return m.V[a].x() < m.V[b].x(); });
  const std::vector<geo::SurfacePoint> seeds = {geo::vertex_point(m, t, byx[0]), geo::vertex_point(m, t, byx[60]),
                                                geo::vertex_point(m, t, byx[120])};
  part::PartitionOptions o;
  o.cover_radius_percent = 25;
  const double radius = 0.25 * principal_diagonal(m), edge = mean_edge_length(m);
  const Vec3 tip = m.V[byx.back()];
  for (int moved : {120, 300}) {  // the third seed as given, then about three edges farther along the axis
    std::vector<geo::SurfacePoint> s = seeds;
    s[2] = geo::vertex_point(m, t, byx[moved]);
    const part::Partition p = part::partition(m, t, s, o);
    ASSERT_GE(p.seeds.size(), s.size() + 2);
    for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(geo::position(m, p.seeds[i]), geo::position(m, s[i]));
    EXPECT_EQ(p.virtual_seeds, static_cast<int>(p.seeds.size() - s.size()));
    const geo::GeodesicField f = geo::propagate(m, t, p.seeds);
    EXPECT_LE(*std::max_element(f.distance.begin(), f.distance.end()), radius * (1 + 1e-9));
    EXPECT_LE((geo::position(m, p.seeds[s.size()]) - tip).norm(), 2 * edge) << "third seed at x-rank " << moved;
    std::printf("cover 25 %%, third seed at x-rank %d: %d virtual seeds, %zu patches\n", moved, p.virtual_seeds,
                p.patches.size());
  }
}

// PartitionCache: circle patches of an earlier call are reused, the result is that of a fresh call (here after
// appending seeds, as remesh_to_tolerance does) — and the remnant rule leaves none behind.
TEST(Partition, CacheGivesTheSameResultAsAFreshCall) {
  const Case c = run(surface(syn::Shape::blob, 6000), 24);
  part::PartitionCache cache;
  const part::Partition first = part::partition(c.m, c.t, c.seeds, {}, cache);
  EXPECT_EQ(first.face_patch, c.p.face_patch);
  auto more = first.seeds;
  for (int v : {17, 1234, 4321}) more.push_back(geo::vertex_point(c.m, c.t, v));
  const part::Partition cached = part::partition(c.m, c.t, more, {}, cache);
  const part::Partition fresh = part::partition(c.m, c.t, more);
  EXPECT_EQ(cached.face_patch, fresh.face_patch);
  ASSERT_EQ(cached.patches.size(), fresh.patches.size());
  for (std::size_t i = 0; i < fresh.patches.size(); ++i) {
    EXPECT_EQ(cached.patches[i].seeds, fresh.patches[i].seeds);
    EXPECT_EQ(cached.patches[i].disk.uv, fresh.patches[i].disk.uv) << "patch " << i;
  }
  EXPECT_GT(fresh.patches.size(), first.patches.size());
  EXPECT_EQ(check(c).remnants, 0);
}

TEST(Partition, SameResultAtOneAndTwoThreads) {
  const Mesh m = surface(syn::Shape::blob, 6000);
  const Topology t = Topology::build(m);
  const auto seeds = geo::farthest_point_samples(m, t, 24, geo::vertex_point(m, t, 0));
  part::Partition a, b;
  std::vector<remesh::RemeshedPatch> ra, rb;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    a = part::partition(m, t, seeds);
    ra = remesh::remesh(m, a);
  }
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    b = part::partition(m, t, seeds);
    rb = remesh::remesh(m, b);
  }
  EXPECT_EQ(a.face_patch, b.face_patch);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].mesh.V, rb[i].mesh.V) << "patch " << i;
    EXPECT_EQ(ra[i].hausdorff, rb[i].hausdorff) << "patch " << i;
  }
}

// ---- remeshing ----------------------------------------------------------------------------------------------

TEST(Remesh, RegularTriangleCountsAndOrientation) {
  for (int L = 0; L <= 5; ++L) {
    const Mesh t = remesh::regular_triangle(L);
    const std::size_t n = (1u << L);
    EXPECT_EQ(t.nv(), (n + 1) * (n + 2) / 2);
    EXPECT_EQ(t.nf(), n * n);
    double area = 0;
    for (std::size_t f = 0; f < t.nf(); ++f) {
      const Vec3 nrm = face_normal_area(t, f);
      EXPECT_GT(nrm.z(), 0) << "L=" << L << " face " << f;
      area += face_area(t, f);
    }
    EXPECT_NEAR(area, 0.5, 1e-12);
    EXPECT_EQ(summarize_topology(t, Topology::build(t)).euler_characteristic, 1);
  }
  EXPECT_THROW(remesh::regular_triangle(-1), std::invalid_argument);
}

// Accuracy, merged sides, reorder through the attack and stability of the remesh: tests/remesh.

}  // namespace
