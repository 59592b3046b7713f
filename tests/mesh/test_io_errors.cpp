// Broken files: every one must be refused with a MeshLoadError whose message names the file and the
// specific reason, and OpenMesh must not print to the console on the way.
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "test_util.hpp"

#include <OpenMesh/Core/System/omstream.hh>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <cstring>
#include <string>
#include <vector>

namespace umbi {
namespace {

std::string random_bytes(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng.below(256));
  return s;
}

template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Binary little-endian PLY of a tetrahedron; `cut` bytes are removed from the end.
std::string tetra_ply(std::size_t cut, float first_x = 0.0f, int face_size = 3) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[4][3] = {{first_x, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& p : v)
    for (float c : p) put(s, c);
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    put(s, static_cast<unsigned char>(face_size));
    for (int k = 0; k < face_size; ++k) put(s, t[k]);
  }
  return s.substr(0, s.size() - cut);
}

std::string binary_stl(std::uint32_t announced, std::uint32_t written) {
  std::string s(80, ' ');
  put(s, announced);
  for (std::uint32_t i = 0; i < written; ++i) {
    const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, static_cast<float>(i)};
    for (float c : tri) put(s, c);
    put(s, static_cast<std::uint16_t>(0));
  }
  return s;
}

const char* kTetraVerts = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

struct BrokenFile {
  std::string name, bytes, reason;  // reason: a substring the message must contain
};

