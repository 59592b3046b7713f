// The real binary and the real `features` pipeline on a tiny ellipsoid: a run regresses against itself
// with exit 0 and against a deliberately weakened setting with exit 1; two shards merge into exactly the
// single run's cells.csv and fig8_14.csv; report draws the figures; and, where Slurm can be installed, a
// job array on a single-node cluster merges to the single run too.
#include "engine/csv.hpp"
#include "engine/merge.hpp"
#include "engine/regress.hpp"
#include "engine/runner.hpp"
#include "engine/slurm.hpp"
#include "pipelines/pipelines.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
extern char** environ;

namespace {

const fs::path kTmp = fs::temp_directory_path() / ("umbi_ops_real_" + std::to_string(::getpid()));

// 2000 jittered vertices (1962 after the jitter's clean-up) and the default 15 scales: ~2 s per run on 2
// cores. (With fewer scales the selection of §8.2.4 keeps no umbilic at all on this mesh.)
const char* kConfig = R"(name: tiny
seed: 3
pipeline: features
datasets:
  - {name: ellipsoid, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 2000, sampling: jittered}}
attacks:
  - {type: none}
  - {type: noise, strength: [0.02, 0.3]}
  - {type: rst}
parameters:
  metrics.samples: 20000
)";

int run(const std::string& binary, const std::vector<std::string>& args, std::string* output = nullptr) {
  fs::create_directories(kTmp);
  const std::string log = (kTmp / "log.txt").string();
  std::vector<std::string> a = {binary};
  a.insert(a.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0) << binary;
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string out = engine::read_file(log);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string without_seconds(const std::string& path) {
  auto t = engine::Table::load(path);
  const int s = t.column("seconds");
  for (auto& row : t.rows) row.erase(row.begin() + s);
  t.header.erase(t.header.begin() + s);
  return t.to_csv();
}

// One shared fixture: the baseline run is reused by every test of this file.
class RealOps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kTmp);
    fs::create_directories(kTmp);
    config_ = (kTmp / "tiny.yaml").string();
    std::ofstream(config_) << kConfig;
    base_ = (kTmp / "base").string();
    std::string out;
    base_rc_ = run(UMBI_BINARY, {"run", config_, "--output", base_, "--threads", "2", "--no-progress"}, &out);
    base_log_ = out;
  }
  static void TearDownTestSuite() { fs::remove_all(kTmp); }
  void SetUp() override { ASSERT_EQ(base_rc_, 0) << base_log_; }
  static std::string config_, base_, base_log_;
  static int base_rc_;
};
std::string RealOps::config_, RealOps::base_, RealOps::base_log_;
int RealOps::base_rc_ = -1;

}  // namespace

TEST_F(RealOps, RegressAgainstItselfPassesAndAgainstAWeakenedSettingFails) {
  const std::string same = (kTmp / "same").string(), weak = (kTmp / "weak").string();
  std::string out;
  ASSERT_EQ(run(UMBI_BINARY, {"run", config_, "--output", same, "--threads", "1", "--no-progress"}, &out), 0) << out;
  std::ostringstream rep;
  EXPECT_EQ(engine::regress(base_, same, {}, rep), 0) << rep.str();  // 1 vs 2 threads: same digits
  // Only the top-ranked umbilic kept (umbilics.max_selected = 1): under noise 0.3 % the attacked mesh's top
  // point is another of the four, so that cell's repeatability falls 1 → 0. (The selection's own defaults
  // absorb every other weakening tried on this mesh: N = 0.1 %, no filtering, no score rule.)
  ASSERT_EQ(run(UMBI_BINARY, {"run", config_, "--output", weak, "--set", "umbilics.max_selected=1", "--no-progress"}, &out), 0) << out;
  const auto r = engine::compare_results(base_, weak, {});
  EXPECT_TRUE(r.regression());
  bool repeatability_worse = false;
  for (const auto& f : r.worse) repeatability_worse |= f.column == "repeatability";
  EXPECT_TRUE(repeatability_worse);
  // The same through the command line: exit 1, and the report names the column.
  EXPECT_EQ(run(UMBI_BINARY, {"regress", "--baseline", base_, "--current", weak}, &out), 1) << out;
  EXPECT_NE(out.find("repeatability"), std::string::npos) << out;
  EXPECT_NE(out.find("REGRESSION"), std::string::npos) << out;
  EXPECT_EQ(run(UMBI_BINARY, {"regress", "--baseline", base_, "--current", same}, &out), 0) << out;
}

