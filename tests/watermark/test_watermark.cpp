#include "attacks/attacks.hpp"
#include "geodesic/geodesic.hpp"
#include "mesh/io.hpp"
#include "synthetic/synthetic.hpp"
#include "watermark/watermark.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sys/wait.h>
#include <unistd.h>

namespace umbi {
namespace {

// Seeds for tests of the transfer alone: farthest-point samples as umbilics (no detector involved).
std::vector<umbilics::Umbilic> farthest_seeds(const Mesh& m, const Topology& t, int k) {
  std::vector<umbilics::Umbilic> out;
  for (const auto& p : geodesic::farthest_point_samples(m, t, k, geodesic::vertex_point(m, t, 0))) {
    umbilics::Umbilic u;
    u.triangle = p.face;
    u.barycentric = p.barycentric;
    u.position = geodesic::position(m, p);
    out.push_back(u);
  }
  return out;
}

// Every lattice of s lifted radially by the factor 1 + eps (the sphere's normal direction).
std::vector<std::vector<Vec3>> lifted_lattices(const watermark::Synchronized& s, double eps) {
  std::vector<std::vector<Vec3>> marked;
  for (const auto& p : s.patches) {
    marked.push_back(p.mesh.V);
    for (auto& x : marked.back()) x *= 1 + eps;
  }
  return marked;
}

// The sphere partitioned between 12 farthest-point seeds at the given remesh level.
watermark::Synchronized sphere_partition(const Mesh& m, int level) {
  const Topology t = Topology::build(m);
  watermark::WatermarkOptions o;
  o.patches = watermark::Patches::kCurvedTriangles;
  o.level = level;
  return watermark::synchronize(m, t, farthest_seeds(m, t, 12), o);
}

Mesh sphere(int vertices) {
  synthetic::SurfaceOptions so;
  so.shape = synthetic::Shape::sphere;
  so.vertices = vertices;
  return synthetic::make_surface(so);
}

// Both transfers (least squares, the default, and interpolation at each vertex's uv), on a 4000-vertex sphere
// partitioned at level 4 between 12 farthest-point seeds.
class Transfer : public ::testing::TestWithParam<watermark::Transfer> {
 protected:
  void SetUp() override {
    o.patches = watermark::Patches::kCurvedTriangles;
    o.level = 4;
    s = watermark::synchronize(m, t, farthest_seeds(m, t, 12), o);
  }
  const Mesh m = sphere(4000);
  const Topology t = Topology::build(m);
  watermark::WatermarkOptions o;
  watermark::Synchronized s;
};
INSTANTIATE_TEST_SUITE_P(Modes, Transfer, ::testing::Values(watermark::Transfer::kLeastSquares, watermark::Transfer::kInterpolate));

TEST_P(Transfer, UnchangedLatticeMovesNothing) {
  std::vector<std::vector<Vec3>> marked;
  for (const auto& p : s.patches) marked.push_back(p.mesh.V);
  const auto out = watermark::transfer(m, s, marked, o.level, GetParam());
  ASSERT_EQ(out.size(), m.nv());
  for (std::size_t v = 0; v < m.nv(); ++v) EXPECT_EQ(out[v], m.V[v]) << v;
}

// A radial lift of every lattice by ε (the sphere's normal direction): the transfer moves the covered vertices
// along their normals by ≈ ε (least squares: shrunk a little by the ridge term; interpolation: twice that where
// two patches' triangles overlap, which a guarded mark avoids by vanishing on the sides), never tangentially.
TEST_P(Transfer, RadialLiftIsReproducedAlongNormals) {
  const double eps = 1e-3;
  const auto marked = lifted_lattices(s, eps);
  const auto out = watermark::transfer(m, s, marked, o.level, GetParam());
  std::vector<double> rel;
  for (std::size_t v = 0; v < m.nv(); ++v) {
    const Vec3 d = out[v] - m.V[v];
    const Vec3 n = m.V[v].normalized();
    // Along the mesh's vertex normal, which is within ~0.3° of the exact radial direction at 4k vertices.
    EXPECT_LT((d - d.dot(n) * n).norm(), 1e-2 * eps) << v;
    rel.push_back(std::abs(d.dot(n) - eps) / eps);
  }
  std::sort(rel.begin(), rel.end());
  const double median = rel[rel.size() / 2], p80 = rel[rel.size() * 8 / 10], p90 = rel[rel.size() * 9 / 10];
  std::printf("radial lift: relative error median %.4f, 80th percentile %.4f, 90th %.4f\n", median, p80, p90);
  // Most vertices carry the lift; those outside every lattice (slivers between the circle-map triangles)
  // are not moved at all, which the tail shows (measured: median 0.034, 90th percentile 0.47).
  EXPECT_LT(median, 0.1);
  EXPECT_LT(p80, 0.35);
}

// A mesh finer than its lattices (4000 vertices, level 3: 45 points a patch): each lattice point pins only the
// three vertices of its face. The plain least-squares fit leaves every other vertex where it was, so a smooth
// lift of the lattices becomes a field of spikes; the thin-plate term (WatermarkOptions::transfer_bending)
// makes the unpinned vertices follow their neighbours.
TEST(TransferBending, UnpinnedVerticesFollowTheLatticeOnAFinerMesh) {
  const Mesh m = sphere(4000);
  const int level = 3;
  const auto s = sphere_partition(m, level);
  const double eps = 1e-3;
  const auto marked = lifted_lattices(s, eps);
  auto quantiles = [&](double bending) {
    const auto out = watermark::transfer(m, s, marked, level, watermark::Transfer::kLeastSquares, bending);
    std::vector<double> lift;
    for (std::size_t v = 0; v < m.nv(); ++v) lift.push_back((out[v] - m.V[v]).dot(m.V[v].normalized()) / eps);
    std::sort(lift.begin(), lift.end());
    return std::array<double, 3>{lift[lift.size() / 10], lift[lift.size() / 2], lift.back()};
  };
  const auto plain = quantiles(0), bent = quantiles(10);
  std::printf("lift / eps, 10th percentile, median, max: plain %.3f %.3f %.3f, bending 10 %.3f %.3f %.3f\n", plain[0], plain[1],
              plain[2], bent[0], bent[1], bent[2]);
  EXPECT_LT(plain[0], 0.5);  // the spikes: a tenth of the vertices barely moved
  EXPECT_GT(bent[0], 0.8);   // with the bending term (nearly) every vertex carries the lift
  EXPECT_LT(std::abs(bent[1] - 1), 0.1);
  EXPECT_LT(bent[2], 1.3);  // and none overshoots
  EXPECT_THROW(watermark::transfer(m, s, marked, level, watermark::Transfer::kLeastSquares, -1), std::invalid_argument);
}

// On a mesh coarser than its lattices (the same sphere at level 5: 561 points a patch) every vertex is pinned
// and the bending term is left out: the same bits as the plain fit.
TEST(TransferBending, CoarserMeshThanTheLatticesIsUntouched) {
  const Mesh m = sphere(4000);
  const int level = 5;
  const auto s = sphere_partition(m, level);
  const auto marked = lifted_lattices(s, 1e-3);
  ASSERT_GT(s.patches.size() * s.patches.front().mesh.nv(), m.nv());
  EXPECT_EQ(watermark::transfer(m, s, marked, level, watermark::Transfer::kLeastSquares, 10),
            watermark::transfer(m, s, marked, level, watermark::Transfer::kLeastSquares, 0));
}

// The real chain, blind, from scratch, on a small real mesh (Fig 8.15's "no attack" column), plus the
// invariances that must not change a single bit — for both kinds of patches (EitherPatches) or for the curved
// triangles' own options (BlindRoundTrip). Each embedding is computed once for the whole binary.
struct RoundTripState {
  Mesh original;
  watermark::WatermarkOptions options;
  std::vector<std::uint8_t> payload;
  watermark::Embedding marked;
};
constexpr std::uint64_t kRoundTripKey = 0x5eed;

watermark::WatermarkOptions options_for(watermark::Patches patches) {
  watermark::WatermarkOptions o;
  o.patches = patches;
  return o;
}

const RoundTripState* round_trip(watermark::Patches patches) {
  static std::map<watermark::Patches, std::unique_ptr<RoundTripState>> cache;
  const std::string path = std::string(UMBI_TEST_SHARED_DATA) + "/bunny-libigl.off";
  if (!std::filesystem::exists(path)) return nullptr;
  auto& st = cache[patches];
  if (!st) {
    st = std::make_unique<RoundTripState>();
    st->original = load_mesh(path).mesh;
    st->options = options_for(patches);
    st->payload = watermark::default_payload(kRoundTripKey, st->options.payload_bits);
    st->marked = watermark::embed(st->original, kRoundTripKey, st->payload, st->options);
  }
  return st.get();
}

class RoundTripBase : public ::testing::Test {
 protected:
  void load(watermark::Patches patches) {
    const RoundTripState* st = round_trip(patches);
    if (!st) GTEST_SKIP() << "shared collection not found at " << UMBI_TEST_SHARED_DATA;
    original_ = &st->original;
    options_ = &st->options;
    payload_ = &st->payload;
    marked_ = &st->marked;
  }
  static constexpr std::uint64_t key_ = kRoundTripKey;
  const Mesh* original_ = nullptr;
  const watermark::WatermarkOptions* options_ = nullptr;
  const std::vector<std::uint8_t>* payload_ = nullptr;
  const watermark::Embedding* marked_ = nullptr;
};
class BlindRoundTrip : public RoundTripBase {
 protected:
  void SetUp() override { load(watermark::Patches::kCurvedTriangles); }
};
class EitherPatches : public RoundTripBase, public ::testing::WithParamInterface<watermark::Patches> {
 protected:
  void SetUp() override { load(GetParam()); }
};
INSTANTIATE_TEST_SUITE_P(Patches, EitherPatches, ::testing::Values(watermark::Patches::kCurvedTriangles, watermark::Patches::kDisks),
                         [](const auto& info) { return info.param == watermark::Patches::kDisks ? "Disks" : "CurvedTriangles"; });

// The embedding keeps the mesh's connectivity and vertex count and reports its distortion; the blind
// detector, run from scratch on the marked mesh, reads the payload back exactly (as on all 18 closed meshes of
// the default data and the shared collection, README "Watermark today"), within the invisibility aim's order.
TEST_P(EitherPatches, EmbeddingKeepsTheMeshAndTheBlindDetectorReadsThePayload) {
  const auto& e = *marked_;
  EXPECT_EQ(e.mesh.F, original_->F);
  EXPECT_EQ(e.mesh.nv(), original_->nv());
  EXPECT_GT(e.patches, 4);
  EXPECT_GT(e.mrms_percent, 0.0);
  EXPECT_LT(e.mrms_percent, 0.15);
  EXPECT_GE(e.hausdorff_percent, e.mrms_percent);
  EXPECT_GE(e.max_displacement_percent, 0.9 * e.hausdorff_percent);  // METRO's Hausdorff ≤ the largest move, nearly
  const auto d = watermark::detect(e.mesh, key_, *options_, payload_);
  EXPECT_EQ(d.bits.size(), payload_->size());
  EXPECT_TRUE(d.recovered) << "blind BER " << d.ber << " after " << e.rounds << " rounds";
  EXPECT_EQ(d.bits, *payload_);
}

// The rounds that only raise the agreement (target_agreement) stop at the distortion budget: with a budget no
// marked state meets, the embedding is the one that stops at the first exact reading, bit for bit; without a
// budget the same unreachable target runs every round allowed (so it is the budget that stopped it).
TEST_F(BlindRoundTrip, AgreementRoundsStopAtTheDistortionBudget) {
  watermark::WatermarkOptions first = *options_;
  first.target_agreement = 0;
  const watermark::Embedding e0 = options_->target_agreement == 0 ? *marked_ : watermark::embed(*original_, key_, *payload_, first);
  ASSERT_EQ(e0.check.ber, 0.0);
  watermark::WatermarkOptions o = first;
  o.target_agreement = 0.999;
  o.max_mrms_percent = 1e-6;
  o.budget_retries = 0;  // the rounds' own stop (the retries are BudgetRetriesLowerTheStrengthOnlyOverTheBudget)
  const auto eb = watermark::embed(*original_, key_, *payload_, o);
  EXPECT_EQ(eb.rounds, e0.rounds);
  EXPECT_EQ(eb.round_ber, e0.round_ber);
  EXPECT_EQ(eb.mesh.V, e0.mesh.V);
  o.max_mrms_percent = 0;
  o.rounds = e0.rounds + 2;
  const auto ef = watermark::embed(*original_, key_, *payload_, o);
  EXPECT_EQ(ef.round_ber.size(), static_cast<std::size_t>(o.rounds + 1));
  EXPECT_EQ(ef.check.ber, 0.0);  // the best-read state is still one that reads the payload
}

// budget_retries: over the budget the embedding is run again at a smaller strength, and the one kept is read
// exactly and no more distorted than the first; within the budget nothing is run again (the same mesh).
TEST_F(BlindRoundTrip, BudgetRetriesLowerTheStrengthOnlyOverTheBudget) {
  watermark::WatermarkOptions o = *options_;
  o.target_agreement = 0;  // one exact reading per embedding: fast
  o.budget_retries = 0;
  const auto e0 = watermark::embed(*original_, key_, *payload_, o);
  ASSERT_EQ(e0.check.ber, 0.0);
  o.budget_retries = 2;
  o.max_mrms_percent = 1.01 * e0.mrms_percent;
  const auto within = watermark::embed(*original_, key_, *payload_, o);
  EXPECT_EQ(within.strength_retries, 0);
  EXPECT_EQ(within.mesh.V, e0.mesh.V);
  o.max_mrms_percent = 1e-6;  // nothing meets it: both retries run
  const auto over = watermark::embed(*original_, key_, *payload_, o);
  EXPECT_EQ(over.strength_retries, 2);
  EXPECT_EQ(over.check.ber, 0.0);
  EXPECT_LE(over.mrms_percent, e0.mrms_percent);
  EXPECT_TRUE(over.strength == 1.0 || std::abs(over.strength - 0.7) < 1e-12 || std::abs(over.strength - 0.49) < 1e-12);
  const auto d = watermark::detect(over.mesh, key_, *options_, payload_);
  EXPECT_TRUE(d.recovered);
  std::printf("budget retries: strength %.2f, MRMS %.4f %% against %.4f %% at strength 1\n", over.strength, over.mrms_percent,
              e0.mrms_percent);
}

// budget_scaling: over the budget, the displacement is scaled down to meet it — exactly the embedding's own
// displacement times the reported factor — and kept only because the blind detector, from scratch, still reads
// the payload there.
TEST_F(BlindRoundTrip, BudgetScalingMeetsTheBudgetWhereTheDetectorStillReads) {
  watermark::WatermarkOptions o = *options_;
  o.target_agreement = 0;  // one exact reading: the budget then changes no round
  o.budget_retries = 0;
  o.max_mrms_percent = 0;
  const auto e0 = watermark::embed(*original_, key_, *payload_, o);
  ASSERT_EQ(e0.check.ber, 0.0);
  EXPECT_EQ(e0.displacement_scale, 1.0);
  o.max_mrms_percent = 0.9 * e0.mrms_percent;
  const auto e = watermark::embed(*original_, key_, *payload_, o);
  ASSERT_LT(e.displacement_scale, 1.0) << "the 10 % smaller displacement no longer read (blind BER " << e.check.ber << ")";
  EXPECT_NEAR(e.displacement_scale, 0.98 * 0.9, 1e-12);
  EXPECT_LE(e.mrms_percent, o.max_mrms_percent);
  EXPECT_GT(e.mrms_percent, 0.8 * e0.mrms_percent);  // METRO nearly linear in the displacement
  for (std::size_t v = 0; v < original_->nv(); ++v)
    ASSERT_EQ(e.mesh.V[v], original_->V[v] + e.displacement_scale * (e0.mesh.V[v] - original_->V[v])) << v;
  const auto d = watermark::detect(e.mesh, key_, o, payload_);
  EXPECT_EQ(d.ber, 0.0);
  EXPECT_EQ(d.bits, e.check.bits);
  std::printf("budget scaling: MRMS %.4f %% -> %.4f %% (x %.3f), blind BER 0\n", e0.mrms_percent, e.mrms_percent, e.displacement_scale);
}

// target_patience 0 stops the rounds at the first reading, after the payload has been read, that is no better
// than the best so far: the same rounds as without a limit up to there (a prefix of its readings), and the
// state kept is the best of that prefix.
TEST_F(BlindRoundTrip, PatienceStopsAtTheFirstRoundThatReadsNoBetter) {
  watermark::WatermarkOptions o = *options_;
  o.target_agreement = 0.999;  // never reached: only the patience (or the round cap) ends the rounds
  o.max_mrms_percent = 0;
  o.rounds = 8;
  const auto all = watermark::embed(*original_, key_, *payload_, o);
  o.target_patience = 0;
  const auto ep = watermark::embed(*original_, key_, *payload_, o);
  ASSERT_EQ(ep.check.ber, 0.0);
  ASSERT_LE(ep.round_ber.size(), all.round_ber.size());
  for (std::size_t r = 0; r < ep.round_ber.size(); ++r) {
    EXPECT_EQ(ep.round_ber[r], all.round_ber[r]) << "reading " << r;
    EXPECT_EQ(ep.round_agreement[r], all.round_agreement[r]) << "reading " << r;
  }
  const std::size_t last = ep.round_ber.size() - 1;
  std::size_t first_read = 0;
  for (std::size_t r = 1; r <= last && first_read == 0; ++r)
    if (ep.round_ber[r] == 0) first_read = r;
  ASSERT_GT(first_read, 0u);
  // Every reading from the first exact one to the kept state improved the agreement; the last one did not.
  for (std::size_t r = first_read + 1; r <= static_cast<std::size_t>(ep.rounds); ++r) {
    EXPECT_EQ(ep.round_ber[r], 0.0);
    EXPECT_GT(ep.round_agreement[r], ep.round_agreement[r - 1]);
  }
  if (static_cast<int>(last) < o.rounds) {
    EXPECT_EQ(last, static_cast<std::size_t>(ep.rounds) + 1);
    EXPECT_TRUE(ep.round_ber[last] > 0 || ep.round_agreement[last] <= ep.round_agreement[ep.rounds]);
  }
  std::printf("patience 0: %zu of %d rounds, kept round %d (agreement %.3f); without it kept round %d (%.3f)\n", last,
              o.rounds, ep.rounds, ep.check.agreement, all.rounds, all.check.agreement);
}

// The reading the embedder's rounds stop on is the blind detector's, bit for bit: detect() on the returned mesh
// (its own canonical order, seeds on the smoothed copy in that copy's canonical order) gives the same bits,
// votes and agreement, so "embedded, BER 0" cannot be followed by a detector that reads otherwise.
TEST_P(EitherPatches, EmbeddersCheckIsTheDetectorsReading) {
  const auto d = watermark::detect(marked_->mesh, key_, *options_, payload_);
  EXPECT_EQ(d.bits, marked_->check.bits);
  EXPECT_EQ(d.votes, marked_->check.votes);
  EXPECT_EQ(d.agreement, marked_->check.agreement);
  EXPECT_EQ(d.patches.size(), marked_->check.patches.size());
}

// The coarsest closed mesh of the shared collection (1502 vertices), with the key of configs/watermark_closed.yaml
// ("0x5eed" as a string) and the default scheme (geodesic disks): the blind detector reads the payload only after
// several re-embedding rounds — the mark moves the seeds, and each round re-embeds into the disks the detector
// finds (measured: 11 rounds to the disks' agreement target, MRMS 0.048 %; the curved triangles needed 8).
TEST(BlindRecovery, CoarseMeshReadsAfterTheReembeddingRounds) {
  const std::string path = std::string(UMBI_TEST_SHARED_DATA) + "/hand-small.off";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const Mesh m = load_mesh(path).mesh;
  const watermark::WatermarkOptions o;
  const std::uint64_t key = watermark::key_from_string("0x5eed");
  const auto payload = watermark::default_payload(key, o.payload_bits);
  const auto e = watermark::embed(m, key, payload, o);
  const auto d = watermark::detect(e.mesh, key, o, &payload);
  std::printf("hand-small: %d rounds, MRMS %.3f %%, blind BER %.3f, agreement %.2f\n", e.rounds, e.mrms_percent, d.ber,
              d.agreement);
  EXPECT_TRUE(d.recovered) << "blind BER " << d.ber << " after " << e.rounds << " rounds";
  EXPECT_GT(e.rounds, 1);
  EXPECT_LT(e.mrms_percent, 0.1);
}

// WatermarkOptions::transfer_iterations: re-sampling the moved mesh at the embedder's own uv, re-marking and
// transferring the correction brings the mesh's reading there closer to the marked lattices' — fewer wrong
// triplets, medians deeper inside their cells — than one transfer (one round each, no re-synchronisation).
TEST_F(BlindRoundTrip, TransferIterationsBringTheMeshCloserToTheMarkedLattices) {
  const CanonicalMesh c = canonical_order(*original_);
  const Topology t = Topology::build(c.mesh);
  watermark::WatermarkOptions o = *options_;
  o.rounds = 1;
  const auto s = watermark::synchronize(c.mesh, t, watermark::sync_seeds(c.mesh, o), o);
  const auto basis = spectral::basis_for_level(o.level, o.mark.first + 3 * watermark::height_triplets(o.mark), o.laplacian);
  const auto layout = watermark::height_layout(key_, o.mark, o.payload_bits);
  struct Reading {
    int wrong = 0;
    double depth = 0;
    double mrms = 0;
  };
  auto at_own_uv = [&](int iterations) {
    o.transfer_iterations = iterations;
    const auto e = watermark::embed(*original_, key_, *payload_, o);
    Mesh moved = c.mesh;  // the marked mesh in the original's canonical order
    for (std::size_t v = 0; v < moved.nv(); ++v) moved.V[v] = e.mesh.V[c.vertex_original[v]];
    Reading r;
    int n = 0;
    const auto lattices = watermark::lattices(moved, s.partition, o.level);
    const auto references = watermark::reference_lattices(moved, s.partition, o);
    for (std::size_t k = 0; k < lattices.size(); ++k) {
      const auto h = watermark::read_heights(*basis, lattices[k].mesh, layout, o.mark, watermark::patch_reference(references, k));
      for (std::size_t j = 0; j < h.bits.size(); ++j, ++n) {
        r.wrong += h.bits[j] != (*payload_)[layout.bit_of[j]];
        r.depth += std::abs(h.soft[j]);
      }
    }
    r.depth /= std::max(n, 1);
    r.mrms = e.mrms_percent;
    std::printf("%d transfer(s): %d of %d triplets wrong at the own uv, depth %.3f, MRMS %.4f %%\n", iterations, r.wrong, n, r.depth,
                r.mrms);
    return r;
  };
  // bunny-libigl is coarser than its lattices (3485 vertices for ~50 × 561 lattice points), so much of the mark
  // cannot be represented at all (measured: 631 → 541 of 1696 wrong, depth 0.49 → 0.53; bunny00, finer than its
  // lattices: 114 → 41 of 1248, depth 0.69 → 0.83, study_sync xfer=3).
  const Reading one = at_own_uv(1), three = at_own_uv(3);
  EXPECT_LT(three.wrong, 0.9 * one.wrong);
  EXPECT_GT(three.depth, one.depth);
  EXPECT_LT(three.mrms, 0.05);
}

// Vertex and face order do not matter: embedding a reordered copy gives the reordered embedding, bit for bit.
TEST_P(EitherPatches, ReorderedInputGivesTheReorderedEmbedding) {
  attacks::AttackOptions a;
  a.type = "reorder";
  const auto r = attacks::apply_attack(*original_, a, 7);
  const auto e = watermark::embed(r.mesh, key_, *payload_, *options_);
  ASSERT_EQ(r.vertex_map.size(), original_->nv());
  for (std::size_t v = 0; v < original_->nv(); ++v) ASSERT_EQ(e.mesh.V[r.vertex_map[v]], marked_->mesh.V[v]) << v;
  EXPECT_EQ(e.check.bits, marked_->check.bits);
}

// Alternative seed sets (WatermarkOptions::hypotheses): the selection is one of them, so the set read agrees
// at least as well as the selection alone; an alternative shares most patches with the selection (it keeps the
// virtual seeds and changes one seed), and the reading does not depend on the vertex order.
TEST_F(BlindRoundTrip, AlternativeSeedSetsAgreeAtLeastAsWellAndShareMostPatches) {
  watermark::WatermarkOptions o = *options_;
  o.hypotheses = 6;
  const auto d0 = watermark::detect(marked_->mesh, key_, *options_, payload_);
  const auto d = watermark::detect(marked_->mesh, key_, o, payload_);
  EXPECT_GT(d.hypotheses, 1);
  EXPECT_LE(d.hypotheses, 7);
  EXPECT_GE(d.agreement, d0.agreement);
  if (d.hypothesis == 0) {
    EXPECT_EQ(d.bits, d0.bits);
  }
  for (const auto& pr : d.patches) EXPECT_EQ(pr.hypothesis, d.hypothesis);

  const CanonicalMesh c = canonical_order(marked_->mesh);
  const Topology t = Topology::build(c.mesh);
  const auto seeds = watermark::sync_seeds(c.mesh, o);
  ASSERT_GT(seeds.size(), 2u);
  auto fewer = seeds;
  fewer.pop_back();
  const auto s = watermark::synchronize(c.mesh, t, {seeds, seeds, fewer}, o);
  ASSERT_EQ(s.hypothesis_patches.size(), 3u);
  EXPECT_EQ(s.hypothesis_patches[1], s.hypothesis_patches[0]);  // the same set builds the same patches
  const std::set<int> first(s.hypothesis_patches[0].begin(), s.hypothesis_patches[0].end());
  int shared = 0;
  for (int k : s.hypothesis_patches[2]) shared += first.count(k) > 0;
  EXPECT_GT(shared, static_cast<int>(s.hypothesis_patches[2].size()) / 2) << "one seed out rebuilds most of the partition";
  EXPECT_LT(shared, static_cast<int>(s.hypothesis_patches[2].size()));

  attacks::AttackOptions a;
  a.type = "reorder";
  const auto r = attacks::apply_attack(marked_->mesh, a, 5);
  const auto dr = watermark::detect(r.mesh, key_, o, payload_);
  EXPECT_EQ(dr.bits, d.bits);
  EXPECT_EQ(dr.hypothesis, d.hypothesis);
  EXPECT_EQ(dr.agreement, d.agreement);
}

// Heights read over the faired copy (the default, WatermarkOptions::residual_fairing) against heights over
// the patch's plane (residual_fairing 0, with the plane's floor 0.05): both chains read their own payload
// blind, and each one's marked mesh read the other way gives no payload — the two readings are different
// functions of the surface.
TEST_F(BlindRoundTrip, ResidualAndPlaneHeightsEachReadTheirOwnMark) {
  watermark::WatermarkOptions plane = *options_;
  plane.residual_fairing.wavelength_percent = 0;
  plane.mark.step = 0.05;
  plane.rounds = 20;
  const auto e = watermark::embed(*original_, key_, *payload_, plane);
  const auto d = watermark::detect(e.mesh, key_, plane, payload_);
  std::printf("plane heights: %d rounds, MRMS %.4f %%, blind BER %.3f, agreement %.3f; residual: MRMS %.4f %%, %d rounds\n", e.rounds,
              e.mrms_percent, d.ber, d.agreement, marked_->mrms_percent, marked_->rounds);
  EXPECT_TRUE(d.recovered) << "blind BER " << d.ber;
  EXPECT_EQ(d.bits, e.check.bits);
  EXPECT_FALSE(watermark::detect(e.mesh, key_, *options_, payload_).recovered);
  EXPECT_FALSE(watermark::detect(marked_->mesh, key_, plane, payload_).recovered);
}

// A rotation, uniform scaling and translation of the marked mesh changes no bit the detector reads.
TEST_P(EitherPatches, SimilarityChangesNoBit) {
  attacks::AttackOptions a;
  a.type = "rst";
  const auto moved = attacks::apply_attack(marked_->mesh, a, 21);
  const auto d0 = watermark::detect(marked_->mesh, key_, *options_, payload_);
  const auto d1 = watermark::detect(moved.mesh, key_, *options_, payload_);
  EXPECT_EQ(d1.bits, d0.bits);
  EXPECT_EQ(d1.ber, d0.ber);
  EXPECT_EQ(d1.patches.size(), d0.patches.size());
}

// The detector's picture (detect's face_patch): every patch read covers faces of the input, and every face is
// either uncovered or in one of them; the reading itself is the plain detect()'s.
TEST_P(EitherPatches, DetectorsPictureCoversEveryPatchRead) {
  std::vector<int> face_patch;
  const auto d = watermark::detect(marked_->mesh, key_, *options_, payload_, &face_patch);
  EXPECT_EQ(d.bits, marked_->check.bits);
  ASSERT_EQ(face_patch.size(), marked_->mesh.nf());
  std::vector<int> faces(d.patches.size(), 0);
  for (int k : face_patch) {
    ASSERT_GE(k, -1);
    ASSERT_LT(k, static_cast<int>(d.patches.size()));
    if (k >= 0) ++faces[k];
  }
  for (std::size_t k = 0; k < faces.size(); ++k) EXPECT_GT(faces[k], 0) << "patch " << k;
}

TEST_P(EitherPatches, WrongKeyReadsUnrelatedBits) {
  const auto d = watermark::detect(marked_->mesh, key_ + 1, *options_, payload_);
  EXPECT_GT(d.ber, 0.25);
  EXPECT_LT(d.ber, 0.75);
  EXPECT_FALSE(d.recovered);
}

// The unmarked original, read under many keys (one synchronisation, many reads): never the payload, and the
// presence test fires rarely. The rate is printed for the README.
TEST_P(EitherPatches, UnmarkedMeshGivesNoPayload) {
  const CanonicalMesh c = canonical_order(*original_);
  const Topology t = Topology::build(c.mesh);
  const auto s = watermark::synchronize(c.mesh, t, umbilics::detect_robust_umbilics(c.mesh, watermark::seed_options(*options_)).selected, *options_);
  int detected = 0, recovered = 0;
  const int keys = 200;
  double ber_sum = 0;
  for (int k = 0; k < keys; ++k) {
    const auto payload = watermark::default_payload(1000 + k, options_->payload_bits);
    const auto d = watermark::read_payload(c.mesh, s, 1000 + k, *options_, &payload);
    detected += d.detected;
    recovered += d.recovered;
    ber_sum += d.ber;
  }
  std::printf("unmarked bunny-libigl, %d keys: detected %d, recovered %d, mean BER %.3f\n", keys, detected, recovered, ber_sum / keys);
  EXPECT_EQ(recovered, 0);
  EXPECT_LE(detected, keys / 20);
  EXPECT_NEAR(ber_sum / keys, 0.5, 0.08);
}

}  // namespace
}  // namespace umbi