std::vector<BrokenFile> corpus() {
  const std::string t = kTetraVerts;
  std::string garbage_text = random_bytes(400, 7);
  garbage_text[0] = 'O';  // starts innocently, then random bytes
  return {
      {"garbage.off", garbage_text, "not a text OFF file"},
      {"garbage.obj", random_bytes(300, 8), "not a text OBJ file"},
      {"garbage.ply", random_bytes(300, 9), "not a PLY file"},
      {"garbage.stl", random_bytes(60, 10), "not an STL file"},
      {"empty.off", "", "file is empty"},
      {"comments.off", "# nothing here\n\n  # still nothing\n", "no OFF header"},
      {"notoff.off", "FOO\n4 4 0\n" + t, "not an OFF file"},
      {"binary.off", "OFF BINARY\n", "binary OFF is not supported"},
      {"truncated.off", "OFF\n100 2 0\n0 0 0\n1 0 0\n0 1 0\n", "truncated: header announces 100 vertices, file ends after 3"},
      {"truncfaces.off", "OFF\n4 4 0\n" + t + "3 0 2 1\n3 0 1 3\n", "truncated: header announces 4 faces, file ends after 2"},
      {"toofewverts.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n", "expected a vertex count, found '0.5'"},
      {"extrafaces.off", "OFF\n4 1 0\n" + t + "3 0 2 1\n3 0 1 3\n", "header lies"},
      {"badcount.off", "OFF\nfour 1 0\n", "are not valid vertex/face counts"},
      {"nan.off", "OFF\n4 1 0\n0 0 0\nnan 0 0\n0 1 0\n0 0 1\n3 0 1 2\n", "vertex 1 (line 4) has a non-finite coordinate (nan)"},
      {"inf.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 -inf 0\n0 0 1\n3 0 1 2\n", "vertex 2 (line 5) has a non-finite coordinate (-inf)"},
      {"inf.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n", "vertex 1 (line 2) has a non-finite coordinate (inf)"},
      {"word.off", "OFF\n4 1 0\n0 0 0\n1 abc 0\n0 1 0\n0 0 1\n3 0 1 2\n", "'abc' is not a number"},
      {"shortvertex.off", "OFF\n4 1 0\n0 0 0\n1 0\n0 1 0\n0 0 1\n3 0 1 2\n", "expected 3 coordinates, found 2"},
      {"nofaces.off", "OFF\n4 0 0\n" + t, "file holds no faces"},
      {"nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "file holds no faces"},
      {"novertices.obj", "# only a comment\ng group\n", "file holds no vertices"},
      {"range.off", "OFF\n4 2 0\n" + t + "3 0 2 1\n3 0 1 7\n", "face 1 (line 8): vertex index 7 out of range (the file has 4 vertices)"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 2\nf 1 2 9\n", "face 1 (line 5): vertex index 9 out of range"},
      {"relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "relative vertex index -4 out of range"},
      {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "vertex index 0 is invalid"},
      {"twoverts.off", "OFF\n4 2 0\n" + t + "3 0 2 1\n2 0 1\n", "face 1 (line 8) has 2 vertices; a face needs at least 3"},
      {"twoverts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "has 2 vertices; a face needs at least 3"},
      {"shortface.off", "OFF\n4 1 0\n" + t + "4 0 1 2\n", "announces 4 vertices but lists 3"},
      {"allrepeated.off", "OFF\n4 1 0\n" + t + "4 1 1 1 1\n", "1 distinct vertices and cannot be triangulated"},
      {"selftouch.off", "OFF\n4 1 0\n" + t + "5 0 1 2 0 3\n", "touches itself"},
      {"collinear.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "all 1 faces are degenerate"},
      {"truncated.ply", tetra_ply(20), "truncated or malformed binary_little_endian PLY: header announces 4 vertices and 4 faces"},
      {"header.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4\n", "no 'end_header'"},
      {"nan.ply", tetra_ply(0, std::nanf("")), "vertex 0 has a non-finite coordinate (nan)"},
      {"twoverts.ply", tetra_ply(0, 0.0f, 2), "has 2 vertices; a face needs at least 3"},
      {"truncated.stl", binary_stl(10, 3), "truncated or corrupt binary STL: header announces 10 triangles"},
      {"solidheader.stl", "solid" + binary_stl(10, 3).substr(5), "truncated or corrupt binary STL: header announces 10 triangles"},
      {"noend.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "truncated: ASCII STL without 'endsolid'"},
      {"emptybin.stl", binary_stl(0, 0), "file holds no faces"},
      {"mesh.xyz", "OFF\n", "unknown mesh file extension '.xyz'"},
      {"noextension", "OFF\n", "unknown mesh file extension '(none)'"},
  };
}

TEST(MeshLoadErrors, EveryBrokenFileIsRefusedWithItsReason) {
  test::TempDir dir;
  const auto files = corpus();
  ASSERT_GE(files.size(), 12u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.name);
    const std::string path = dir.write(f.name, f.bytes);
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    bool threw = false;
    try {
      (void)load_mesh(path);
    } catch (const MeshLoadError& e) {
      threw = true;
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;  // "<path>: <reason>"
      EXPECT_NE(what.find(f.name), std::string::npos) << what;
      EXPECT_NE(e.reason().find(f.reason), std::string::npos) << "message: " << what << "\nexpected: " << f.reason;
      EXPECT_EQ(e.path(), path);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
    const std::string err = testing::internal::GetCapturedStderr();
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_TRUE(threw) << "no error for " << f.name;
    EXPECT_EQ(err, "") << "console chatter on stderr";
    EXPECT_EQ(out, "") << "console chatter on stdout";
  }
}

TEST(MeshLoadErrors, MissingPathAndDirectory) {
  test::TempDir dir;
  const std::string missing = dir.path("does-not-exist.off");
  try {
    (void)load_mesh(missing);
    ADD_FAILURE() << "no error";
  } catch (const MeshLoadError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open file: no such file");
  }
  const std::string folder = dir.path("folder.obj");
  std::filesystem::create_directories(folder);
  try {
    (void)load_mesh(folder);
    ADD_FAILURE() << "no error";
  } catch (const MeshLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

// The loader's state is per call: a failing file does not poison the next load (OpenMesh's readers are
// shared singletons), and the console streams are restored.
TEST(MeshLoadErrors, FailureLeavesNoStateBehind) {
  test::TempDir dir;
  const std::string bad = dir.write("bad.ply", tetra_ply(20));
  const std::string good = dir.write("good.ply", tetra_ply(0));
  EXPECT_THROW((void)load_mesh(bad), MeshLoadError);
  EXPECT_TRUE(::omerr().is_enabled());  // muted only during the read
  EXPECT_TRUE(::omlog().is_enabled());
  const auto lm = load_mesh(good);
  EXPECT_EQ(lm.report.faces, 4u);
  EXPECT_TRUE(lm.report.closed);
  EXPECT_FALSE(lm.report.inward);
}

// OpenMesh's PLY reader keeps header state in a shared singleton: concurrent loads (the engine runs cells
// in parallel) must still each get their own file's content.
TEST(MeshLoadErrors, ConcurrentLoadsAreIndependent) {
  test::TempDir dir;
  const std::string good = dir.write("good.ply", tetra_ply(0));
  const std::string bad = dir.write("bad.ply", tetra_ply(20));
  const std::string off = dir.write("t.off", std::string("OFF\n4 4 0\n") + kTetraVerts + "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::uint64_t expected = fingerprint(load_mesh(good).mesh);
  std::atomic<int> wrong{0}, errors{0};
  auto work = [&](int id) {
    for (int i = 0; i < 100; ++i) {
      try {
        if (fingerprint(load_mesh(good).mesh) != expected) ++wrong;
        if (load_mesh(off).report.faces != 4) ++wrong;
      } catch (...) {
        ++wrong;
      }
      try {
        (void)load_mesh(bad);
        ++wrong;
      } catch (const MeshLoadError& e) {
        if (std::string(e.what()).find("truncated") != std::string::npos) ++errors;
      }
    }
    (void)id;
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(errors.load(), 200);
}

}  // namespace
}  // namespace umbi
