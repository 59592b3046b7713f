// Operations on result folders, over the geometry-free fake application: merge of shards equals one run,
// the cost model counts exactly the run's artefact nodes, shards keep datasets together, regress finds
// what got worse (and only that), and report draws real figures.
#include "engine/csv.hpp"
#include "engine/merge.hpp"
#include "engine/regress.hpp"
#include "engine/report.hpp"
#include "engine/runner.hpp"
#include "engine/slurm.hpp"
#include "engine/tables.hpp"
#include "tests/engine/fake_app.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const char* kConfig = R"(name: ops
seed: 5
pipeline: fake
datasets:
  - {name: a, value: 1}
  - {name: b, value: 2}
  - {name: c, value: 3, broken: true}
  - {name: d, value: 4}
attacks:
  - {type: none}
  - {type: add, amount: [0.5, 1, 2, 4]}
parameters:
  score.scale: [1, 2]
)";

const fs::path kTmp = fs::temp_directory_path() / ("umbi_ops_" + std::to_string(::getpid()));

struct Fake {
  engine::PipelineDecl p = fake::pipeline();
  engine::Experiment x;
  Fake() {
    // A summary table like the real pipelines' (score >= 3 passes), so merge must regenerate it.
    p.tables = [](const engine::Experiment& x, const std::vector<engine::CellRecord>& recs, const std::string& out) {
      engine::ThresholdTableOptions o;
      o.passes = [](const engine::CellRecord& r) { return std::stod(r.values.at("score")) >= 3; };
      engine::write_file_atomic(out + "/thresholds.csv", engine::threshold_table(x, recs, o).to_csv());
    };
    x = engine::load_experiment(engine::ConfigNode::load_string(kConfig, "ops.yaml"), fake::schema(p));
  }
};

