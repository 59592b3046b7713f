// Cho–Prost–Jung method I (stages/cho): analytic checks on a centrally symmetric ellipsoid (whose centroid
// cannot move, so every remapped bin mean lands on its target to rounding), then invariants on real meshes:
// exact recovery without attack, after a similarity and after relabelling, the key's effect, unmarked meshes,
// the calibration, thread-count and vertex-order independence, and the input checks.
#include "cho/cho.hpp"

#include "../common/reorder.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "metrics/metrics.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace umbi;

namespace {

constexpr std::uint64_t kKey = 0x5eedC0DEull;

std::vector<std::uint8_t> random_payload(int n, std::uint64_t seed) {
  std::vector<std::uint8_t> p(n);
  Rng rng(seed);
  for (auto& b : p) b = static_cast<std::uint8_t>(rng.below(2));
  return p;
}

// Triaxial ellipsoid (3, 2, 1) on the geodesic sphere: centrally symmetric (v ↦ −v maps the mesh onto itself),
// with norms spread over [1, 3].
Mesh ellipsoid(int vertices = 6000) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::ellipsoid;
  o.vertices = vertices;
  return synthetic::make_surface(o);
}

// A shared real mesh, or an empty mesh when the collection is missing (the caller skips).
Mesh shared_mesh(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(UMBI_TEST_SHARED_DATA) / name;
  if (!std::filesystem::exists(p)) return {};
  return load_mesh(p.string()).mesh;
}

bool same_bytes(const Mesh& a, const Mesh& b) {
  if (a.nv() != b.nv() || a.F != b.F) return false;
  return std::memcmp(a.V.data(), b.V.data(), a.nv() * sizeof(Vec3)) == 0;
}

Mesh reverse_vertices(const Mesh& m) {
  const int n = static_cast<int>(m.nv());
  Mesh r;
  r.V.assign(m.V.rbegin(), m.V.rend());
  r.F = m.F;
  for (Face& f : r.F)
    for (int& v : f) v = n - 1 - v;
  return r;
}

}  // namespace

TEST(Cho, BinPermutationIsAKeyedPermutation) {
  const std::vector<int> p = cho::bin_permutation(kKey, 64);
  std::vector<int> s = p;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 64; ++i) EXPECT_EQ(s[i], i);
  EXPECT_EQ(p, cho::bin_permutation(kKey, 64));
  const std::vector<int> q = cho::bin_permutation(kKey + 1, 64);
  int same = 0;
  for (int i = 0; i < 64; ++i) same += p[i] == q[i];
  EXPECT_LT(same, 8);  // a random pair of permutations shares ~1 fixed point
}

TEST(Cho, CentroidOfSymmetricSurfaceIsItsCentreUnderAnyOrder) {
  Mesh e = ellipsoid(3000);
  const Vec3 t(0.7, -1.3, 2.1);
  for (Vec3& v : e.V) v += t;
  const Vec3 c = cho::surface_centroid(e);
  EXPECT_LT((c - t).norm(), 1e-12);
  // Exactly the same bits after relabelling vertices and faces and rotating the corners.
  const Vec3 c2 = cho::surface_centroid(umbi::testing::reorder(e, 11).mesh);
  EXPECT_EQ(c.x(), c2.x());
  EXPECT_EQ(c.y(), c2.y());
  EXPECT_EQ(c.z(), c2.z());
}

// The histogram mapping ρ̃' = ρ̃^k brings each bin mean exactly to its target 1/2 ± α when the centroid does
// not move: a centrally symmetric mesh stays symmetric under radial, bin-wise moves, so one pass is exact.
// (More passes would only chase rounding: the geodesic sphere has many vertices at exactly equal norms, some
// exactly on bin edges, and a 1e-16 centroid shift moves such ties across an edge.)
TEST(Cho, EllipsoidBinMeansLandOnTheirTargets) {
  const Mesh e = ellipsoid();
  const auto payload = random_payload(32, 1);
  cho::ChoOptions o;
  o.bins = 32;
  o.strength = 0.06;
  o.iterations = 1;
  const cho::ChoDetection before = cho::detect(e, kKey, o);
  const Mesh w = cho::embed(e, kKey, payload, o);
  EXPECT_LT(cho::surface_centroid(w).norm(), 1e-12);
  const cho::ChoDetection d = cho::detect(w, kKey, o);
  EXPECT_EQ(d.bits, payload);
  int remapped = 0;
  for (int j = 0; j < o.bins; ++j) {
    SCOPED_TRACE(j);
    ASSERT_GT(d.bin_counts[j], 0);
    EXPECT_EQ(d.bin_counts[j], before.bin_counts[j]);  // no vertex leaves its bin
    const double target = payload[j] ? 0.5 + o.strength : 0.5 - o.strength;
    const bool met_before = payload[j] ? before.bin_means[j] >= target : before.bin_means[j] <= target;
    if (met_before) {
      EXPECT_NEAR(d.bin_means[j], before.bin_means[j], 1e-12);  // untouched (up to the 1e-16 centroid shift)
    } else {
      ++remapped;
      EXPECT_NEAR(d.bin_means[j], target, 1e-9);
      EXPECT_TRUE(payload[j] ? d.bin_means[j] >= target - 1e-12 : d.bin_means[j] <= target + 1e-12);
    }
  }
  EXPECT_GT(remapped, o.bins / 2);
}

