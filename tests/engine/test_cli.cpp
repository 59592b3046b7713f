// The umbibatch binary end to end: exit codes, config errors, and resume after kill -9.
#include "engine/csv.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace fs = std::filesystem;
extern char** environ;

namespace {

const fs::path kTmp = fs::temp_directory_path() / ("umbi_cli_" + std::to_string(::getpid()));

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(kTmp);
  const auto p = kTmp / name;
  std::ofstream(p) << text;
  return p.string();
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  std::vector<std::string> a = {UMBI_BINARY};
  a.insert(a.end(), args.begin(), args.end());
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int run(const std::vector<std::string>& args, std::string* output = nullptr) {
  const std::string log = (kTmp / "log.txt").string();
  fs::create_directories(kTmp);
  const pid_t pid = spawn(args, log);
  int status = 0;
  waitpid(pid, &status, 0);
  if (output) *output = engine::read_file(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string without_seconds(const std::string& path) {
  auto t = engine::Table::load(path);
  const int s = t.column("seconds");
  for (auto& row : t.rows) row.erase(row.begin() + s);
  t.header.erase(t.header.begin() + s);
  return t.to_csv();
}

std::size_t rows_in(const std::string& path) {
  if (!fs::exists(path)) return 0;
  std::size_t tail;
  const auto rows = engine::csv_parse(engine::read_file(path), &tail);
  return rows.empty() ? 0 : rows.size() - 1;
}

const char* kGrid = R"(name: killme
seed: 3
pipeline: distortion
datasets:
  - {name: s1, synthetic: {shape: sphere, radius: 1, vertices: 3000}}
  - {name: s2, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 3000, sampling: jittered}}
attacks:
  - {type: noise, strength: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1, 0.11, 0.12]}
  - {type: smoothing, iterations: [1, 2, 3, 4, 5, 6], lambda: 0.1}
parameters:
  metrics.samples: 150000
)";

}  // namespace

TEST(Cli, ConfigErrorsExitTwoWithLocation) {
  std::string out;
  const auto cfg = write("bad.yaml", "name: x\npipeline: distortion\ndatasets: [{name: a, path: a.off}]\nattacks: [{type: none}]\nbogus: 1\n");
  EXPECT_EQ(run({"validate", cfg}, &out), 2);
  EXPECT_NE(out.find("bad.yaml:5:1"), std::string::npos) << out;
  EXPECT_EQ(run({"run", cfg}, &out), 2);
  EXPECT_EQ(run({"frobnicate"}, &out), 2);
  EXPECT_EQ(run({"--help"}, &out), 0);
}

TEST(Cli, FailingDatasetFailsOnlyItsCellsAndExitsOne) {
  const auto cfg = write("mixed.yaml", "name: mixed\npipeline: distortion\noutput: " + (kTmp / "mixed").string() +
                                           "\ndatasets:\n  - {name: good, synthetic: {shape: sphere, vertices: 500}}\n"
                                           "  - {name: missing, path: no/such/file.off}\n"
                                           "attacks: [{type: none}, {type: noise, strength: 0.1}]\n");
  std::string out;
  EXPECT_EQ(run({"run", cfg, "--no-progress"}, &out), 1) << out;
  const auto t = engine::Table::load((kTmp / "mixed" / "cells.csv").string());
  ASSERT_EQ(t.rows.size(), 4u);
  for (const auto& r : t.rows) {
    EXPECT_EQ(r[t.column("status")], r[t.column("dataset")] == "good" ? "ok" : "failed");
    if (r[t.column("dataset")] == "missing") {
      EXPECT_NE(r[t.column("error")].find("no/such/file.off"), std::string::npos);
    }
  }
  EXPECT_NE(out.find("--cell"), std::string::npos) << "the log says how to re-run a failed cell";
}

