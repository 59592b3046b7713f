// Triplet embedding and blind reading of one regular patch (§8.4) on an analytic bumpy surface: exact
// recovery, invariance to similarity transforms, chance-level reading with a wrong rotation / key / no mark,
// normal-only displacement, and distortion growing with the strength.
#include "mesh/random.hpp"
#include "remesh/remesh.hpp"
#include "spectral/spectral.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>

using namespace umbi;
using namespace umbi::spectral;

namespace {

constexpr int kLevel = 5;  // 561 vertices, 1024 triangles
constexpr int kBits = 64;
constexpr std::uint64_t kKey = 0x5eed5eedULL;

// A random similarity p ↦ s·R·p + t (R from a normalised random quaternion; s ∈ [0.5, 3]).
struct Similarity {
  Eigen::Matrix3d R;
  double s;
  Vec3 t;
  Vec3 operator()(const Vec3& p) const { return s * (R * p) + t; }
};
Similarity random_similarity(Rng& rng) {
  Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  q.normalize();
  return {q.toRotationMatrix(), rng.uniform(0.5, 3.0), Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5))};
}

// regular_triangle(kLevel) on z = 0.05·sin(7x)·cos(5y) + 0.1·(x² + y²) over the equilateral triangle of side 1,
// then moved by a similarity.
Mesh bumpy_patch(const Similarity& g) {
  Mesh m = remesh::regular_triangle(kLevel);
  const Eigen::Vector2d c0(0, 0), c1(1, 0), c2(0.5, std::sqrt(3.0) / 2);
  for (Vec3& p : m.V) {
    const Eigen::Vector2d q = (1 - p.x() - p.y()) * c0 + p.x() * c1 + p.y() * c2;
    const double z = 0.05 * std::sin(7 * q.x()) * std::cos(5 * q.y()) + 0.1 * (q.x() * q.x() + q.y() * q.y());
    p = g(Vec3(q.x(), q.y(), z));
  }
  return m;
}

std::vector<std::uint8_t> random_payload(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint8_t> b(kBits);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng.next() >> 63);
  return b;
}

Mesh with_points(const Mesh& m, std::vector<Vec3> V) {
  Mesh out = m;
  out.V = std::move(V);
  return out;
}

// Triplet-level BER: every triplet's bit against the payload bit it carries.
double triplet_ber(const TripletReading& r, const BitLayout& l, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> expected(l.bit_of.size());
  for (std::size_t j = 0; j < expected.size(); ++j) expected[j] = payload[l.bit_of[j]];
  return bit_error_rate(r.bits, expected);
}

double rms_displacement(const Mesh& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (std::size_t v = 0; v < a.nv(); ++v) s += (a.V[v] - b[v]).squaredNorm();
  return std::sqrt(s / static_cast<double>(a.nv()));
}

EmbedOptions options(int normal_iterations, double strength = 0.5, int rotation = 0) {
  EmbedOptions o;
  o.first = 20;
  o.count = 200;
  o.strength = strength;
  o.normal_iterations = normal_iterations;
  o.rotation = rotation;
  return o;
}

}  // namespace

class EmbedModes : public ::testing::TestWithParam<int> {};  // normal_iterations

TEST_P(EmbedModes, RecoversPayloadAndSurvivesSimilarity) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(mix_seed(7, static_cast<std::uint64_t>(GetParam())));
  for (int trial = 0; trial < 3; ++trial) {
    const Mesh patch = bumpy_patch(random_similarity(rng));
    const auto payload = random_payload(100 + trial);
    const int rotation = trial;  // also exercises the lattice rotations
    const Mesh marked = with_points(patch, embed(*basis, patch, payload, layout, options(GetParam(), 0.5, rotation)));
    const TripletReading r = read(*basis, marked, layout, rotation);
    EXPECT_EQ(triplet_ber(r, layout, payload), 0.0) << "trial " << trial;
    const PatchVote v = vote(r, layout, kBits);
    EXPECT_EQ(bit_error_rate(v.bits, payload), 0.0);
    EXPECT_GT(v.agreement, 0.999);  // every repetition agrees
    // The margin is met (not just the sign): |soft| ≥ strength, up to the frame's drift.
    for (double s : r.soft) EXPECT_GT(std::abs(s), 0.49);
    // Rotation, translation, uniform scale of the marked patch: identical bits.
    const Similarity g = random_similarity(rng);
    Mesh moved = marked;
    for (Vec3& p : moved.V) p = g(p);
    const TripletReading r2 = read(*basis, moved, layout, rotation);
    EXPECT_EQ(r2.bits, r.bits);
    for (std::size_t j = 0; j < r.soft.size(); ++j) EXPECT_NEAR(r2.soft[j], r.soft[j], 1e-6);
    // Reading the rotated vertex order in rotation 0 is the same as reading in `rotation`.
    const auto perm = rotate_lattice(kLevel, rotation);
    Mesh relabelled = marked;
    for (std::size_t k = 0; k < perm.size(); ++k) relabelled.V[k] = marked.V[perm[k]];
    EXPECT_EQ(read(*basis, relabelled, layout, 0).bits, r.bits);
  }
}

