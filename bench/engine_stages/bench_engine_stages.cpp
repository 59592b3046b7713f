// Throughput of the stages every experiment cell runs: load_mesh, each attack of the watermarking benchmark
// (chapter §8.5, Figs 8.14–8.15) at a representative strength, the METRO surface distance that measures
// their distortion, and the triangle BVH under it (build, then closest-point queries one by one).
//
//   bench_engine_stages [--benchmark_* flags] [mesh]        (or env UMBI_BENCH_MESH=mesh)
//
// Default mesh: bunny00.off (37 706 vertices) from UMBI_DEFAULT_DATA_DIR (the setup script's CGAL data),
// else the same file where bench_curvature also looks for it, else horse.off (48 485 vertices) from the
// shared read-only data. Every figure is also given as vertices/s of the INPUT mesh (items_per_second and
// the "vertices/s" counter), so stages of very different kinds can be compared per vertex of the model.
// Extra facts (output size, sample count) go in the label, not in counters: the CSV reporter of Google
// Benchmark 1.7 aborts unless every run has the same set of counters.
//
// Which clock: every stage here but the distance runs on the calling thread, so it is timed by that thread's
// CPU time (Google Benchmark's default), which a loaded shared machine inflates far less than wall time; the
// rates are then "vertices per second of one core". The distance is TBB-parallel, where the main thread's CPU
// time would leave out the other workers: it is timed by wall clock (UseRealTime, so its rates are per
// elapsed second at the available threads), and its CPU column is the whole process's (MeasureProcessCPUTime).
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "mesh/mesh.hpp"
#include "mesh/random.hpp"
#include "metrics/bvh.hpp"
#include "metrics/metrics.hpp"

#include <benchmark/benchmark.h>
#include <tbb/info.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

using namespace umbi;
namespace at = umbi::attacks;
namespace mt = umbi::metrics;

