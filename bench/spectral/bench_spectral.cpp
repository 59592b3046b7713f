// Spectral watermark of one regular patch (§8.4): the cost of the Laplacian basis (dense Eigen at L = 5, 6;
// Spectra shift-invert at L = 7 with 300 eigenpairs), of a cached basis_for_level call, and of embed + read on
// one level-5 patch with the shared basis against the naive reference that recomputes the basis per patch —
// the saving of "one basis for every patch". After the timings, a quality table: triplet BER, margin and RMS
// displacement of the free 3D, min-norm normal and alternating-projection embeddings on a bumpy patch.
//
//   bench_spectral [google-benchmark flags]
#include "mesh/random.hpp"
#include "remesh/remesh.hpp"
#include "spectral/spectral.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

using namespace umbi;
using namespace umbi::spectral;

namespace {

constexpr int kBits = 64, kFirst = 20, kCount = 200;

// regular_triangle(level) on z = 0.05·sin(7x)·cos(5y) + 0.1·(x² + y²) over the unit equilateral triangle,
// rotated and translated (the tests' analytic patch).
Mesh bumpy_patch(int level, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  q.normalize();
  const Vec3 t(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
  Mesh m = remesh::regular_triangle(level);
  const Eigen::Vector2d c1(1, 0), c2(0.5, std::sqrt(3.0) / 2);
  for (Vec3& p : m.V) {
    const Eigen::Vector2d u = p.x() * c1 + p.y() * c2;
    const double z = 0.05 * std::sin(7 * u.x()) * std::cos(5 * u.y()) + 0.1 * u.squaredNorm();
    p = q.toRotationMatrix() * Vec3(u.x(), u.y(), z) + t;
  }
  return m;
}

std::vector<std::uint8_t> payload_bits(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint8_t> b(kBits);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng.next() >> 63);
  return b;
}

EmbedOptions options(int iterations, NormalSolver solver = NormalSolver::kMinNorm) {
  EmbedOptions o;
  o.first = kFirst;
  o.count = kCount;
  o.normal_iterations = iterations;
  o.normal_solver = solver;
  return o;
}

void BM_ComputeBasisDense(benchmark::State& st) {
  const int level = static_cast<int>(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(compute_basis_dense(level, kFirst + kCount));
  st.SetLabel("nv=" + std::to_string(((1 << level) + 1) * ((1 << level) + 2) / 2));
}
BENCHMARK(BM_ComputeBasisDense)->Arg(5)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(1);

// What basis_for_level runs by default (dense at L5, Spectra at L6 / L7 for these counts).
void BM_ComputeBasisAuto(benchmark::State& st) {
  const int level = static_cast<int>(st.range(0)), count = static_cast<int>(st.range(1));
  for (auto _ : st) benchmark::DoNotOptimize(compute_basis(level, count));
}
BENCHMARK(BM_ComputeBasisAuto)->Args({5, 220})->Args({6, 220})->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ComputeBasisSparse(benchmark::State& st) {
  const int level = static_cast<int>(st.range(0)), count = static_cast<int>(st.range(1));
  for (auto _ : st) benchmark::DoNotOptimize(compute_basis_sparse(level, count));
}
BENCHMARK(BM_ComputeBasisSparse)->Args({5, 220})->Args({6, 220})->Args({7, 300})->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_BasisForLevelCached(benchmark::State& st) {
  basis_for_level(5, kFirst + kCount);  // warm
  for (auto _ : st) benchmark::DoNotOptimize(basis_for_level(5, kFirst + kCount));
}
BENCHMARK(BM_BasisForLevelCached);

// Per patch: embed + read with the shared basis (normal_iterations as given).
void BM_EmbedReadCached(benchmark::State& st) {
  const Mesh patch = bumpy_patch(5, 1);
  const auto payload = payload_bits(2);
  const BitLayout layout = bit_layout(3, kFirst, kCount, kBits);
  const EmbedOptions o = options(static_cast<int>(st.range(0)));
  basis_for_level(5, kFirst + kCount);
  for (auto _ : st) {
    const auto basis = basis_for_level(5, kFirst + kCount);
    Mesh marked = patch;
    marked.V = embed(*basis, patch, payload, layout, o);
    benchmark::DoNotOptimize(read(*basis, marked, layout, 0));
  }
}
BENCHMARK(BM_EmbedReadCached)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond);

// Naive reference: the basis recomputed for every patch.
void BM_EmbedReadRecompute(benchmark::State& st) {
  const Mesh patch = bumpy_patch(5, 1);
  const auto payload = payload_bits(2);
  const BitLayout layout = bit_layout(3, kFirst, kCount, kBits);
  const EmbedOptions o = options(static_cast<int>(st.range(0)));
  for (auto _ : st) {
    const SpectralBasis basis = compute_basis(5, kFirst + kCount);
    Mesh marked = patch;
    marked.V = embed(basis, patch, payload, layout, o);
    benchmark::DoNotOptimize(read(basis, marked, layout, 0));
  }
}
BENCHMARK(BM_EmbedReadRecompute)->Arg(0)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(3);

double seconds(const std::function<void()>& f, int reps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

void summary() {
  const auto basis = basis_for_level(5, kFirst + kCount);
  const BitLayout layout = bit_layout(3, kFirst, kCount, kBits);
  const Mesh patch = bumpy_patch(5, 1);
  const auto payload = payload_bits(2);
  const double t_basis = seconds([] { benchmark::DoNotOptimize(compute_basis(5, kFirst + kCount)); }, 2);
  const double t_dense6 = seconds([] { benchmark::DoNotOptimize(compute_basis_dense(6, kFirst + kCount)); }, 1);
  const double t_sparse6 = seconds([] { benchmark::DoNotOptimize(compute_basis_sparse(6, kFirst + kCount)); }, 1);
  std::printf("\nL=6 (2145 vertices), %d eigenpairs: dense %.0f ms, Spectra %.0f ms (%.1fx)\n", kFirst + kCount,
              1e3 * t_dense6, 1e3 * t_sparse6, t_dense6 / t_sparse6);
  const double t_patch = seconds([&] {
    Mesh marked = patch;
    marked.V = embed(*basis, patch, payload, layout, options(8));
    benchmark::DoNotOptimize(read(*basis, marked, layout, 0));
  }, 20);
  std::printf("L=5 (561 vertices, %d triplets): basis %.1f ms, embed(8 normal rounds)+read %.2f ms per patch -> "
              "recomputing the basis per patch would cost %.0fx\n",
              kCount, 1e3 * t_basis, 1e3 * t_patch, (t_basis + t_patch) / t_patch);
  std::printf("\nquality on 4 bumpy level-5 patches, strength 0.5 (triplet BER, min |soft|, RMS displacement %% of diag):\n");
  struct Mode {
    const char* name;
    EmbedOptions o;
  };
  const Mode modes[] = {{"free 3D", options(0)},
                        {"min-norm normal, 8 rounds", options(8)},
                        {"min-norm normal, 32 rounds", options(32)},
                        {"alternating normal, 8 rounds", options(8, NormalSolver::kAlternating)},
                        {"alternating normal, 64 rounds", options(64, NormalSolver::kAlternating)}};
  for (const Mode& m : modes) {
    double ber = 0, min_soft = 1, rms = 0, wrong = 0;
    for (int k = 0; k < 4; ++k) {
      const Mesh p = bumpy_patch(5, 10 + k);
      const auto bits = payload_bits(20 + k);
      Mesh marked = p;
      marked.V = embed(*basis, p, bits, layout, m.o);
      const TripletReading r = read(*basis, marked, layout, 0);
      std::vector<std::uint8_t> expected(layout.bit_of.size());
      for (std::size_t j = 0; j < expected.size(); ++j) expected[j] = bits[layout.bit_of[j]];
      ber += bit_error_rate(r.bits, expected) / 4;
      for (double s : r.soft) min_soft = std::min(min_soft, std::abs(s));
      double sq = 0;
      for (std::size_t v = 0; v < p.nv(); ++v) sq += (marked.V[v] - p.V[v]).squaredNorm();
      rms += 100 * std::sqrt(sq / static_cast<double>(p.nv())) / bbox_diagonal(p) / 4;
      for (int rot : {1, 2}) wrong += bit_error_rate(vote(read(*basis, marked, layout, rot), layout, kBits).bits, bits) / 8;
    }
    std::printf("  %-32s BER %.3f  min|soft| %.3f  RMS %.3f%%  (wrong rotation: payload BER %.3f)\n", m.name, ber, min_soft,
                rms, wrong);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  summary();
  return 0;
}
