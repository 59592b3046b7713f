// What the loader detects and repairs, on small hand-built files with known answers.
#include "mesh/io.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace umbi {
namespace {

// Unit cube, vertex index = x + 2y + 4z, six quads counter-clockwise seen from outside.
const char* kCubeVerts = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
const char* kCubeQuads[6] = {"4 0 2 3 1\n", "4 4 5 7 6\n", "4 0 1 5 4\n", "4 2 6 7 3\n", "4 0 4 6 2\n", "4 1 3 7 5\n"};
// Tetrahedron (0,0,0), e_x, e_y, e_z with outward faces.
const char* kTetraVerts = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
const char* kTetraFaces = "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

std::string cube_off(int quads = 6, bool reversed = false) {
  std::string s = "OFF\n8 " + std::to_string(quads) + " 0\n" + kCubeVerts;
  for (int q = 0; q < quads; ++q) {
    std::string f = kCubeQuads[q];
    if (reversed) {  // "4 a b c d" → "4 d c b a"
      const std::string body = f.substr(2, f.size() - 3);
      std::string r;
      for (auto it = body.rbegin(); it != body.rend(); ++it) r += *it;
      f = "4 " + r + "\n";
    }
    s += f;
  }
  return s;
}

bool has_warning(const LoadReport& r, const std::string& what) {
  return std::any_of(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) { return w.find(what) != std::string::npos; });
}

TEST(MeshLoadDetect, ClosedCubeOfQuads) {
  test::TempDir dir;
  const auto lm = load_mesh(dir.write("cube.off", cube_off()));
  const auto& r = lm.report;
  EXPECT_EQ(r.format, "off");
  EXPECT_EQ(r.file_vertices, 8u);
  EXPECT_EQ(r.file_faces, 6u);
  EXPECT_EQ(r.vertices, 8u);
  EXPECT_EQ(r.faces, 12u);
  EXPECT_EQ(r.polygons_triangulated, 6u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.euler, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundary_loops, 0);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_FALSE(r.inward);
  EXPECT_DOUBLE_EQ(r.signed_volume, 1.0);
  EXPECT_DOUBLE_EQ(surface_area(lm.mesh), 6.0);
  EXPECT_DOUBLE_EQ(r.bbox_diagonal, std::sqrt(3.0));
  // The only warning is the triangulation.
  ASSERT_EQ(r.warnings.size(), 1u) << format_report(r);
  EXPECT_TRUE(has_warning(r, "6 polygons"));
}

TEST(MeshLoadDetect, OpenCubeHasOneBoundaryLoop) {
  test::TempDir dir;
  const auto r = load_mesh(dir.write("open.off", cube_off(5))).report;
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.boundary_loops, 1);
  EXPECT_EQ(r.boundary_edges, 4u);
  EXPECT_EQ(r.euler, 1);  // 8 − 17 + 10
  EXPECT_EQ(r.genus, 0);
  EXPECT_FALSE(r.inward);  // volume sign is meaningless on an open surface: never flipped
  EXPECT_FALSE(r.flipped);
  EXPECT_TRUE(has_warning(r, "1 boundary loops (4 boundary edges)"));
}

TEST(MeshLoadDetect, InwardCubeIsFlippedAndReported) {
  test::TempDir dir;
  const std::string path = dir.write("inward.off", cube_off(6, true));
  const auto fixed = load_mesh(path);
  EXPECT_TRUE(fixed.report.inward);
  EXPECT_TRUE(fixed.report.flipped);
  EXPECT_DOUBLE_EQ(fixed.report.signed_volume, -1.0);  // as read
  EXPECT_DOUBLE_EQ(signed_volume(fixed.mesh), 1.0);     // as returned
  EXPECT_TRUE(has_warning(fixed.report, "inward"));
  EXPECT_NE(format_report(fixed.report).find("(inward, flipped)"), std::string::npos);

  LoadOptions keep;
  keep.fix_orientation = false;
  const auto raw = load_mesh(path, keep);
  EXPECT_TRUE(raw.report.inward);
  EXPECT_FALSE(raw.report.flipped);
  EXPECT_DOUBLE_EQ(signed_volume(raw.mesh), -1.0);
}

