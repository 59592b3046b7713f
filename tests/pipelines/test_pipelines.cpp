// The application's pipelines end to end on analytic surfaces: properties any correct run must have.
#include "engine/csv.hpp"
#include "engine/merge.hpp"
#include "engine/runner.hpp"
#include "pipelines/pipelines.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace {

struct Ran {
  engine::Table cells;
  std::string dir;
};

Ran run(const std::string& yaml, const std::string& tag, int threads = 2) {
  auto app = umbi::app::make_application();
  const engine::Schema schema = engine::application_schema(app);
  const auto x = engine::load_experiment(engine::ConfigNode::load_string(yaml, tag + ".yaml"), schema);
  engine::RunSettings s;
  s.output = (fs::temp_directory_path() / ("umbi_pipe_" + tag + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(s.output);
  s.threads = threads;
  s.progress = false;
  engine::run_experiment(x, app.pipelines.at(x.pipeline), s);
  return {engine::Table::load(s.output + "/cells.csv"), s.output};
}

std::string at(const engine::Table& t, std::size_t row, const std::string& col) { return t.rows.at(row).at(t.column(col)); }

}  // namespace

TEST(Distortion, GeometryPreservingAttacksMeasureZeroAndNoiseMeasuresItsAmplitude) {
  const auto r = run(R"(name: d
pipeline: distortion
datasets: [{name: e, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 4000, sampling: jittered}}]
attacks: [{type: none}, {type: rst}, {type: reorder}, {type: noise, strength: [0.1, 0.2]}]
parameters: {metrics.samples: 50000}
)",
                     "dist");
  ASSERT_EQ(r.cells.rows.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(at(r.cells, i, "status"), "ok") << at(r.cells, i, "error");
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(std::stod(at(r.cells, i, "hausdorff_diag")), 1e-6) << at(r.cells, i, "attack");
  // Uniform noise of amplitude a per coordinate moves a vertex by a/√3 rms along the normal; a point inside
  // a face moves by the barycentric mix of three independent draws, whose mean square over the triangle is
  // half of that (E[Σλ²] = 1/2). The surface distance sees only the normal part, so its rms lies between
  // a/√6 (face samples) and a/√3 (vertices).
  const double r1 = std::stod(at(r.cells, 3, "rms_diag")), r2 = std::stod(at(r.cells, 4, "rms_diag"));
  EXPECT_GT(r1, 0.95 * 0.1 / std::sqrt(6.0));
  EXPECT_LT(r1, 1.05 * 0.1 / std::sqrt(3.0));
  EXPECT_NEAR(r2 / r1, 2.0, 0.2);
  EXPECT_LE(std::stod(at(r.cells, 3, "hausdorff_diag")), 0.1 * std::sqrt(3.0) + 1e-9);
  fs::remove_all(r.dir);
}

TEST(Features, RigidAndReorderAttacksKeepEveryUmbilicAndTheTableSaysSo) {
  const auto r = run(R"(name: f
pipeline: features
datasets: [{name: e, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 5000, sampling: jittered}}]
attacks: [{type: none}, {type: rst}, {type: reorder}, {type: noise, strength: [0.05]}]
parameters: {metrics.samples: 20000, curvature.scales: [0.4, 0.8, 1.6, 2, 3.2, 4, 8], umbilics.min_score: 5, umbilics.score_slack: 3}
)",
                     "feat");
  ASSERT_EQ(r.cells.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(at(r.cells, i, "status"), "ok") << at(r.cells, i, "error");
  // Unattacked, rotated+scaled+translated and reordered meshes: the same umbilics, all found again.
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(at(r.cells, i, "repeatability"), "1") << at(r.cells, i, "attack");
    EXPECT_EQ(at(r.cells, i, "umbilics_attacked"), at(r.cells, i, "umbilics_original"));
  }
  // The ellipsoid (3, 2, 1) has exactly four umbilics, all wedges.
  EXPECT_EQ(at(r.cells, 0, "umbilics_original"), "4");
  // Poincaré–Hopf on a closed genus-0 surface at every scale.
  EXPECT_EQ(at(r.cells, 0, "ph_residual_original"), "0");
  const auto table = engine::Table::load(r.dir + "/fig8_14.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][table.column("RST")], "OK");
  EXPECT_TRUE(fs::exists(r.dir + "/artefacts"));
  fs::remove_all(r.dir);
}

// The peer, Cho et al.'s histogram watermark, through the engine: exact without attack and under RST and
// reorder (the vertex-norm distribution is a similarity invariant), calibrated to the asked distortion, and
// the table marks RST OK.
TEST(WatermarkCho, RecoveredWithoutAttackUnderRstAndReorderAtTheCalibratedDistortion) {
  const auto r = run(R"(name: c
pipeline: watermark_cho
datasets: [{name: b, synthetic: {shape: blob, vertices: 6000, sampling: jittered}}]
attacks: [{type: none}, {type: rst}, {type: reorder}, {type: noise, strength: [0.5]}]
parameters: {cho.mrms: 0.05, watermark.key: test}
)",
                     "cho");
  ASSERT_EQ(r.cells.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(at(r.cells, i, "status"), "ok") << at(r.cells, i, "error");
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(at(r.cells, i, "recovered"), "1") << at(r.cells, i, "attack");
    EXPECT_NEAR(std::stod(at(r.cells, i, "mrms_diag")), 0.05, 0.005);
  }
  // Noise ten times the mark's own distortion destroys it.
  EXPECT_EQ(at(r.cells, 3, "recovered"), "0");
  const auto table = engine::Table::load(r.dir + "/fig8_15.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0][table.column("RST")], "OK");
  EXPECT_TRUE(fs::exists(r.dir + "/fig8_15_ber10.csv"));
  fs::remove_all(r.dir);
}