std::string dir(const std::string& name) {
  const auto d = kTmp / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

engine::RunSummary run(const Fake& f, const std::string& out, int shard = 0, int shards = 1) {
  engine::RunSettings s;
  s.output = out;
  s.threads = 2;
  s.progress = false;
  s.shard_index = shard;
  s.shard_count = shards;
  return engine::run_experiment(f.x, f.p, s);
}

std::string without_seconds(const std::string& path) {
  auto t = engine::Table::load(path);
  const int s = t.column("seconds");
  for (auto& row : t.rows) row.erase(row.begin() + s);
  t.header.erase(t.header.begin() + s);
  return t.to_csv();
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

TEST(Merge, ShardsMergeToTheSingleRun) {
  const Fake f;
  const auto single = dir("single");
  run(f, single);
  std::vector<std::string> shards;
  std::size_t rows = 0;
  for (int i = 0; i < 3; ++i) {
    shards.push_back(dir("shard" + std::to_string(i)));
    rows += run(f, shards.back(), i, 3).total;
  }
  EXPECT_EQ(rows, f.x.cells.size());  // the shards partition the grid
  const auto merged = dir("merged");
  const auto s = engine::merge_results(shards, merged, f.x, f.p);
  EXPECT_EQ(s.inputs, 3u);
  EXPECT_EQ(s.cells, f.x.cells.size());
  EXPECT_EQ(s.missing, 0u);
  EXPECT_EQ(s.duplicates, 0u);
  EXPECT_EQ(without_seconds(merged + "/cells.csv"), without_seconds(single + "/cells.csv"));
  EXPECT_EQ(engine::read_file(merged + "/thresholds.csv"), engine::read_file(single + "/thresholds.csv"));
  EXPECT_TRUE(fs::exists(merged + "/run.yaml"));

  // Merging a folder with itself and a shard: duplicates dropped, same result.
  const auto again = dir("again");
  const auto s2 = engine::merge_results({single, shards[1]}, again, f.x, f.p);
  EXPECT_EQ(s2.duplicates, fs::exists(shards[1]) ? engine::Table::load(shards[1] + "/cells.csv").rows.size() : 0u);
  EXPECT_EQ(s2.conflicts, 0u);
  EXPECT_EQ(without_seconds(again + "/cells.csv"), without_seconds(single + "/cells.csv"));

  // One shard alone: the other cells are reported missing, not invented.
  const auto part = dir("part");
  const auto s3 = engine::merge_results({shards[0]}, part, f.x, f.p);
  EXPECT_EQ(s3.cells + s3.missing, f.x.cells.size());
  EXPECT_GT(s3.missing, 0u);
}

TEST(Merge, OtherColumnsAreAClearError) {
  const Fake f;
  const auto a = dir("hdr_a");
  run(f, a);
  const auto b = dir("hdr_b");
  write(fs::path(b) / "cells.csv", "cell,cell_id,dataset,other\n0,abc,a,1\n");
  try {
    engine::merge_results({a, b}, dir("hdr_out"), f.x, f.p);
    FAIL() << "merge accepted a cells.csv with other columns";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(b), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("other columns"), std::string::npos) << e.what();
  }
}

TEST(Merge, ManifestRebuildsTheSameGrid) {
  const Fake f;
  const auto d = dir("manifest");
  write(fs::path(d) / "cfg.yaml", kConfig);
  engine::write_manifest(d, f.x, d + "/cfg.yaml", {"reps=2"});
  const auto m = engine::read_manifest(d);
  EXPECT_EQ(m.pipeline, "fake");
  EXPECT_EQ(m.name, "ops");
  EXPECT_EQ(m.overrides, std::vector<std::string>{"reps=2"});
  EXPECT_EQ(m.config_text, kConfig);
  fs::remove(fs::path(d) / "cfg.yaml");  // the stored text suffices
  const auto y = engine::experiment_of_manifest(m, fake::schema(f.p));
  const auto want = engine::load_experiment(engine::ConfigNode::load_string(kConfig, "ops.yaml"), fake::schema(f.p), {"reps=2"});
  ASSERT_EQ(y.cells.size(), want.cells.size());
  for (std::size_t i = 0; i < y.cells.size(); ++i) EXPECT_EQ(y.cells[i].id, want.cells[i].id);
  EXPECT_EQ(y.cells[0].parameters.integer("reps"), 2);
  EXPECT_THROW(engine::read_manifest(dir("no_manifest")), std::runtime_error);
}

TEST(Cost, CountsExactlyTheRunsArtefactNodes) {
  const Fake f;
  const auto e = engine::estimate_cost(f.x, f.p);
  const auto sum = run(f, dir("cost"));
  // The model keys instances like the runner, so the counts agree (the broken dataset's nodes are still
  // instances; they fail at run time).
  EXPECT_EQ(e.instances, sum.nodes);
  // Units: weights are 1 and the fake datasets have no known size (reference size, factor 1).
  EXPECT_NEAR(e.node_units, static_cast<double>(e.instances), 1e-9);
  double parts = 0;
  for (double u : e.cell_own_units) parts += u;
  for (double u : e.dataset_shared_units) parts += u;
  EXPECT_NEAR(parts, e.node_units, 1e-9);
  std::ostringstream os;
  engine::print_cost_estimate(os, f.x, f.p);
  EXPECT_NE(os.str().find("estimated cost: ~"), std::string::npos);
}

TEST(Shard, PartitionsBalancesAndKeepsDatasetsTogether) {
  const Fake f;
  const auto e = engine::estimate_cost(f.x, f.p);
  for (int n : {1, 2, 3, 4, 5, 8}) {
    std::vector<int> owner(f.x.cells.size(), -1);
    std::vector<double> load(n, 0);
    std::set<std::pair<int, std::size_t>> pieces;  // (shard, dataset)
    for (int i = 0; i < n; ++i) {
      const auto cells = engine::shard_cells_by_dataset(f.x, f.p, i, n);
      EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
      EXPECT_EQ(cells, engine::shard_cells_by_dataset(f.x, f.p, i, n));  // deterministic
      std::set<std::size_t> ds;
      for (auto c : cells) {
        EXPECT_EQ(owner[c], -1) << "cell " << c << " in two shards";
        owner[c] = i;
        load[i] += e.cell_own_units[c];
        ds.insert(f.x.cells[c].dataset);
        pieces.insert({i, f.x.cells[c].dataset});
      }
      for (auto d : ds) load[i] += e.dataset_shared_units[d];
    }
    for (int o : owner) EXPECT_GE(o, 0);  // every cell somewhere
    // 4 equal datasets: with n <= 4 no dataset is split (one piece per shard and dataset), with n > 4 the
    // split pieces are still few: at most one dataset per extra shard.
    if (n <= 4) {
      EXPECT_EQ(pieces.size(), 4u) << n << " shards";
    } else {
      EXPECT_LE(pieces.size(), 4u + static_cast<std::size_t>(n)) << n << " shards";
    }
    const double hi = *std::max_element(load.begin(), load.end()), lo = *std::min_element(load.begin(), load.end());
    if (n == 2 || n == 4) {
      EXPECT_NEAR(hi, lo, 1e-9) << n << " shards";
    }
    if (n == 8) {
      EXPECT_LT(hi, 1.5 * lo) << n << " shards";
    }
  }
}

namespace {

// A hand-made result folder of a features-like pipeline: dataset × noise strengths × repeatability.
const char* kHeader = "cell,cell_id,dataset,attack,param,strength,seed,status,error,repeatability,rms_diag,umbilics_original,seconds\n";
std::string folder(const std::string& name, const std::string& rows, const std::string& table) {
  const auto d = dir(name);
  write(fs::path(d) / "cells.csv", std::string(kHeader) + rows);
  if (!table.empty()) write(fs::path(d) / "fig8_14.csv", table);
  return d;
}
const char* kRows =
    "0,00000000000000a0,Bunny,none,,,1,ok,,1,0,20,0.5\n"
    "1,00000000000000a1,Bunny,noise,strength,0.1,2,ok,,0.9,0.05,20,0.5\n"
    "2,00000000000000a2,Bunny,noise,strength,0.25,3,ok,,0.8,0.12,20,0.5\n"
    "3,00000000000000a3,Bunny,rst,,,4,ok,,1,0,20,0.5\n"
    "4,00000000000000b0,Horse,none,,,5,ok,,1,0,12,0.5\n"
    "5,00000000000000b1,Horse,noise,strength,0.1,6,ok,,0.85,0.05,12,0.5\n"
    "6,00000000000000b2,Horse,noise,strength,0.25,7,ok,,0.5,0.12,12,0.5\n"
    "7,00000000000000b3,Horse,rst,,,8,ok,,1,0,12,0.5\n";
const char* kTable = "dataset,noise (% diag),RST,quantization (bits)\nBunny,0.25,OK,8\nHorse,0.1,OK,10\n";

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto i = s.find(a);
  EXPECT_NE(i, std::string::npos) << a;
  if (i != std::string::npos) s.replace(i, a.size(), b);
  return s;
}

int regress(const std::string& a, const std::string& b, const engine::RegressOptions& o = {}, std::string* out = nullptr) {
  std::ostringstream os;
  const int rc = engine::regress(a, b, o, os);
  if (out) *out = os.str();
  return rc;
}

}  // namespace