INSTANTIATE_TEST_SUITE_P(NormalIterations, EmbedModes, ::testing::Values(0, 8));

// A wrong lattice rotation or key reads chance. Not exactly independent bits: eigenvectors of the lattice's 1D
// symmetry classes are rotation-invariant, so a wrong rotation reads their triplets in a frame turned by ±120°,
// which correlates with the true bit for some patches — hence the per-patch band and the mean over patches.
TEST(Embed, WrongRotationOrKeyReadsChance) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  const BitLayout wrong = bit_layout(kKey + 1, 20, 200, kBits);
  Rng rng(11);
  double sum = 0;
  int cases = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Mesh patch = bumpy_patch(random_similarity(rng));
    const auto payload = random_payload(5 + trial);
    const Mesh marked = with_points(patch, embed(*basis, patch, payload, layout, options(8)));
    ASSERT_EQ(bit_error_rate(vote(read(*basis, marked, layout, 0), layout, kBits).bits, payload), 0.0);
    for (int rot : {1, 2}) {
      const double ber = bit_error_rate(vote(read(*basis, marked, layout, rot), layout, kBits).bits, payload);
      EXPECT_GT(ber, 0.25) << "trial " << trial << ", rotation " << rot;
      EXPECT_LT(ber, 0.75) << "trial " << trial << ", rotation " << rot;
      sum += ber;
      ++cases;
    }
    const double ber = bit_error_rate(vote(read(*basis, marked, wrong, 0), wrong, kBits).bits, payload);
    EXPECT_GT(ber, 0.3) << "trial " << trial;
    EXPECT_LT(ber, 0.7) << "trial " << trial;
  }
  EXPECT_GT(sum / cases, 0.4);
  EXPECT_LT(sum / cases, 0.6);
}

TEST(Embed, UnmarkedPatchReadsChance) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(12);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const PatchVote v = vote(read(*basis, patch, layout, 0), layout, kBits);
  const double ber = bit_error_rate(v.bits, random_payload(99));
  EXPECT_GT(ber, 0.3);
  EXPECT_LT(ber, 0.7);
  EXPECT_LT(v.agreement, 0.8);  // unmarked repetitions disagree
}

TEST(Embed, NormalModeMovesAlongVertexNormals) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(13);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const auto payload = random_payload(6);
  for (int rotation : {0, 1}) {
    const auto out = embed(*basis, patch, payload, layout, options(8, 0.5, rotation));
    const auto n = vertex_normals(patch);
    int moved = 0;
    for (std::size_t v = 0; v < patch.nv(); ++v) {
      const Vec3 d = out[v] - patch.V[v];
      if (d.norm() < 1e-10 * bbox_diagonal(patch)) continue;  // rounding only (corner 0 is held: frame constraint)
      ++moved;
      EXPECT_LT(d.normalized().cross(n[v]).norm(), 1e-9) << "vertex " << v;
    }
    EXPECT_GT(moved, static_cast<int>(patch.nv()) / 2);
    // The free 3D mode does move tangentially.
    const auto free = embed(*basis, patch, payload, layout, options(0, 0.5, rotation));
    double tangential = 0;
    for (std::size_t v = 0; v < patch.nv(); ++v) tangential = std::max(tangential, (free[v] - patch.V[v]).cross(n[v]).norm());
    EXPECT_GT(tangential, 1e-6);
  }
}

