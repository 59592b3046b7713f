// The task graph: artefacts shared, failures isolated, bytes independent of threads, runs resumable.
#include "engine/csv.hpp"
#include "engine/runner.hpp"
#include "fake_app.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(name: t
seed: 11
pipeline: fake
datasets:
  - {name: a, value: 1}
  - {name: b, value: 2}
  - {name: c, value: 3, broken: true}
attacks:
  - {type: none}
  - {type: add, amount: [0.5, 1, 2]}
parameters:
  score.scale: [1, 2]
)";

struct Run {
  engine::Experiment x;
  engine::PipelineDecl p;
};

Run make(const std::string& yaml = kConfig) {
  Run r{{}, fake::pipeline()};
  r.x = engine::load_experiment(engine::ConfigNode::load_string(yaml, "t.yaml"), fake::schema(r.p));
  return r;
}

std::string tmpdir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("umbi_engine_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d.string();
}

// cells.csv without the seconds column (the only one allowed to differ between runs).
std::string without_seconds(const std::string& path) {
  auto t = engine::Table::load(path);
  const int s = t.column("seconds");
  EXPECT_GE(s, 0);
  for (auto& row : t.rows) row.erase(row.begin() + s);
  t.header.erase(t.header.begin() + s);
  return t.to_csv();
}

engine::RunSummary run(const Run& r, const std::string& out, int threads, std::vector<std::string> only = {}) {
  engine::RunSettings s;
  s.output = out;
  s.threads = threads;
  s.progress = false;
  s.only_cells = std::move(only);
  return engine::run_experiment(r.x, r.p, s);
}

}  // namespace

TEST(Runner, SharesArtefactsAndIsolatesFailures) {
  const auto r = make();
  fake::reset_counters();
  const auto out = tmpdir("share");
  const auto sum = run(r, out, 2);
  EXPECT_EQ(sum.total, 3u * 4u * 2u);
  // One load per dataset, one attack per (dataset, attack) — not per swept score.scale — except for the
  // broken dataset, whose attack never runs; one score per cell of the good datasets.
  EXPECT_EQ(fake::load_runs.load(), 3);
  EXPECT_EQ(fake::attack_runs.load(), 2 * 4);
  EXPECT_EQ(fake::score_runs.load(), 2 * 4 * 2);
  EXPECT_EQ(sum.ok, 16u);
  EXPECT_EQ(sum.failed, 8u);
  const auto t = engine::Table::load(out + "/cells.csv");
  ASSERT_EQ(t.rows.size(), 24u);
  const int st = t.column("status"), er = t.column("error"), ds = t.column("dataset"), sc = t.column("score");
  for (const auto& row : t.rows) {
    if (row[ds] == "c") {
      EXPECT_EQ(row[st], "failed");
      EXPECT_NE(row[er].find("load: dataset is broken on purpose"), std::string::npos) << row[er];
      EXPECT_EQ(row[sc], "");
    } else {
      EXPECT_EQ(row[st], "ok");
      EXPECT_EQ(row[er], "");
    }
  }
  // Replicated node: score = scale·(value + amount + seed term) + value·(1 + 2 + 3).
  EXPECT_GT(t.column("score.scale"), 0) << "a swept parameter is a column";
  fs::remove_all(out);
}

TEST(Runner, SameBytesAtOneAndManyThreads) {
  const auto r = make();
  const auto a = tmpdir("t1"), b = tmpdir("t4");
  run(r, a, 1);
  run(r, b, 4);
  EXPECT_EQ(without_seconds(a + "/cells.csv"), without_seconds(b + "/cells.csv"));
  // And the rows are sorted by cell index.
  const auto t = engine::Table::load(a + "/cells.csv");
  for (std::size_t i = 0; i < t.rows.size(); ++i) EXPECT_EQ(t.rows[i][0], std::to_string(i));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Runner, ResumesWithoutRecomputingOrDuplicating) {
  const auto r = make();
  const auto full = tmpdir("full"), part = tmpdir("part");
  run(r, full, 2);
  // First a subset of the cells, then the whole grid: only the rest runs.
  run(r, part, 2, {"0", "1", r.x.cells[5].id});
  fake::reset_counters();
  const auto sum = run(r, part, 2);
  EXPECT_EQ(sum.skipped, 3u);
  EXPECT_EQ(sum.ran, 21u);
  EXPECT_EQ(without_seconds(full + "/cells.csv"), without_seconds(part + "/cells.csv"));
  // A torn last line (a writer killed mid-row) is dropped and its cell recomputed; failed cells re-run.
  {
    std::ofstream app(part + "/cells.csv", std::ios::app);
    app << "3,deadbeef,a,add,amount,0.5,1";
  }
  fake::reset_counters();
  const auto again = run(r, part, 2);
  EXPECT_EQ(again.skipped, 16u);  // the ok cells
  EXPECT_EQ(again.ran, 8u);       // the failed ones, retried
  EXPECT_EQ(without_seconds(full + "/cells.csv"), without_seconds(part + "/cells.csv"));
  // A run on a grid that grew keeps the finished cells of the old one.
  std::string grown = kConfig;
  grown.replace(grown.find("  - {name: c"), 0, "  - {name: d, value: 4}\n");
  auto r2 = make(grown);
  const auto g = run(r2, part, 2);
  EXPECT_EQ(g.skipped, 16u);
  EXPECT_EQ(g.total, 32u);
  fs::remove_all(full);
  fs::remove_all(part);
}

TEST(Csv, RoundTripsQuotesCommasAndNewlines) {
  const std::vector<std::string> f = {"plain", "with,comma", "with \"quote\"", "two\nlines", ""};
  const auto rows = engine::csv_parse(engine::csv_line(f) + engine::csv_line(f));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], f);
  std::size_t tail = 0;
  engine::csv_parse("a,b\nc,d", &tail);
  EXPECT_EQ(tail, 4u);
  engine::csv_parse("a,b\n", &tail);
  EXPECT_EQ(tail, std::string::npos);
}