TEST(Regress, SameFolderAndSecondsOnlyChangesPass) {
  const auto a = folder("r_a", kRows, kTable);
  EXPECT_EQ(regress(a, a), 0);
  // Wall time is not a result; neither is the cell index (it moves when a config grows).
  std::string rows = kRows;
  for (std::size_t i; (i = rows.find(",0.5\n")) != std::string::npos;) rows.replace(i, 5, ",9.75\r");
  std::replace(rows.begin(), rows.end(), '\r', '\n');
  const auto b = folder("r_b", rows, kTable);
  std::string out;
  EXPECT_EQ(regress(a, b, {}, &out), 0) << out;
  EXPECT_NE(out.find("no regression"), std::string::npos) << out;
}

TEST(Regress, WorseMetricBeyondToleranceFails) {
  const auto a = folder("w_a", kRows, kTable);
  const auto b = folder("w_b", replace(kRows, "0.8,0.12", "0.7,0.12"), kTable);  // repeatability 0.8 → 0.7
  std::string out;
  EXPECT_EQ(regress(a, b, {}, &out), 1);
  EXPECT_NE(out.find("0.8 -> 0.7"), std::string::npos) << out;
  EXPECT_NE(out.find("Bunny / noise strength=0.25"), std::string::npos) << out;
  engine::RegressOptions loose;
  loose.tolerance = 0.2;  // 12.5 % change within 20 %
  EXPECT_EQ(regress(a, b, loose), 0);
  engine::RegressOptions col;
  col.column_tolerance["repeatability"] = 0.13;
  EXPECT_EQ(regress(a, b, col), 0);
  col.column_tolerance["repeatability"] = 0.12;
  EXPECT_EQ(regress(a, b, col), 1);
  // The reverse direction is an improvement, not a regression.
  std::string back;
  EXPECT_EQ(regress(b, a, {}, &back), 0);
  EXPECT_NE(back.find("BETTER (1)"), std::string::npos) << back;
  // Distortion: lower is better.
  const auto c = folder("w_c", replace(kRows, "0.9,0.05", "0.9,0.04"), kTable);
  EXPECT_EQ(regress(a, c), 0);
  EXPECT_EQ(regress(c, a), 1);
}

