// Circle patches cut exactly at their geodesic circle (PartitionOptions::clip_circles,
// harmonic_clipped_disk_map): the rim is the circle, the map stays bijective, and the lattice drawn through the
// circle map follows the surface rather than its sampling.
#include "attacks/attacks.hpp"
#include "geodesic/geodesic.hpp"
#include "metrics/bvh.hpp"
#include "partition/partition.hpp"
#include "remesh/remesh.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>

#include "../common/shared_data.hpp"
#include "../common/surfaces.hpp"
#include "mesh/io.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace {

using namespace umbi;
namespace geo = umbi::geodesic;
namespace part = umbi::partition;

Mesh blob(int nv) { return umbi::testing::analytic_surface(synthetic::Shape::blob, nv); }

part::PartitionOptions circle_options(bool clip) {
  part::PartitionOptions o;
  o.triangle_maps = false;  // the lattice goes through the circle map (the watermark's setting)
  o.clip_circles = clip;
  o.max_virtual_rounds = 0;
  return o;
}

}  // namespace

TEST(ClippedCircles, RimOnTheUnitCircleAndEveryMapBijective) {
  const Mesh m = blob(6000);
  const Topology t = Topology::build(m);
  const auto seeds = geo::farthest_point_samples(m, t, 24, geo::vertex_point(m, t, 0));
  const part::Partition p = part::partition(m, t, seeds, circle_options(true));
  ASSERT_FALSE(p.patches.empty());
  int clipped = 0;
  for (const auto& P : p.patches) {
    const auto& d = P.circle;
    ASSERT_TRUE(d.ok);
    EXPECT_TRUE(d.bijective());
    if (d.edge_points.empty()) continue;
    ++clipped;
    for (std::size_t i = 0; i < d.vertices.size(); ++i) {
      if (d.vertices[i] < 0) {
        // A rim point: on its mesh edge, strictly between the inside vertex and the outside one, mapped onto the
        // unit circle.
        EXPECT_NEAR(d.uv[i].norm(), 1.0, 1e-9);
        EXPECT_GT(d.edge_points[i].t, 0.0);
        EXPECT_LE(d.edge_points[i].t, 1.0);
      } else {
        EXPECT_LT(d.uv[i].norm(), 1.0 - 1e-12) << "a mesh vertex on the rim";
      }
    }
  }
  // Every circle is cut (a patch keeps its unclipped map only when its ring is not clean).
  EXPECT_EQ(clipped, static_cast<int>(p.patches.size()));
}

TEST(ClippedCircles, LatticeFollowsTheSurfaceNotItsSampling) {
  // A midpoint subdivision moves no point of the surface. With the very same seeds (carried over by closest
  // point), the circle-map lattices of the coarse and the subdivided mesh should coincide; the whole faces
  // inside a circle change with the sampling, the circle itself does not.
  const Mesh m = blob(3000);
  const Topology t = Topology::build(m);
  const auto seeds = geo::farthest_point_samples(m, t, 12, geo::vertex_point(m, t, 0));
  attacks::SubdivisionOptions sd;
  sd.scheme = attacks::SubdivisionScheme::midpoint;
  const Mesh fine = attacks::subdivision(m, sd).mesh;
  const Topology tf = Topology::build(fine);
  const metrics::TriangleBVH bvh(fine);
  std::vector<geo::SurfacePoint> fs;
  for (const auto& s : seeds) {
    const auto h = bvh.closest(geo::position(m, s));
    fs.push_back({h.face, h.barycentric});
  }
  const double diag = bbox_diagonal(m);
  double motion[2] = {0, 0};
  for (int clip = 0; clip < 2; ++clip) {
    const auto o = circle_options(clip == 1);
    const part::Partition a = part::partition(m, t, seeds, o), b = part::partition(fine, tf, fs, o);
    remesh::RemeshOptions ro;
    ro.level = 4;
    ro.merge_shared_edges = ro.merge_corners = ro.hausdorff = false;
    const auto la = remesh::remesh(m, a, ro), lb = remesh::remesh(fine, b, ro);
    std::map<std::array<int, 3>, std::size_t> by_seeds;
    for (std::size_t k = 0; k < b.patches.size(); ++k) by_seeds[b.patches[k].seeds] = k;
    double ss = 0;
    std::size_t n = 0, matched = 0;
    for (std::size_t k = 0; k < a.patches.size(); ++k) {
      const auto it = by_seeds.find(a.patches[k].seeds);
      if (it == by_seeds.end()) continue;
      ++matched;
      for (std::size_t v = 0; v < la[k].mesh.nv(); ++v) ss += (la[k].mesh.V[v] - lb[it->second].mesh.V[v]).squaredNorm(), ++n;
    }
    EXPECT_GE(matched, a.patches.size() * 9 / 10);
    motion[clip] = 100 * std::sqrt(ss / std::max<std::size_t>(n, 1)) / diag;
  }
  std::printf("lattice motion after midpoint subdivision, %% of the diagonal: whole faces %.4f, clipped %.4f\n", motion[0], motion[1]);
  EXPECT_LT(motion[1], 0.5 * motion[0]);
}

TEST(ClippedCircles, NearlyEveryCircleIsCutOnCoarseRealMeshes) {
  // Coarse meshes, where circles wrap around thin parts (the inner loops are kept, only the outer rim is cut)
  // and the first vertex outside a circle can lie far beyond it (the geodesic front is run a few edges past R).
  int done = 0;
  for (const char* name : {"hand-small.off", "fertility.off", "bunny-libigl.off"}) {
    const std::string path = umbi::testing::shared_mesh(name);
    if (path.empty()) continue;
    const Mesh m = load_mesh(path).mesh;
    const Topology t = Topology::build(m);
    const auto seeds = geo::farthest_point_samples(m, t, 30, geo::vertex_point(m, t, 0));
    const part::Partition p = part::partition(m, t, seeds, circle_options(true));
    int clipped = 0, bijective = 0;
    for (const auto& P : p.patches) {
      clipped += !P.circle.edge_points.empty();
      bijective += P.circle.bijective();
    }
    std::printf("%s: %zu patches, %d circles cut, %d bijective\n", name, p.patches.size(), clipped, bijective);
    EXPECT_EQ(bijective, static_cast<int>(p.patches.size())) << name;
    EXPECT_GE(clipped, 0.9 * static_cast<double>(p.patches.size())) << name;
    ++done;
  }
  if (done == 0) GTEST_SKIP() << "shared meshes not found";
}