TEST(MeshLoadDetect, DuplicateVerticesCountedAndOptionallyMerged) {
  test::TempDir dir;
  // Vertex 4 repeats vertex 0 and replaces it in one face: the surface is cut open along two edges.
  const std::string path = dir.write("dup.off", std::string("OFF\n5 4 0\n") + kTetraVerts + "0 0 0\n" +
                                                    "3 0 2 1\n3 4 1 3\n3 0 3 2\n3 1 2 3\n");
  const auto kept = load_mesh(path);
  EXPECT_EQ(kept.report.duplicate_vertices, 1u);
  EXPECT_EQ(kept.report.duplicates_merged, 0u);
  EXPECT_EQ(kept.report.vertices, 5u);
  EXPECT_FALSE(kept.report.closed);
  EXPECT_EQ(kept.report.boundary_edges, 4u);
  EXPECT_EQ(kept.report.boundary_loops, 1);

  LoadOptions merge;
  merge.merge_duplicate_vertices = true;
  const auto merged = load_mesh(path, merge);
  EXPECT_EQ(merged.report.duplicate_vertices, 1u);
  EXPECT_EQ(merged.report.duplicates_merged, 1u);
  EXPECT_EQ(merged.report.vertices, 4u);
  EXPECT_TRUE(merged.report.closed);
  EXPECT_EQ(merged.report.euler, 2);
}

TEST(MeshLoadDetect, DegenerateFacesDroppedAndCounted) {
  test::TempDir dir;
  // A repeated index and an exactly zero-area sliver (vertex 4 is the midpoint of edge 0–1).
  const auto lm = load_mesh(dir.write("degen.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0.5 0 0\n"
                                                   "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 2 2\nf 1 5 2\n"));
  const auto& r = lm.report;
  EXPECT_EQ(r.format, "obj");
  EXPECT_EQ(r.file_faces, 6u);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(r.faces, 4u);
  EXPECT_EQ(r.unreferenced_removed, 1u);  // the sliver's midpoint is used by nothing else
  EXPECT_EQ(r.vertices, 4u);
  EXPECT_TRUE(r.closed);
  for (std::size_t f = 0; f < lm.mesh.nf(); ++f) EXPECT_GT(face_area(lm.mesh, f), 0.0);
  EXPECT_TRUE(has_warning(r, "2 degenerate faces"));
}

TEST(MeshLoadDetect, NonManifoldEdge) {
  test::TempDir dir;
  // Three triangles on edge 0–1.
  const auto r = load_mesh(dir.write("fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -0.5 0.8\n0.5 -0.5 -0.8\n"
                                                "3 0 1 2\n3 1 0 3\n3 0 1 4\n")).report;
  EXPECT_EQ(r.nonmanifold_edges, 1u);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(r.inward);
  EXPECT_TRUE(has_warning(r, "1 non-manifold edges"));
}

TEST(MeshLoadDetect, NonManifoldVertexOfTwoTouchingTetrahedra) {
  test::TempDir dir;
  // Tetrahedron A and its point reflection B (faces reversed to stay outward) share only vertex 0.
  const auto r = load_mesh(dir.write("pinch.off", std::string("OFF\n7 8 0\n") + kTetraVerts + "-1 0 0\n0 -1 0\n0 0 -1\n" +
                                                      kTetraFaces + "3 0 4 5\n3 0 6 4\n3 0 5 6\n3 4 6 5\n")).report;
  EXPECT_EQ(r.nonmanifold_vertices, 1u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_EQ(r.components, 1);  // connected through the pinch vertex
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.misoriented_edges, 0u);
  EXPECT_NEAR(r.signed_volume, 2.0 / 6.0, 1e-15);
  EXPECT_FALSE(r.flipped);
  EXPECT_TRUE(has_warning(r, "1 non-manifold vertices"));
}

TEST(MeshLoadDetect, TwoComponents) {
  test::TempDir dir;
  const auto r = load_mesh(dir.write("two.off", std::string("OFF\n8 8 0\n") + kTetraVerts + "3 0 0\n4 0 0\n3 1 0\n3 0 1\n" +
                                                    kTetraFaces + "3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n")).report;
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.euler, 4);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.nonmanifold_vertices, 0u);
  EXPECT_TRUE(has_warning(r, "2 connected components"));
}

TEST(MeshLoadDetect, UnreferencedVerticesRemovedOrKept) {
  test::TempDir dir;
  const std::string path =
      dir.write("unref.off", std::string("OFF\n7 4 0\n") + "5 5 5\n" + kTetraVerts + "6 6 6\n7 7 7\n" +
                                 "3 1 3 2\n3 1 2 4\n3 1 4 3\n3 2 3 4\n");
  const auto dropped = load_mesh(path);
  EXPECT_EQ(dropped.report.file_vertices, 7u);
  EXPECT_EQ(dropped.report.unreferenced_removed, 3u);
  EXPECT_EQ(dropped.report.vertices, 4u);
  EXPECT_EQ(dropped.mesh.V[0], Vec3(0, 0, 0));  // order of the kept vertices is preserved
  EXPECT_EQ(dropped.mesh.V[3], Vec3(0, 0, 1));
  EXPECT_EQ(dropped.report.bbox_diagonal, std::sqrt(3.0));
  EXPECT_EQ(dropped.report.euler, 2);

  LoadOptions keep;
  keep.drop_unreferenced = false;
  const auto kept = load_mesh(path, keep);
  EXPECT_EQ(kept.report.unreferenced_removed, 0u);
  EXPECT_EQ(kept.report.vertices, 7u);
  EXPECT_EQ(kept.report.euler, 2);  // χ counts referenced vertices only
  EXPECT_TRUE(has_warning(kept.report, "3 unreferenced vertices kept"));
}