TEST(Cli, KilledRunResumesToTheSameCsv) {
  const auto cfg = write("kill.yaml", kGrid);
  const std::string ref = (kTmp / "ref").string(), killed = (kTmp / "killed").string();
  ASSERT_EQ(run({"run", cfg, "--output", ref, "--threads", "2", "--no-progress"}), 0);
  // Start again elsewhere, kill -9 once a few rows are on disk, then resume with the same command.
  const pid_t pid = spawn({"run", cfg, "--output", killed, "--threads", "2", "--no-progress"}, (kTmp / "k.log").string());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (rows_in(killed + "/cells.csv") < 5 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::size_t before = rows_in(killed + "/cells.csv");
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed; make the grid larger";
  EXPECT_LT(before, 36u);
  std::string out;
  ASSERT_EQ(run({"run", cfg, "--output", killed, "--threads", "1", "--no-progress"}, &out), 0) << out;
  EXPECT_NE(out.find("resuming"), std::string::npos) << out;
  EXPECT_EQ(without_seconds(ref + "/cells.csv"), without_seconds(killed + "/cells.csv"));
}

TEST(Cli, ValidatePrintsTheGrid) {
  const auto cfg = write("grid.yaml", kGrid);
  std::string out;
  ASSERT_EQ(run({"validate", cfg}, &out), 0) << out;
  EXPECT_NE(out.find("= 36 cells"), std::string::npos) << out;
}

TEST(Cli, InfoAndAttackOnOneFile) {
  const auto good = write("tetra.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const auto bad = write("garbage.off", "OFF\n4 4 0\n0 0 0\n1 0\n");
  std::string out;
  EXPECT_EQ(run({"info", good}, &out), 0) << out;
  EXPECT_NE(out.find("4 vertices"), std::string::npos) << out;
  EXPECT_NE(out.find("chi = 2"), std::string::npos) << out;
  EXPECT_EQ(run({"info", bad}, &out), 1) << out;
  EXPECT_NE(out.find("garbage.off"), std::string::npos) << out;
  const std::string moved = (kTmp / "moved.off").string();
  EXPECT_EQ(run({"attack", good, moved, "--type", "noise", "--strength", "1", "--seed", "5"}, &out), 0) << out;
  EXPECT_TRUE(fs::exists(moved));
  EXPECT_NE(out.find("rms_diag="), std::string::npos) << out;
  EXPECT_EQ(run({"attack", good, moved, "--type", "noise"}, &out), 2) << "noise needs --strength: " << out;
  EXPECT_EQ(run({"attack", good, moved, "--type", "melt", "--strength", "1"}, &out), 2) << out;
}

// `run A.yaml B.yaml` (the nightly's suite): every config is read before anything runs, each experiment writes
// its own folder (with --output: DIR/<last part of its output>), and `regress` compares such suites by member.
TEST(Cli, SuiteRunsEveryConfigIntoItsOwnFolder) {
  auto config = [](const std::string& name, const std::string& extra = "") {
    return write(name + ".yaml", "name: " + name + "\npipeline: distortion\noutput: " + (kTmp / "suite" / name).string() +
                                     "\ndatasets: [{name: s, synthetic: {shape: sphere, vertices: 500}}]\n"
                                     "attacks: [{type: none}, {type: noise, strength: 0.1}]\nparameters: {metrics.samples: 2000}\n" + extra);
  };
  const auto one = config("one"), two = config("two"), bad = config("bad", "bogus: 1\n");
  std::string out;
  EXPECT_EQ(run({"run", one, bad, "--no-progress"}, &out), 2) << out;
  EXPECT_NE(out.find("bad.yaml:7:1"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(kTmp / "suite" / "one" / "cells.csv")) << "a config error anywhere stops the suite before it runs";
  EXPECT_EQ(run({"run", one, one, "--no-progress"}, &out), 2) << out;  // two experiments, one folder
  EXPECT_NE(out.find("as " + one + " does"), std::string::npos) << out;
  EXPECT_EQ(run({"run", one, two, "--cell", "0", "--no-progress"}, &out), 2) << out;
  const std::string d = (kTmp / "suite_out").string();
  ASSERT_EQ(run({"run", one, two, "--output", d, "--no-progress"}, &out), 0) << out;
  EXPECT_EQ(rows_in(d + "/one/cells.csv"), 2u);
  EXPECT_EQ(rows_in(d + "/two/cells.csv"), 2u);
  EXPECT_TRUE(fs::exists(d + "/two/run.yaml"));
  ASSERT_EQ(run({"run", one, two, "--no-progress"}, &out), 0) << out;  // the configs' own outputs
  EXPECT_EQ(run({"regress", "--baseline", d, "--current", (kTmp / "suite").string()}, &out), 0) << out;
  EXPECT_NE(out.find("4 matched"), std::string::npos) << out;
  fs::remove_all(kTmp / "suite" / "two");
  EXPECT_EQ(run({"regress", "--baseline", d, "--current", (kTmp / "suite").string()}, &out), 1) << out;
}