TEST(Regress, FailedMissingAndUnknownColumns) {
  const auto a = folder("f_a", kRows, kTable);
  const auto failed = folder("f_b", replace(kRows, "7,ok,,0.5,0.12,12", "7,failed,attack: boom,,,"), kTable);
  std::string out;
  EXPECT_EQ(regress(a, failed, {}, &out), 1);
  EXPECT_NE(out.find("ok -> failed (attack: boom)"), std::string::npos) << out;
  EXPECT_EQ(regress(failed, a), 0);  // failed → ok is better
  const auto missing = folder("f_c", replace(kRows, "3,00000000000000a3,Bunny,rst,,,4,ok,,1,0,20,0.5\n", ""), kTable);
  EXPECT_EQ(regress(a, missing, {}, &out), 1);
  EXPECT_NE(out.find("1 missing"), std::string::npos) << out;
  EXPECT_EQ(regress(missing, a, {}, &out), 0);  // an added cell is reported, not a regression
  EXPECT_NE(out.find("1 added"), std::string::npos) << out;
  // umbilics_original has no known direction: reported as changed, a regression only when strict.
  const auto unknown = folder("f_d", replace(kRows, "0.05,20,0.5", "0.05,21,0.5"), kTable);
  EXPECT_EQ(regress(a, unknown, {}, &out), 0);
  EXPECT_NE(out.find("CHANGED (1)"), std::string::npos) << out;
  engine::RegressOptions strict;
  strict.strict = true;
  EXPECT_EQ(regress(a, unknown, strict), 1);
  EXPECT_EQ(regress(a, (kTmp / "nowhere").string()), 2);
}