namespace umbi {
namespace {

std::string run_binary(const std::string& args, int& rc) {
  const std::string cmd = std::string(UMBI_BINARY) + " " + args + " 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) out += buf;
  rc = p ? WEXITSTATUS(pclose(p)) : -1;
  return out;
}

// The one-mesh commands: `embed` writes a mesh with the input's connectivity and reports its distortion;
// `detect` exits 0 whether or not the mark is found and ends with the machine-readable line.
TEST(WatermarkCommands, EmbedThenDetectPrintTheirReport) {
  const std::string in = std::string(UMBI_TEST_SHARED_DATA) + "/bunny-libigl.off";
  if (!std::filesystem::exists(in)) GTEST_SKIP() << "shared collection not found";
  const auto out = (std::filesystem::temp_directory_path() / ("umbi_wm_" + std::to_string(::getpid()) + ".off")).string();
  int rc = -1;
  const std::string e = run_binary("embed " + in + " " + out + " --key secret --payload c0de", rc);
  ASSERT_EQ(rc, 0) << e;
  EXPECT_NE(e.find("mrms="), std::string::npos) << e;
  EXPECT_EQ(load_mesh(out).mesh.F, load_mesh(in).mesh.F);
  const std::string ply = out + ".patches.ply";
  const std::string d = run_binary("detect " + out + " --key secret --payload c0de --ply " + ply, rc);
  EXPECT_EQ(rc, 0) << d;
  const auto last = d.substr(d.rfind("ber="));
  EXPECT_TRUE(std::regex_match(last, std::regex(R"(ber=[0-9.e-]+ recovered=[01] patches=[0-9]+\n?)"))) << last;
  EXPECT_EQ(load_mesh(ply).mesh.F.size(), load_mesh(in).mesh.F.size());  // the picture of the patches read
  std::filesystem::remove(ply);
  // A payload that does not fit watermark.bits is a usage error (exit 2), not a crash.
  run_binary("detect " + out + " --key secret --payload 1" + std::string(17, '0'), rc);
  EXPECT_EQ(rc, 2);
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace umbi