TEST_F(RealOps, ShardsMergeToTheSingleRunsCsvAndTable) {
  std::vector<std::string> shards;
  std::string out;
  for (int i = 0; i < 2; ++i) {
    shards.push_back((kTmp / ("shard" + std::to_string(i))).string());
    ASSERT_EQ(run(UMBI_BINARY, {"run", config_, "--shard", std::to_string(i) + "/2", "--output", shards.back(), "--no-progress"}, &out), 0)
        << out;
  }
  const std::string merged = (kTmp / "merged").string();
  ASSERT_EQ(run(UMBI_BINARY, {"merge", shards[0], shards[1], "--config", config_, "--output", merged}, &out), 0) << out;
  EXPECT_EQ(without_seconds(merged + "/cells.csv"), without_seconds(base_ + "/cells.csv"));
  EXPECT_EQ(engine::read_file(merged + "/fig8_14.csv"), engine::read_file(base_ + "/fig8_14.csv"));
  // The merged folder's manifest lets a second merge (here: merged with a shard) run without --config.
  const std::string again = (kTmp / "again").string();
  ASSERT_EQ(run(UMBI_BINARY, {"merge", merged, shards[1], "--output", again}, &out), 0) << out;
  EXPECT_EQ(engine::read_file(again + "/fig8_14.csv"), engine::read_file(base_ + "/fig8_14.csv"));
  // A folder of another grid cannot be merged in.
  const std::string other = (kTmp / "other").string();
  fs::create_directories(other);
  std::ofstream(other + "/cells.csv") << "cell,cell_id,status\n0,x,ok\n";
  EXPECT_EQ(run(UMBI_BINARY, {"merge", merged, other, "--output", again}, &out), 2) << out;
  EXPECT_NE(out.find("other columns"), std::string::npos) << out;
}

TEST_F(RealOps, ValidateCostAndReport) {
  auto app = umbi::app::make_application();
  const auto x = engine::load_experiment_file(config_, engine::application_schema(app));
  const auto e = engine::estimate_cost(x, app.pipelines.at("features"));
  // The model's instance count is the run's "artefact nodes" count (logged by run).
  EXPECT_NE(base_log_.find(std::to_string(e.instances) + " artefact nodes"), std::string::npos) << e.instances << "\n" << base_log_;
  EXPECT_NEAR(e.dataset_scale[0], 0.2, 1e-12);  // 2000 of the reference 10000 vertices
  std::string out;
  const int rc = run(UMBI_BINARY, {"report", base_}, &out);
  if (rc == 2 && out.find("gnuplot") != std::string::npos) GTEST_SKIP() << "gnuplot is not installed: " << out;
  ASSERT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::exists(base_ + "/report/noise.png"));
  EXPECT_TRUE(fs::exists(base_ + "/report/noise.svg"));
  EXPECT_NE(engine::read_file(base_ + "/report/index.html").find("fig8_14.csv (this run)"), std::string::npos);
}