TEST(Regress, TableEntriesCompareAsThresholds) {
  const auto a = folder("t_a", kRows, kTable);
  auto with_table = [](const std::string& name, const std::string& t) { return folder(name, kRows, t); };
  // A smaller largest-passing strength is worse, a larger one better.
  EXPECT_EQ(regress(a, with_table("t_b", replace(kTable, "Bunny,0.25", "Bunny,0.1"))), 1);
  EXPECT_EQ(regress(a, with_table("t_c", replace(kTable, "Horse,0.1", "Horse,0.25"))), 0);
  // Even the weakest setting failing ("<s0") is the worst; OK → fail is worse.
  EXPECT_EQ(regress(a, with_table("t_d", replace(kTable, "Horse,0.1", "Horse,<0.1"))), 1);
  // Two entries both below the tested range are not comparable: changed, not better.
  const auto below = with_table("t_j", replace(kTable, "Horse,0.1", "Horse,<0.1"));
  std::string out;
  EXPECT_EQ(regress(below, with_table("t_k", replace(kTable, "Horse,0.1", "Horse,<0.05")), {}, &out), 0);
  EXPECT_NE(out.find("better: 0"), std::string::npos) << out;
  EXPECT_EQ(regress(a, with_table("t_e", replace(kTable, "Bunny,0.25,OK", "Bunny,0.25,fail"))), 1);
  // Quantization runs downwards: 8 bits still passing is more robust than 10.
  EXPECT_EQ(regress(a, with_table("t_f", replace(kTable, "OK,8", "OK,10"))), 1);
  EXPECT_EQ(regress(a, with_table("t_g", replace(kTable, "OK,10", "OK,8"))), 0);
  // A row (dataset) or the whole table missing is a regression.
  EXPECT_EQ(regress(a, with_table("t_h", "dataset,noise (% diag),RST,quantization (bits)\nBunny,0.25,OK,8\n")), 1);
  EXPECT_EQ(regress(a, folder("t_i", kRows, "")), 1);
}