TEST(Embed, DistortionGrowsWithStrength) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(14);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const auto payload = random_payload(7);
  for (int iterations : {0, 8}) {
    double prev = 0;
    for (double s : {0.2, 0.5, 0.9}) {
      const auto out = embed(*basis, patch, payload, layout, options(iterations, s));
      const double rms = rms_displacement(patch, out);
      EXPECT_GT(rms, prev) << "strength " << s << ", iterations " << iterations;
      prev = rms;
      EXPECT_EQ(triplet_ber(read(*basis, with_points(patch, out), layout, 0), layout, payload), 0.0)
          << "strength " << s << ", iterations " << iterations;
    }
  }
}

TEST(Embed, DeterministicAndNormalizedLaplacianWorks) {
  const auto basis = basis_for_level(kLevel, 220, Laplacian::kNormalized);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(15);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const auto payload = random_payload(8);
  const auto a = embed(*basis, patch, payload, layout, options(8));
  const auto b = embed(*basis, patch, payload, layout, options(8));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(triplet_ber(read(*basis, with_points(patch, a), layout, 0), layout, payload), 0.0);
}

TEST(Embed, RejectsInconsistentInputs) {
  const auto basis = basis_for_level(kLevel, 220);
  const BitLayout layout = bit_layout(kKey, 20, 200, kBits);
  Rng rng(16);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const auto payload = random_payload(9);
  EXPECT_THROW(embed(*basis, patch, payload, layout, options(8, 0.0)), std::invalid_argument);
  EXPECT_THROW(embed(*basis, patch, payload, layout, options(8, 1.5)), std::invalid_argument);
  EmbedOptions o = options(8);
  o.count = 150;
  EXPECT_THROW(embed(*basis, patch, payload, layout, o), std::invalid_argument);
  EXPECT_THROW(embed(*basis, patch, std::vector<std::uint8_t>(10, 1), layout, options(8)), std::invalid_argument);
  const BitLayout too_far = bit_layout(kKey, 100, 200, kBits);  // needs 300 eigenvectors, basis has 220
  EXPECT_THROW(read(*basis, patch, too_far, 0), std::invalid_argument);
  Mesh small = remesh::regular_triangle(4);
  EXPECT_THROW(read(*basis, small, layout, 0), std::invalid_argument);
}

TEST(Frame, AxesOrthonormalAndEquivariant) {
  Rng rng(17);
  const Mesh patch = bumpy_patch(random_similarity(rng));
  const PatchFrame f = patch_frame(patch, 0);
  EXPECT_LT((f.axes * f.axes.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-12);  // right-handed: y = z × x
  // z along the mean face normal; x towards corner 0.
  Vec3 nsum = Vec3::Zero();
  for (std::size_t k = 0; k < patch.nf(); ++k) nsum += face_normal_area(patch, k);
  EXPECT_GT(f.axes.row(2).dot(nsum.transpose()), 0);
  EXPECT_GT(f.axes.row(0).dot((patch.V[0] - f.origin).transpose()), 0);
  EXPECT_NEAR(f.axes.row(1).dot((patch.V[0] - f.origin).transpose()), 0, 1e-12);
  // Under a similarity the local coordinates only scale.
  const Similarity g = random_similarity(rng);
  Mesh moved = patch;
  for (Vec3& p : moved.V) p = g(p);
  const PatchFrame h = patch_frame(moved, 0);
  for (std::size_t v = 0; v < patch.nv(); v += 37)
    EXPECT_LT((h.axes * (moved.V[v] - h.origin) - g.s * (f.axes * (patch.V[v] - f.origin))).norm(), 1e-9 * g.s);
  // A flipped orientation flips z (and y), x stays.
  Mesh flipped = patch;
  flip_orientation(flipped);
  const PatchFrame ff = patch_frame(flipped, 0);
  EXPECT_LT((ff.axes.row(2) + f.axes.row(2)).norm(), 1e-12);
  EXPECT_LT((ff.axes.row(0) - f.axes.row(0)).norm(), 1e-12);
}

TEST(Frame, DegenerateCornerThrows) {
  Mesh m = remesh::regular_triangle(2);
  for (Vec3& p : m.V) p = Vec3::Zero();
  EXPECT_THROW(patch_frame(m, 0), std::runtime_error);
}