TEST(MeshLoadDetect, NonConvexPolygonIsEarClipped) {
  test::TempDir dir;
  // An L of area 3 in the plane z = 0, counter-clockwise seen from +z, listed from a corner that does not
  // see the whole polygon: a fan from the first vertex would fold over.
  const auto lm = load_mesh(dir.write("ell.obj", "v 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nf 1 2 3 4 5 6\n"));
  EXPECT_EQ(lm.report.polygons_triangulated, 1u);
  ASSERT_EQ(lm.report.faces, 4u);
  double area = 0;
  for (std::size_t f = 0; f < lm.mesh.nf(); ++f) {
    const Vec3 n = face_normal_area(lm.mesh, f);
    EXPECT_GT(n.z(), 0.0) << "triangle " << f << " folds over";
    area += face_area(lm.mesh, f);
  }
  EXPECT_DOUBLE_EQ(area, 3.0);
  EXPECT_EQ(lm.report.boundary_loops, 1);
  EXPECT_EQ(lm.report.boundary_edges, 6u);
}

TEST(MeshLoadDetect, PolygonWithFlatCornerLeavesNoHole) {
  test::TempDir dir;
  // A 2 × 1 rectangle listed with the midpoint of its bottom edge: a fan from (0,0) would start with the
  // zero-area triangle (0,0) (1,0) (2,0) and orphan the midpoint.
  const auto lm = load_mesh(dir.write("flat.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n2 0 0\n2 1 0\n0 1 0\n5 0 1 2 3 4\n"));
  EXPECT_EQ(lm.report.faces, 3u);
  EXPECT_EQ(lm.report.degenerate_faces, 0u);
  EXPECT_EQ(lm.report.vertices, 5u);
  EXPECT_EQ(lm.report.boundary_edges, 5u);
  EXPECT_EQ(lm.report.boundary_loops, 1);
  double area = 0;
  for (std::size_t f = 0; f < lm.mesh.nf(); ++f) {
    EXPECT_GT(face_normal_area(lm.mesh, f).z(), 0.0);
    area += face_area(lm.mesh, f);
  }
  EXPECT_DOUBLE_EQ(area, 2.0);
}

TEST(MeshLoadDetect, ObjIndexFormsAndCollapsedRepeats) {
  test::TempDir dir;
  // v/vt/vn and negative (relative) references, a quad with a consecutive repeat that is really a triangle.
  const auto lm = load_mesh(dir.write("forms.obj", "mtllib x.mtl\no tetra\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                                   "vt 0 0\nvn 0 0 1\nusemtl m\ns off\n"
                                                   "f 1/1/1 3/1/1 2/1/1\nf -4//1 -3//1 -1//1\nf 1/1 4/1 4/1 3/1\nf 2 3 4\n"
                                                   "l 1 2\n"));
  const auto& m = lm.mesh;
  ASSERT_EQ(m.nf(), 4u);
  EXPECT_EQ(m.F[0], (Face{0, 2, 1}));
  EXPECT_EQ(m.F[1], (Face{0, 1, 3}));
  EXPECT_EQ(m.F[2], (Face{0, 3, 2}));
  EXPECT_EQ(m.F[3], (Face{1, 2, 3}));
  EXPECT_TRUE(lm.report.closed);
  EXPECT_EQ(lm.report.polygons_triangulated, 0u);
  EXPECT_EQ(lm.report.degenerate_faces, 0u);
  EXPECT_TRUE(has_warning(lm.report, "consecutive repeated"));
  EXPECT_TRUE(has_warning(lm.report, "line/point elements"));
}

