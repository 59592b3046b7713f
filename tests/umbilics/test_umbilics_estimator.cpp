// The whole stage with the real normal-cycle estimator (stages/curvature) on triaxial ellipsoids: the
// selected set must be exactly the four analytic umbilics, within 0.2 % of the diagonal, also under noise.
// Each case runs all 15 scales (~2–4 s at 10k vertices on 2 cores); the 40k cases are in bench/umbilics.
#include "umbilics/umbilics.hpp"

#include "../common/shared_data.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "synthetic/synthetic.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace umbi::umbilics {
namespace {

struct Case {
  Vec3 axes;
  int vertices;
  synthetic::Sampling sampling;
  double noise_percent_of_edge;  // uniform displacement along the vertex normal, in [−a, a]
};

Mesh make(const Case& c) {
  synthetic::SurfaceOptions o;
  o.shape = synthetic::Shape::ellipsoid;
  o.axes = c.axes;
  o.vertices = c.vertices;
  o.sampling = c.sampling;
  Mesh m = synthetic::make_surface(o);
  if (c.noise_percent_of_edge > 0) {
    const double a = c.noise_percent_of_edge / 100 * mean_edge_length(m);
    const std::vector<Vec3> n = vertex_normals(m);
    Rng rng(mix_seed(7, hash_string("umbilics-noise")));
    for (std::size_t v = 0; v < m.nv(); ++v) m.V[v] += rng.uniform(-a, a) * n[v];
  }
  return m;
}

class RealEstimatorEllipsoid : public ::testing::TestWithParam<Case> {};

TEST_P(RealEstimatorEllipsoid, SelectsExactlyTheFourUmbilics) {
  const Case c = GetParam();
  const Mesh m = make(c);
  const UmbilicsResult r = detect_robust_umbilics(m, {});
  const std::vector<Vec3> truth = synthetic::ellipsoid_umbilics(c.axes);
  const double diag = bbox_diagonal(m);
  ASSERT_EQ(r.scales.size(), 15u);
  for (const ScaleUmbilics& s : r.scales) EXPECT_EQ(s.residual, 0.0) << "radius " << s.radius_percent << " %";
  ASSERT_EQ(r.selected.size(), 4u);
  // One selected point per analytic umbilic (a bijection: each truth has its own nearest point).
  std::vector<int> owner(4, -1);
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    double best = INFINITY;
    for (std::size_t j = 0; j < r.selected.size(); ++j) {
      const double d = (r.selected[j].position - truth[i]).norm();
      if (d < best) best = d, owner[i] = static_cast<int>(j);
    }
    worst = std::max(worst, best / diag * 100);
  }
  std::sort(owner.begin(), owner.end());
  EXPECT_EQ(std::unique(owner.begin(), owner.end()) - owner.begin(), 4);
  int best = 0;
  for (const Umbilic& u : r.selected) best = std::max(best, u.score);
  for (const Umbilic& u : r.selected) {
    EXPECT_TRUE(u.wedge);
    // Kept by the rule score >= max(min_score, best − slack) (7 voting scales here: 1.6–32 %, ≥ 1 edge).
    EXPECT_GE(u.score, best - SelectOptions{}.score_slack);
    EXPECT_GE(u.score, SelectOptions{}.min_score);
  }
  std::printf("axes (%g,%g,%g) V=%zu %s noise %.0f %% edge: max position error %.4f %% of diagonal\n", c.axes.x(),
              c.axes.y(), c.axes.z(), m.nv(), c.sampling == synthetic::Sampling::regular ? "regular" : "jittered",
              c.noise_percent_of_edge, worst);
  // 0.2 % of the diagonal on clean meshes of 10k vertices and more (the target, CGAL's vertex-only detector gets
  // 0.17–0.65 %); at 2.5k the set is what is asked, each point within 2 % (bench_umbilics' "hit"); under noise
  // the four must still be found, each within the matching distance.
  EXPECT_LE(worst, c.noise_percent_of_edge > 0 ? SelectOptions{}.match_percent : c.vertices >= 10000 ? 0.2 : 2.0);
}

INSTANTIATE_TEST_SUITE_P(TenK, RealEstimatorEllipsoid,
                         ::testing::Values(Case{{3, 2, 1}, 10000, synthetic::Sampling::regular, 0.0},
                                           Case{{1.6, 1.2, 1}, 10000, synthetic::Sampling::jittered, 0.0},
                                           Case{{3, 2, 1}, 10000, synthetic::Sampling::regular, 1.0},
                                           Case{{3, 2, 1}, 10000, synthetic::Sampling::regular, 3.0},
                                           // Nearly spheroidal: κmax − κmin is small everywhere, so noise moves
                                           // the zeros most (the noisy-fit rule of SelectOptions::refine_*).
                                           Case{{1.6, 1.2, 1}, 10000, synthetic::Sampling::regular, 1.0},
                                           Case{{1.6, 1.2, 1}, 10000, synthetic::Sampling::regular, 3.0}));
// The coarsest sampling of the table (2.5k vertices), regular and jittered.
INSTANTIATE_TEST_SUITE_P(Coarse, RealEstimatorEllipsoid,
                         ::testing::Values(Case{{3, 2, 1}, 2500, synthetic::Sampling::regular, 0.0},
                                           Case{{3, 2, 1}, 2500, synthetic::Sampling::jittered, 0.0},
                                           Case{{1.6, 1.2, 1}, 2500, synthetic::Sampling::regular, 0.0},
                                           Case{{1.6, 1.2, 1}, 2500, synthetic::Sampling::jittered, 0.0}));