// A real single-node Slurm cluster (tools/slurm/cluster.sh, Debian's slurmctld/slurmd/munge on loopback):
// `umbibatch slurm --submit` runs a 2-task array and the dependent merge job, whose result must equal the
// single-machine run. Skipped, saying why, where Slurm cannot be installed; the cluster is always stopped.
TEST_F(RealOps, SlurmJobArrayMergesToTheSingleRun) {
  const std::string cluster = "/tmp/umbi-slurm-" + std::to_string(::getpid());
  const std::string script = UMBI_SLURM_CLUSTER;
  struct Stop {
    std::string cmd;
    ~Stop() { (void)std::system(cmd.c_str()); }
  } stop{script + " stop " + cluster + " >/dev/null 2>&1"};
  const int st = std::system((script + " start " + cluster + " >" + (kTmp / "cluster.log").string() + " 2>&1").c_str());
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  const std::string clog = engine::read_file((kTmp / "cluster.log").string());
  if (rc == 3) GTEST_SKIP() << "Slurm cannot be installed or run here: " << clog;
  ASSERT_EQ(rc, 0) << clog;
  ::setenv("SLURM_CONF", (cluster + "/slurm.conf").c_str(), 1);
  const std::string out = (kTmp / "slurm_out").string();
  std::string log;
  ASSERT_EQ(run(UMBI_BINARY, {"slurm", config_, "--tasks", "2", "--cpus", "1", "--mem", "1000", "--output", out, "--submit"}, &log), 0)
      << log;
  EXPECT_NE(log.find("submitted merge job"), std::string::npos) << log;
  // Wait for the queue to drain (array, then merge), at most 90 s.
  const auto t0 = std::chrono::steady_clock::now();
  std::string q;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    FILE* f = ::popen("squeue -h -o %i 2>&1", "r");
    ASSERT_NE(f, nullptr);
    char buf[256];
    q.clear();
    while (std::fgets(buf, sizeof buf, f)) q += buf;
    ::pclose(f);
    if (q.empty()) break;
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(90)) << "jobs still queued: " << q;
  }
  ASSERT_TRUE(fs::exists(out + "/cells.csv")) << "merge job wrote nothing; logs in " << out << "/slurm";
  EXPECT_EQ(without_seconds(out + "/cells.csv"), without_seconds(base_ + "/cells.csv"));
  EXPECT_EQ(engine::read_file(out + "/fig8_14.csv"), engine::read_file(base_ + "/fig8_14.csv"));
  EXPECT_TRUE(fs::exists(out + "/shards/shard-0/cells.csv"));
  EXPECT_TRUE(fs::exists(out + "/shards/shard-1/cells.csv"));
}

// The watermark part of the nightly (configs/nightly_watermark.yaml) in small: embed → attack → blind detect
// on the shared collection's 3485-vertex bunny, 2 cells, one embedding round (~3 s a run). A re-run at 1
// thread regresses against the 2-thread run with exit 0; cells three times wider than the default's floor
// (watermark.disk_step 1.5 instead of 0.5 × the disk's rms feature) move the features further, so the
// embedding's distortion (mrms_diag, lower is better) is worse: exit 1 (measured, session 20: MRMS 0.042 %
// against 0.035 %; watermark.cells 4 instead of 32 changes nothing here, as the floor already sets most cells).
TEST(RealOpsWatermark, RegressAgainstItselfPassesAndAgainstAMoreVisibleMarkFails) {
  const fs::path data = UMBI_TEST_SHARED_DATA;
  if (!fs::exists(data / "bunny-libigl.off")) GTEST_SKIP() << "needs the shared collection (bunny-libigl.off) in " << data;
  const fs::path tmp = kTmp / "watermark";
  fs::create_directories(tmp);
  const std::string config = (tmp / "tiny_watermark.yaml").string();
  std::ofstream(config) << "name: tiny_watermark\nseed: 3\npipeline: watermark\ndatasets: [{name: bunny, path: bunny-libigl.off}]\n"
                           "attacks: [{type: none}, {type: noise, strength: 0.1}]\n"
                           "parameters: {watermark.key: tiny, watermark.rounds: 1}\n";
  auto run_into = [&](const std::string& name, std::vector<std::string> extra) {
    std::vector<std::string> args = {"--data-root", data.string(), "run", config, "--output", (tmp / name).string(), "--no-progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::string out;
    EXPECT_EQ(run(UMBI_BINARY, args, &out), 0) << out;
    return (tmp / name).string();
  };
  const std::string base = run_into("base", {"--threads", "2"}), same = run_into("same", {"--threads", "1"});
  const std::string weak = run_into("weak", {"--set", "watermark.disk_step=1.5"});
  std::string out;
  EXPECT_EQ(run(UMBI_BINARY, {"regress", "--baseline", base, "--current", same}, &out), 0) << out;
  EXPECT_NE(out.find("2 matched"), std::string::npos) << out;
  // Whatever the blind BER does, the distortion is worse: the report names it.
  EXPECT_EQ(run(UMBI_BINARY, {"regress", "--baseline", base, "--current", weak, "--absolute-column", "ber=0.02"}, &out), 1) << out;
  EXPECT_NE(out.find("mrms_diag"), std::string::npos) << out;
  const auto r = engine::compare_results(base, weak, {});
  bool mrms_worse = false;
  for (const auto& f : r.worse) mrms_worse |= f.column == "mrms_diag";
  EXPECT_TRUE(mrms_worse);
  fs::remove_all(kTmp);  // with run()'s log; the features fixture has removed its own runs already
}