namespace {

constexpr std::uint64_t kSeed = 20260613;  // one fixed seed: every run attacks the same way

// Mesh path: the command line (what Google Benchmark left of it), then UMBI_BENCH_MESH, then the defaults.
std::string choose_mesh(int argc, char** argv) {
  if (argc > 1) return argv[1];
  if (const char* env = std::getenv("UMBI_BENCH_MESH"); env && *env) return env;
  if (const std::string p = std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off"; std::filesystem::exists(p)) return p;
  return std::string(UMBI_SHARED_DATA) + "/horse.off";
}

// items_per_second and the explicit "vertices/s" counter, both per vertex of the input mesh.
void set_vertex_rate(benchmark::State& state, std::size_t nv) {
  state.SetItemsProcessed(state.iterations() * static_cast<benchmark::IterationCount>(nv));
  state.counters["vertices/s"] = benchmark::Counter(static_cast<double>(nv), benchmark::Counter::kIsIterationInvariantRate);
}

struct Fixture {
  std::string path;
  Mesh mesh;   // as loaded (LoadOptions defaults)
  Mesh noisy;  // noise 0.1 % of the diagonal: the "attacked copy" for the distance and the BVH queries
  mt::TriangleBVH bvh;     // over `mesh`, for the closest-point queries
  std::vector<Vec3> box;   // far query points (see register_all)
};

at::AttackOptions attack(const std::string& type, double strength) {
  at::AttackOptions o;
  o.type = type;
  o.strength = strength;
  return o;
}

struct AttackCase {
  std::string name;  // benchmark name suffix
  at::AttackOptions options;
};

std::vector<AttackCase> attack_cases() {
  std::vector<AttackCase> c;
  c.push_back({"noise/0.1%diag", attack("noise", 0.1)});
  c.push_back({"smoothing/10it_l0.1", attack("smoothing", 10)});
  c.push_back({"smoothing/100it_l0.1", attack("smoothing", 100)});
  c.push_back({"decimation/15%", attack("decimation", 15)});
  c.push_back({"decimation/50%", attack("decimation", 50)});
  at::AttackOptions loop = attack("subdivision", 1);
  loop.scheme = "loop";
  c.push_back({"subdivision/loop_1", loop});
  at::AttackOptions mid = attack("subdivision", 1);
  mid.scheme = "midpoint";
  c.push_back({"subdivision/midpoint_1", mid});
  c.push_back({"rst", attack("rst", 0)});
  c.push_back({"cropping/10%area", attack("cropping", 10)});
  c.push_back({"quantization/10bits", attack("quantization", 10)});
  c.push_back({"reorder", attack("reorder", 0)});
  for (const auto& k : c) at::validate_attack_options(k.options);  // a typo here should stop the run, not a cell
  return c;
}

void register_all(Fixture& fx) {
  const std::size_t nv = fx.mesh.nv();

  benchmark::RegisterBenchmark("load_mesh", [&fx, nv](benchmark::State& state) {
    for (auto _ : state) {
      LoadedMesh lm = load_mesh(fx.path);
      benchmark::DoNotOptimize(lm.mesh.V.data());
    }
    set_vertex_rate(state, nv);
  })->Unit(benchmark::kMillisecond)->MinTime(0.5);

  for (const AttackCase& c : attack_cases()) {
    benchmark::RegisterBenchmark(("attack/" + c.name).c_str(), [&fx, nv, o = c.options](benchmark::State& state) {
      std::size_t out_nv = 0;
      for (auto _ : state) {
        at::AttackResult r = at::apply_attack(fx.mesh, o, kSeed);
        out_nv = r.mesh.nv();
        benchmark::DoNotOptimize(r.mesh.V.data());
      }
      set_vertex_rate(state, nv);
      state.SetLabel("out " + std::to_string(out_nv) + " v");
    })->Unit(benchmark::kMillisecond)->MinTime(0.5);
  }

  // METRO distance at its default sampling (DistanceOptions{}: ≥ 200 000 face samples per direction plus the
  // vertices), between the mesh and its noisy copy: both BVH builds, both sampling directions.
  benchmark::RegisterBenchmark("surface_distance/noise_0.1%", [&fx, nv](benchmark::State& state) {
    mt::DistanceResult d;
    for (auto _ : state) {
      d = mt::surface_distance(fx.mesh, fx.noisy);
      benchmark::DoNotOptimize(d.rms);
    }
    set_vertex_rate(state, nv);
    char label[96];
    std::snprintf(label, sizeof label, "%zu samples, rms %.4g %% diag", d.samples, d.rms_diag);
    state.SetLabel(label);
  })->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime()->MinTime(1.0);

  benchmark::RegisterBenchmark("bvh/build", [&fx, nv](benchmark::State& state) {
    for (auto _ : state) {
      mt::TriangleBVH bvh(fx.mesh);
      benchmark::DoNotOptimize(bvh.num_nodes());
    }
    set_vertex_rate(state, nv);
    state.SetLabel(std::to_string(fx.mesh.nf()) + " faces");
  })->Unit(benchmark::kMillisecond)->MinTime(0.5);

  // Closest-point queries, serial, ONE QUERY PER ITERATION (so "Time" is the time per query), cycling through a
  // query set: near = the noisy copy's vertices (what the distance asks: points within 0.1 % of the diagonal
  // of the surface); box = uniform points in the bounding box grown by 10 % per side (far queries, where the
  // pruning is weakest). Here vertices/s = queries/s.
  fx.bvh.build(fx.mesh);
  {
    const BBox bb = bounding_box(fx.mesh);
    const Vec3 pad = 0.1 * (bb.hi - bb.lo);
    const Vec3 lo = bb.lo - pad, ext = (bb.hi - bb.lo) + 2 * pad;
    Rng rng(mix_seed(kSeed, hash_string("bvh/box")));
    fx.box.reserve(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + rng.uniform() * ext[a];
      fx.box.push_back(p);
    }
  }
  for (const auto& [name, queries] : {std::pair<const char*, const std::vector<Vec3>*>{"bvh/closest/near", &fx.noisy.V},
                                      std::pair<const char*, const std::vector<Vec3>*>{"bvh/closest/box", &fx.box}}) {
    benchmark::RegisterBenchmark(name, [bvh = &fx.bvh, queries](benchmark::State& state) {
      const std::size_t nq = queries->size();
      std::size_t i = 0;
      for (auto _ : state) {
        mt::ClosestHit h = bvh->closest((*queries)[i]);
        benchmark::DoNotOptimize(h);
        if (++i == nq) i = 0;
      }
      set_vertex_rate(state, 1);
      state.SetLabel(std::to_string(nq) + " query points, cycled");
    })->Unit(benchmark::kMicrosecond)->MinTime(0.5);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // removes the --benchmark_* flags; what is left may name the mesh
  if (argc > 2) {
    std::fprintf(stderr, "usage: %s [--benchmark_* flags] [mesh]\n", argv[0]);
    return 2;
  }
  static Fixture fx;
  try {
    fx.path = choose_mesh(argc, argv);
    const LoadedMesh lm = load_mesh(fx.path);
    fx.mesh = lm.mesh;
    fx.noisy = at::apply_attack(fx.mesh, attack("noise", 0.1), kSeed).mesh;
    // stderr, so that --benchmark_format=csv|json on stdout stays machine-readable.
    std::fprintf(stderr, "mesh %s: %zu vertices, %zu faces, diagonal %.6g, %d threads\n", fx.path.c_str(), fx.mesh.nv(),
                 fx.mesh.nf(), bbox_diagonal(fx.mesh), tbb::info::default_concurrency());
    register_all(fx);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_engine_stages: %s\n", e.what());
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