// Same bytes whatever the thread count (scales run in parallel, one slot each).
TEST(RealEstimator, DeterministicAcrossThreadCounts) {
  const Mesh m = make(Case{{3, 2, 1}, 2500, synthetic::Sampling::jittered, 1.0});
  UmbilicsResult one;
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
    one = detect_robust_umbilics(m, {});
  }
  const UmbilicsResult many = detect_robust_umbilics(m, {});
  ASSERT_EQ(one.scales.size(), many.scales.size());
  for (std::size_t s = 0; s < one.scales.size(); ++s) {
    ASSERT_EQ(one.scales[s].raw.size(), many.scales[s].raw.size());
    for (std::size_t i = 0; i < one.scales[s].raw.size(); ++i) {
      EXPECT_EQ(one.scales[s].raw[i].triangle, many.scales[s].raw[i].triangle);
      EXPECT_EQ(one.scales[s].raw[i].position, many.scales[s].raw[i].position);
    }
  }
  ASSERT_EQ(one.selected.size(), many.selected.size());
  for (std::size_t i = 0; i < one.selected.size(); ++i) EXPECT_EQ(one.selected[i].position, many.selected[i].position);
}

// selection_only skips exactly the scales that neither vote nor hold candidates, and the selection is the
// full run's, bit for bit (the watermark's seeds rely on it). The noisy ellipsoid has umbilics at every scale;
// on the real mesh the t = 1 family is below an edge, so the skipped scales would hold hundreds.
TEST(RealEstimator, SelectionOnlySkipsWhatCannotChangeTheSelection) {
  std::vector<std::pair<std::string, Mesh>> meshes;
  meshes.emplace_back("ellipsoid", make(Case{{3, 2, 1}, 2500, synthetic::Sampling::jittered, 3.0}));
  if (const std::string p = testing::shared_mesh("hand-small.off"); !p.empty()) meshes.emplace_back(p, load_mesh(p).mesh);
  for (const auto& [name, m] : meshes) {
    SCOPED_TRACE(name);
    const UmbilicsResult full = detect_robust_umbilics(m, {});
    UmbilicsOptions o;
    o.selection_only = true;
    const UmbilicsResult part = detect_robust_umbilics(m, o);
    const SelectionScales roles(m, o.select);
    ASSERT_EQ(part.scales.size(), full.scales.size());
    int skipped = 0, skipped_umbilics = 0;
    for (std::size_t s = 0; s < full.scales.size(); ++s) {
      const bool used = roles.used(full.scales[s].radius_percent);
      EXPECT_EQ(part.scales[s].skipped, !used) << "radius " << full.scales[s].radius_percent;
      EXPECT_FALSE(full.scales[s].skipped);
      if (used) {
        EXPECT_EQ(part.scales[s].simplified.size(), full.scales[s].simplified.size());
      } else {
        skipped += 1;
        skipped_umbilics += static_cast<int>(full.scales[s].simplified.size());
      }
    }
    EXPECT_GE(skipped, 5);             // the t = 1 family at least
    EXPECT_GT(skipped_umbilics, 0);    // they had umbilics the selection ignored
    ASSERT_EQ(part.selected.size(), full.selected.size());
    ASSERT_FALSE(full.selected.empty());
    for (std::size_t i = 0; i < full.selected.size(); ++i) {
      EXPECT_EQ(part.selected[i].position, full.selected[i].position);
      EXPECT_EQ(part.selected[i].wedge, full.selected[i].wedge);
      EXPECT_EQ(part.selected[i].score, full.selected[i].score);
      EXPECT_EQ(part.selected[i].scale, full.selected[i].scale);
    }
  }
}

// Fig 8.2 file: one colour per vertex from curvature_index; on a sphere (κmin = κmax > 0, index 0) every
// vertex gets the same colour, that of colormap_diverging(0).
TEST(Writers, CurvatureIndexPly) {
  synthetic::SurfaceOptions o;
  o.vertices = 500;
  const Mesh m = synthetic::make_surface(o);
  curvature::CurvatureField f;
  for (const Vec3& p : m.V) {
    const Vec3 n = p.normalized(), t1 = n.unitOrthogonal();
    f.kmin.push_back(1.0);
    f.kmax.push_back(1.0);
    f.dmin.push_back(t1);
    f.dmax.push_back(n.cross(t1));
    f.normal.push_back(n);
    f.tensor.push_back(Eigen::Matrix3d::Identity() - n * n.transpose());
  }
  const std::string path = ::testing::TempDir() + "/curvature_index.ply";
  write_curvature_index_ply(path, m, f);
  std::FILE* fp = std::fopen(path.c_str(), "rb");
  ASSERT_NE(fp, nullptr);
  std::string header;
  char line[256];
  while (std::fgets(line, sizeof line, fp) && std::string(line) != "end_header\n") header += line;
  std::fclose(fp);
  EXPECT_NE(header.find("element vertex " + std::to_string(m.nv())), std::string::npos);
  EXPECT_NE(header.find("red"), std::string::npos);
  EXPECT_NEAR(curvature::curvature_index(1.0, 1.0), 0.0, 1e-12);
  EXPECT_THROW(write_curvature_index_ply(path, m, curvature::CurvatureField{}), std::invalid_argument);
}

}  // namespace
}  // namespace umbi::umbilics