TEST(Cho, MovesAreRadialAndKeepTheNormRange) {
  const Mesh e = ellipsoid(4000);
  cho::ChoOptions o;
  o.iterations = 1;
  const Mesh w = cho::embed(e, kKey, random_payload(o.bins, 2), o);
  ASSERT_EQ(w.nv(), e.nv());
  EXPECT_EQ(w.F, e.F);
  const Vec3 c = cho::surface_centroid(e);
  std::size_t imin = 0, imax = 0, moved = 0;
  for (std::size_t i = 0; i < e.nv(); ++i) {
    const Vec3 a = e.V[i] - c, b = w.V[i] - c;
    if (a.norm() < (e.V[imin] - c).norm()) imin = i;
    if (a.norm() > (e.V[imax] - c).norm()) imax = i;
    if (a != b) ++moved;
    EXPECT_LT(a.cross(b).norm(), 1e-12 * a.norm() * b.norm());  // along the ray from the centroid
    EXPECT_GT(a.dot(b), 0.0);
  }
  EXPECT_GT(moved, e.nv() / 2);
  // The vertices at ρ_min and ρ_max anchor the bin layout and are never moved.
  EXPECT_EQ(w.V[imin], e.V[imin]);
  EXPECT_EQ(w.V[imax], e.V[imax]);
}

TEST(Cho, RecoversPayloadOnRealMeshes) {
  for (const char* name : {"hand-small.off", "spot.obj", "max-planck-remesh10k.obj"}) {
    SCOPED_TRACE(name);
    const Mesh m = shared_mesh(name);
    if (m.empty()) GTEST_SKIP() << "no shared data at " << UMBI_TEST_SHARED_DATA;
    const auto payload = random_payload(64, 3);
    cho::ChoOptions o;
    const Mesh w = cho::embed(m, kKey, payload, o);
    ASSERT_EQ(w.nv(), m.nv());
    EXPECT_EQ(w.F, m.F);
    const cho::ChoDetection d = cho::detect(w, kKey, o);
    EXPECT_EQ(d.bits, payload);
    // The iterations leave each bin mean close to its target about the final centroid.
    double worst = 0;
    for (int j = 0; j < o.bins; ++j)
      if (d.bin_counts[j] > 0)
        worst = std::max(worst, payload[j] ? 0.5 + o.strength - d.bin_means[j] : d.bin_means[j] - 0.5 + o.strength);
    EXPECT_LT(worst, 0.01) << "largest shortfall from the target 1/2 ± α";
  }
}