TEST(MeshLoadDetect, InconsistentOrientationIsNeverFlipped) {
  test::TempDir dir;
  const auto r = load_mesh(dir.write("mis.off", std::string("OFF\n4 4 0\n") + kTetraVerts + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 3 2\n")).report;
  EXPECT_EQ(r.misoriented_edges, 3u);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.inward);
  EXPECT_FALSE(r.flipped);
  EXPECT_TRUE(has_warning(r, "disagree on orientation"));
}

TEST(MeshLoadDetect, OffVariantsAndComments) {
  test::TempDir dir;
  // COFF with colour columns, counts on the header line, comments and CRLF line ends.
  const auto lm = load_mesh(dir.write("c.off", "COFF 4 4 0 # counts here\r\n# comment\r\n0 0 0 255 0 0 255\r\n1 0 0 0 255 0 255\r\n"
                                               "0 1 0 0 0 255 255\r\n0 0 1 9 9 9 255\r\n"
                                               "3 0 2 1 1 0 0\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n\r\n# end\r\n"));
  EXPECT_EQ(lm.report.faces, 4u);
  EXPECT_TRUE(lm.report.closed);
  EXPECT_DOUBLE_EQ(lm.report.signed_volume, 1.0 / 6.0);
}

TEST(MeshLoadDetect, AsciiAndBinaryStl) {
  test::TempDir dir;
  std::string a = "solid t\n";
  const char* tri[4][3] = {{"0 0 0", "0 1 0", "1 0 0"}, {"0 0 0", "1 0 0", "0 0 1"}, {"0 0 0", "0 0 1", "0 1 0"}, {"1 0 0", "0 1 0", "0 0 1"}};
  for (const auto& t : tri) {
    a += " facet normal 0 0 0\n  outer loop\n";
    for (const char* v : t) a += std::string("   vertex ") + v + "\n";
    a += "  endloop\n endfacet\n";
  }
  // A fifth triangle whose corners weld together: OpenMesh drops it, we count it as degenerate.
  a += " facet normal 0 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 0\n   vertex 1 0 0\n  endloop\n endfacet\n";
  a += "endsolid t\n";
  const auto lm = load_mesh(dir.write("t.stl", a));
  EXPECT_EQ(lm.report.format, "stl");
  EXPECT_EQ(lm.report.file_faces, 5u);
  EXPECT_EQ(lm.report.degenerate_faces, 1u);
  EXPECT_EQ(lm.report.faces, 4u);
  EXPECT_EQ(lm.report.vertices, 4u);  // STL corners welded by position
  EXPECT_TRUE(lm.report.closed);
  EXPECT_DOUBLE_EQ(lm.report.signed_volume, 1.0 / 6.0);

  const std::string bin = dir.path("t_bin.stl");
  save_mesh(bin, lm.mesh);
  const auto lb = load_mesh(bin);
  EXPECT_EQ(lb.report.faces, 4u);
  EXPECT_TRUE(lb.report.closed);
  EXPECT_DOUBLE_EQ(lb.report.signed_volume, 1.0 / 6.0);
}

TEST(MeshLoadDetect, DuplicateFacesCounted) {
  test::TempDir dir;
  // The tetrahedron plus its first face again, once reversed: 1 duplicate face, and the three edges of that
  // face now carry three faces each.
  const auto r = load_mesh(dir.write("dupface.off", std::string("OFF\n4 5 0\n") + kTetraVerts + kTetraFaces + "3 1 2 0\n")).report;
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(r.faces, 5u);
  EXPECT_EQ(r.nonmanifold_edges, 3u);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(has_warning(r, "1 duplicate faces"));
}

TEST(MeshLoadDetect, PlyWithDoubleCoordinatesWarnsAboutFloatRounding) {
  test::TempDir dir;
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  s += std::string("0.1 0 0\n1 0 0\n0 1 0\n0 0 1\n") + kTetraFaces;
  const auto lm = load_mesh(dir.write("d.ply", s));
  EXPECT_EQ(lm.report.faces, 4u);
  EXPECT_EQ(lm.mesh.V[0].x(), static_cast<double>(0.1f));
  EXPECT_TRUE(has_warning(lm.report, "rounds them to float32"));
}

TEST(MeshLoadDetect, FormatReportMentionsEverything) {
  test::TempDir dir;
  const auto r = load_mesh(dir.write("open.off", cube_off(5))).report;
  const std::string s = format_report(r);
  EXPECT_NE(s.find("open.off (off)"), std::string::npos) << s;
  EXPECT_NE(s.find("8 vertices, 5 faces"), std::string::npos) << s;
  EXPECT_NE(s.find("8 vertices, 10 triangles"), std::string::npos) << s;
  EXPECT_NE(s.find("open, 1 component, 1 boundary loop, chi = 1, genus 0"), std::string::npos) << s;
  EXPECT_NE(s.find("- open surface"), std::string::npos) << s;
}

}  // namespace
}  // namespace umbi