TEST(Report, DrawsOneFigurePerSweptAttackAndAPage) {
  const auto a = folder("rep", kRows, kTable);
  engine::ReportSummary s;
  try {
    s = engine::make_report(a);
  } catch (const engine::GnuplotMissing& e) {
    GTEST_SKIP() << "gnuplot is not installed: " << e.what();
  }
  EXPECT_EQ(s.metric, "repeatability");
  ASSERT_EQ(s.figures.size(), 1u);  // noise only: none and rst have no strength
  const std::string png = engine::read_file(s.figures[0]);
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string svg = engine::read_file(a + "/report/noise.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("Horse"), std::string::npos);  // legend: one line per dataset
  const std::string dat = engine::read_file(a + "/report/data/noise.dat");
  EXPECT_NE(dat.find("0.25 0.5 0.12"), std::string::npos) << dat;  // Horse at 0.25: repeatability, rms_diag
  EXPECT_NE(dat.find("\n0 1 0\n"), std::string::npos) << dat;  // strength 0: the unattacked (none) cell
  const std::string html = engine::read_file(s.html);
  EXPECT_NE(html.find("Fig 8.14 of the chapter"), std::string::npos);
  EXPECT_NE(html.find("<img src='noise.png'"), std::string::npos);
  EXPECT_NE(html.find("<td>130</td>"), std::string::npos);  // the paper's Bunny smoothing entry
  engine::ReportOptions none;
  none.gnuplot = "/nonexistent/gnuplot";
  std::ostringstream log;
  EXPECT_EQ(engine::report(a, none, log), 2);
  EXPECT_NE(log.str().find("gnuplot"), std::string::npos);
}

// A watermark-like result folder with two swept stage parameters (configs/fig8_16.yaml's shape): per dataset,
// first ∈ {20, 50} × strength ∈ {0.1, 0.3}, an unattacked and a noise cell each. The noise cells carry other
// distortion values, so a figure drawn from them (rather than from the embeddings' `none` cells) shows.
std::string sweep_folder(const std::string& name) {
  std::string csv = "cell,cell_id,dataset,attack,param,strength,seed,status,error,ber,mrms_diag,hausdorff_diag,watermark.first,"
                    "watermark.strength,watermark.key,seconds\n";
  int cell = 0;
  for (const char* ds : {"A", "B"})
    for (int first : {20, 50})
      for (double strength : {0.1, 0.3})
        for (const char* attack : {"none", "noise"}) {
          const bool none = std::string(attack) == "none";
          // mrms = strength / first * 10 (+1 on B), hausdorff = 10 * mrms: distinct, exact in decimal.
          const double mrms = strength * 10 / first + (std::string(ds) == "B" ? 1 : 0);
          std::ostringstream row;
          row << cell << "," << std::hex << 0xc0 + cell << std::dec << "," << ds << "," << attack << "," << (none ? "" : "strength")
              << "," << (none ? "" : "0.1") << ",1,ok,,0.25," << (none ? mrms : 99.0) << "," << (none ? 10 * mrms : 99.0) << ","
              << first << "," << strength << "," << (std::string(ds) == "A" ? "k1" : "k2") << ",0.5\n";
          csv += row.str();
          ++cell;
        }
  const auto d = dir(name);
  write(fs::path(d) / "cells.csv", csv);
  return d;
}

TEST(Report, DrawsDistortionAgainstEachSweptParameter) {
  const auto a = sweep_folder("sweep");
  engine::ReportOptions o;
  o.parameter_docs["watermark.first"] = "first watermarked eigenvector (the lowest carry the shape; Fig 8.16's 'force')";
  engine::ReportSummary s;
  try {
    s = engine::make_report(a, o);
  } catch (const engine::GnuplotMissing& e) {
    GTEST_SKIP() << "gnuplot is not installed: " << e.what();
  }
  // noise (ber, one strength) + one figure per numeric swept parameter; watermark.key (text) has none.
  ASSERT_EQ(s.figures.size(), 3u);
  for (const char* stem : {"distortion_vs_watermark_first", "distortion_vs_watermark_strength"}) {
    const std::string png = engine::read_file(a + "/report/" + stem + ".png");
    ASSERT_GT(png.size(), 1000u) << stem;
    EXPECT_EQ(png.substr(1, 3), "PNG") << stem;
    EXPECT_NE(engine::read_file(a + "/report/" + stem + ".svg").find("<svg"), std::string::npos) << stem;
  }
  EXPECT_FALSE(fs::exists(a + "/report/distortion_vs_watermark_key.png"));
  // The data: one block per dataset × value of the other swept parameters (the text column `key` is one of
  // them), x ascending, MRMS and Hausdorff of the unattacked cells only.
  const std::string first = engine::read_file(a + "/report/data/distortion_vs_watermark_first.dat");
  EXPECT_NE(first.find("# A watermark.strength=0.1 watermark.key=k1\n# watermark.first mrms_diag hausdorff_diag\n20 0.05 0.5\n"
                       "50 0.02 0.2\n"),
            std::string::npos)
      << first;
  EXPECT_NE(first.find("# B watermark.strength=0.3 watermark.key=k2\n# watermark.first mrms_diag hausdorff_diag\n20 1.15 11.5\n"
                       "50 1.06 10.6\n"),
            std::string::npos)
      << first;
  EXPECT_EQ(first.find("99"), std::string::npos) << "noise cells are not the embedding's distortion\n" << first;
  const std::string strength = engine::read_file(a + "/report/data/distortion_vs_watermark_strength.dat");
  EXPECT_NE(strength.find("# B watermark.first=50 watermark.key=k2\n# watermark.strength mrms_diag hausdorff_diag\n0.1 1.02 10.2\n"
                          "0.3 1.06 10.6\n"),
            std::string::npos)
      << strength;
  // Axis and title: the parameter's meaning (cut to its first clause on the axis), the distance's unit.
  const std::string gp = engine::read_file(a + "/report/data/distortion_vs_watermark_first.gp");
  EXPECT_NE(gp.find("set xlabel 'watermark.first (first watermarked eigenvector)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'MRMS distance (% of bbox diagonal)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("set ylabel 'Hausdorff distance (% of bbox diagonal)'"), std::string::npos) << gp;
  EXPECT_NE(gp.find("title 'A watermark.strength=0.1 watermark.key=k1'"), std::string::npos) << gp;
  // The page shows both figures and their numbers.
  const std::string html = engine::read_file(s.html);
  EXPECT_NE(html.find("<img src='distortion_vs_watermark_first.png'"), std::string::npos);
  EXPECT_NE(html.find("<img src='distortion_vs_watermark_strength.png'"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>B watermark.first=50 watermark.key=k2</td><td>0.3</td><td>1.06</td><td>10.6</td></tr>"),
            std::string::npos)
      << html;
  // A features-like folder (no mrms_diag) gets no distortion figure.
  const auto f = folder("rep_plain", kRows, kTable);
  for (const auto& fig : engine::make_report(f).figures) EXPECT_EQ(fig.find("distortion_vs_"), std::string::npos) << fig;
}

// A suite folder (`run` with several configs): members compared by name.
TEST(Regress, SuiteComparesEveryMemberByName) {
  const auto base = dir("suite_base"), same = dir("suite_same"), worse = dir("suite_worse"), gone = dir("suite_gone");
  for (const auto& d : {base, same, worse, gone}) write(fs::path(d) / "features" / "cells.csv", std::string(kHeader) + kRows);
  for (const auto& d : {base, same, worse}) write(fs::path(d) / "features" / "fig8_14.csv", kTable);
  write(fs::path(gone) / "features" / "fig8_14.csv", kTable);
  const std::string wm = "cell,cell_id,dataset,attack,param,strength,seed,status,error,ber,seconds\n0,e0,Bunny,none,,,1,ok,,0.375,1\n";
  for (const auto& d : {base, same}) write(fs::path(d) / "watermark" / "cells.csv", wm);
  write(fs::path(worse) / "watermark" / "cells.csv", replace(wm, "0.375", "0.40625"));  // two bits of 64 more
  std::string out;
  EXPECT_EQ(regress(base, same, {}, &out), 0) << out;
  EXPECT_NE(out.find("9 cells"), std::string::npos) << out;  // 8 + 1
  EXPECT_EQ(regress(base, worse, {}, &out), 1) << out;
  EXPECT_NE(out.find("watermark/cell 0 (Bunny / none"), std::string::npos) << out;
  EXPECT_EQ(regress(base, gone, {}, &out), 1) << out;  // the watermark folder is missing
  EXPECT_NE(out.find("watermark/  result folder: present -> missing"), std::string::npos) << out;
  // BER moves by whole bits of the payload: an absolute tolerance of 0.02 lets one (1/64) through, not two.
  engine::RegressOptions bits;
  bits.column_absolute["ber"] = 0.02;
  EXPECT_EQ(regress(base, worse, bits), 1);
  write(fs::path(worse) / "watermark" / "cells.csv", replace(wm, "0.375", "0.390625"));
  EXPECT_EQ(regress(base, worse, bits), 0);
  EXPECT_EQ(regress(base, worse), 1);
}

TEST(Cells, HeaderRefusesAColumnTwice) {
  Fake f;
  EXPECT_NO_THROW(engine::cells_header(f.x, f.p));
  f.p.columns.push_back("strength");  // the attack's sweep value is a lead column already
  EXPECT_THROW(engine::cells_header(f.x, f.p), std::logic_error);
}

TEST(Slurm, ScriptsShardTheGridAndMergeAfterIt) {
  const Fake f;
  const auto d = dir("slurm");
  write(fs::path(d) / "ops.yaml", kConfig);
  engine::SlurmOptions o;
  o.tasks = 3;
  o.config = d + "/ops.yaml";
  o.binary = "/usr/bin/true";
  o.output = d + "/out";
  o.overrides = {"reps=2"};
  const auto s = engine::write_slurm_scripts(f.x, f.p, o);
  const std::string a = engine::read_file(s.array_script), m = engine::read_file(s.merge_script);
  EXPECT_NE(a.find("#SBATCH --array=0-2\n"), std::string::npos) << a;
  EXPECT_NE(a.find("--shard \"$I/3\""), std::string::npos) << a;
  EXPECT_NE(a.find("--set 'reps=2'"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --time=0:05:00"), std::string::npos) << a;  // tiny grid: the floor
  EXPECT_NE(m.find(" merge '" + s.shard_root + "/shard-0' '" + s.shard_root + "/shard-1' '" + s.shard_root + "/shard-2'"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("--output '" + fs::absolute(o.output).lexically_normal().string() + "'"), std::string::npos) << m;
}