TEST(Cho, SurvivesSimilarityTransform) {
  const Mesh m = shared_mesh("spot.obj");
  if (m.empty()) GTEST_SKIP() << "no shared data";
  const auto payload = random_payload(64, 4);
  const cho::ChoOptions o;
  const Mesh w = cho::embed(m, kKey, payload, o);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vec3(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  Mesh a = w;
  for (Vec3& v : a.V) v = 3.7 * (R * v) + Vec3(-5.0, 12.0, 0.25);
  const cho::ChoDetection d0 = cho::detect(w, kKey, o), d = cho::detect(a, kKey, o);
  EXPECT_EQ(d.bits, payload);
  for (int j = 0; j < o.bins; ++j) EXPECT_NEAR(d.bin_means[j], d0.bin_means[j], 1e-6);
}

TEST(Cho, IndependentOfVertexAndFaceOrder) {
  const Mesh m = shared_mesh("hand-small.off");
  if (m.empty()) GTEST_SKIP() << "no shared data";
  const auto payload = random_payload(64, 5);
  const cho::ChoOptions o;
  const Mesh w = cho::embed(m, kKey, payload, o);
  // Reversed vertex order (faces reindexed): recovered, and the embedding commutes with the relabelling.
  const Mesh r = reverse_vertices(m);
  const Mesh wr = cho::embed(r, kKey, payload, o);
  EXPECT_EQ(cho::detect(reverse_vertices(w), kKey, o).bits, payload);
  EXPECT_TRUE(same_bytes(wr, reverse_vertices(w)));
  // A random relabelling of vertices, faces and corners: bit-identical positions per vertex, identical means.
  const umbi::testing::Reordered q = umbi::testing::reorder(m, 99);
  const Mesh wq = cho::embed(q.mesh, kKey, payload, o);
  for (std::size_t v = 0; v < m.nv(); ++v) ASSERT_EQ(wq.V[q.vmap[v]], w.V[v]) << "vertex " << v;
  EXPECT_EQ(cho::detect(wq, kKey, o).bin_means, cho::detect(w, kKey, o).bin_means);
}

TEST(Cho, WrongKeyAndUnmarkedMeshReadNoise) {
  const Mesh m = shared_mesh("max-planck-remesh10k.obj");
  if (m.empty()) GTEST_SKIP() << "no shared data";
  const auto payload = random_payload(64, 6);
  const cho::ChoOptions o;
  const Mesh w = cho::embed(m, kKey, payload, o);
  ASSERT_EQ(cho::bit_error_rate(payload, cho::detect(w, kKey, o).bits), 0.0);
  double sum = 0;
  for (std::uint64_t k = 1; k <= 4; ++k) {
    const double ber = cho::bit_error_rate(payload, cho::detect(w, kKey + k, o).bits);
    EXPECT_GE(ber, 0.3) << "wrong key " << k;
    EXPECT_LE(ber, 0.7) << "wrong key " << k;
    sum += ber;
  }
  EXPECT_NEAR(sum / 4, 0.5, 0.12);
  // The unmarked mesh against random payloads.
  sum = 0;
  for (std::uint64_t s = 10; s < 14; ++s) {
    const double ber = cho::bit_error_rate(random_payload(64, s), cho::detect(m, kKey, o).bits);
    EXPECT_GE(ber, 0.3);
    EXPECT_LE(ber, 0.7);
    sum += ber;
  }
  EXPECT_NEAR(sum / 4, 0.5, 0.12);
}

TEST(Cho, CalibrationHitsTargetMrms) {
  const Mesh m = shared_mesh("spot.obj");
  if (m.empty()) GTEST_SKIP() << "no shared data";
  const auto payload = random_payload(64, 7);
  cho::CalibrationOptions c;
  c.distance.min_samples = 60000;  // keeps the test fast; the estimate is stable well below that
  const cho::ChoCalibration cal = cho::calibrate_strength(m, kKey, payload, 0.05, {}, c);
  EXPECT_LE(cal.evaluations, c.max_evaluations);
  EXPECT_NEAR(cal.mrms_percent, 0.05, 0.005);  // within 10 %
  EXPECT_GT(cal.strength, 0.0);
  EXPECT_LT(cal.strength, 0.49);
  // The reported MRMS is that of the mesh the returned α gives, and its payload reads back.
  cho::ChoOptions o;
  o.strength = cal.strength;
  const Mesh w = cho::embed(m, kKey, payload, o);
  EXPECT_DOUBLE_EQ(metrics::surface_distance(m, w, c.distance).rms_diag, cal.mrms_percent);
  EXPECT_EQ(cho::detect(w, kKey, o).bits, payload);
  // A larger target needs a larger α.
  const cho::ChoCalibration cal2 = cho::calibrate_strength(m, kKey, payload, 0.08, {}, c);
  EXPECT_GT(cal2.strength, cal.strength);
}

TEST(Cho, SameBytesAtAnyThreadCount) {
  const Mesh e = ellipsoid(5000);
  const auto payload = random_payload(64, 8);
  Mesh one;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = cho::embed(e, kKey, payload, {});
  }
  EXPECT_TRUE(same_bytes(one, cho::embed(e, kKey, payload, {})));
}

TEST(Cho, RejectsBadInput) {
  const Mesh e = ellipsoid(500);
  const auto payload = random_payload(64, 9);
  cho::ChoOptions o;
  EXPECT_THROW(cho::embed(e, kKey, random_payload(63, 9), o), std::invalid_argument);
  auto bad = payload;
  bad[5] = 2;
  EXPECT_THROW(cho::embed(e, kKey, bad, o), std::invalid_argument);
  o.strength = 0.5;
  EXPECT_THROW(cho::embed(e, kKey, payload, o), std::invalid_argument);
  o = {};
  o.iterations = 0;
  EXPECT_THROW(cho::embed(e, kKey, payload, o), std::invalid_argument);
  o = {};
  o.bins = 0;
  EXPECT_THROW(cho::detect(e, kKey, o), std::invalid_argument);
  EXPECT_THROW(cho::embed(Mesh{}, kKey, payload, {}), std::invalid_argument);
  // All vertices at one point: no area (no centroid) and no norm range.
  Mesh point = e;
  for (Vec3& v : point.V) v = Vec3(1, 2, 3);
  EXPECT_THROW(cho::detect(point, kKey, {}), std::invalid_argument);
  EXPECT_THROW(cho::calibrate_strength(e, kKey, payload, 0.0), std::invalid_argument);
  EXPECT_THROW(cho::bit_error_rate({1, 0}, {1}), std::invalid_argument);
}
