// Topology invariants: Euler characteristic and genus of closed surfaces whose answer is known.
#include "mesh/io.hpp"
#include "mesh/topology.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

namespace umbi {
namespace {

Mesh tetrahedron() {
  return {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
}
Mesh octahedron() {
  Mesh m;
  m.V = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  // Faces (±x, ±y, ±z) ordered counter-clockwise from outside.
  m.F = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}
Mesh cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.V.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.F.push_back({f[0], f[1], f[2]});
    m.F.push_back({f[0], f[2], f[3]});
  }
  return m;
}

void expect_sphere(const Mesh& m, const char* name) {
  SCOPED_TRACE(name);
  const Topology t = Topology::build(m);
  const auto s = summarize_topology(m, t);
  EXPECT_EQ(static_cast<long>(m.nv()) - static_cast<long>(t.num_edges()) + static_cast<long>(m.nf()), 2);
  EXPECT_EQ(s.euler_characteristic, 2);
  EXPECT_EQ(s.genus, 0);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(2 * t.num_edges(), 3 * m.nf());  // closed triangle mesh: every edge has two faces
  EXPECT_EQ(t.nonmanifold_edges, 0u);
  EXPECT_GT(signed_volume(m), 0.0);
}

TEST(Topology, EulerCharacteristicOfSpheres) {
  expect_sphere(tetrahedron(), "tetrahedron");
  expect_sphere(octahedron(), "octahedron");
  expect_sphere(cube(), "cube");
  EXPECT_DOUBLE_EQ(signed_volume(octahedron()), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(signed_volume(cube()), 1.0);
}

TEST(Topology, TorusGridHasEulerZeroGenusOne) {
  for (auto [n, m] : {std::pair{3, 3}, std::pair{8, 5}, std::pair{40, 17}}) {
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(m));
    const Mesh t = test::torus_grid(n, m);
    const Topology top = Topology::build(t);
    const auto s = summarize_topology(t, top);
    EXPECT_EQ(s.euler_characteristic, 0);
    EXPECT_EQ(s.genus, 1);
    EXPECT_EQ(s.boundary_loops, 0);
    EXPECT_EQ(top.num_edges(), static_cast<std::size_t>(3 * n * m));
    for (int v = 0; v < static_cast<int>(t.nv()); ++v) EXPECT_EQ(top.valence(v), 6);
    EXPECT_GT(signed_volume(t), 0.0);  // outward faces
  }
}

// The loader's report agrees with the invariants, through a file of quads.
TEST(Topology, LoaderReportsTorusOfQuads) {
  test::TempDir dir;
  const Mesh t = test::torus_grid(16, 9);
  std::string obj;
  for (const auto& v : t.V) obj += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (std::size_t f = 0; f < t.nf(); f += 2)  // the two triangles (a b c), (a c d) of each quad
    obj += "f " + std::to_string(t.F[f][0] + 1) + " " + std::to_string(t.F[f][1] + 1) + " " + std::to_string(t.F[f][2] + 1) +
           " " + std::to_string(t.F[f + 1][2] + 1) + "\n";
  const auto r = load_mesh(dir.write("torus.obj", obj)).report;
  EXPECT_EQ(r.polygons_triangulated, t.nf() / 2);
  EXPECT_EQ(r.faces, t.nf());
  EXPECT_EQ(r.euler, 0);
  EXPECT_EQ(r.genus, 1);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_FALSE(r.inward);
}

}  // namespace
}  // namespace umbi
