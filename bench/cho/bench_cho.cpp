// Cho–Prost–Jung method I (stages/cho) on bunny00 (37.7k vertices): timing of embed (beside the literal
// reference of naive_cho.cpp: input-order centroid, the paper's fixed Δk steps), detect, the METRO distance
// and the strength calibration; then the BER under the benchmark attacks at the calibrated MRMS.
//
//   bench_cho [timing] [attacks] [--mesh FILE] [--target PERCENT] [--seeds N]
//
// Without a section, runs both. The default mesh is UMBI_DEFAULT_DATA_DIR/bunny00.off (fetched by ./umbi).
// Times are wall clock; the machine is shared, so they are indicative.
#include "cho/cho.hpp"

#include "../proc_stats.hpp"
#include "attacks/attacks.hpp"
#include "mesh/io.hpp"
#include "mesh/random.hpp"
#include "metrics/metrics.hpp"
#include "naive_cho.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace umbi;
using umbi::bench::now;

namespace {

constexpr std::uint64_t kKey = 0xC0FFEE;

std::vector<std::uint8_t> random_payload(int n, std::uint64_t seed) {
  std::vector<std::uint8_t> p(n);
  Rng rng(seed);
  for (auto& b : p) b = static_cast<std::uint8_t>(rng.below(2));
  return p;
}

double max_displacement(const Mesh& a, const Mesh& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.nv(); ++i) d = std::max(d, (a.V[i] - b.V[i]).norm());
  return d;
}

template <class F>
double best_of(int reps, F f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    f();
    best = std::min(best, now() - t0);
  }
  return best;
}

void timing(const Mesh& m, const std::vector<std::uint8_t>& payload, double target) {
  const double diag = bbox_diagonal(m);
  cho::ChoOptions o;
  std::printf("\n== Timing (bins %d, strength %.3f, iterations %d; best of 3) ==\n", o.bins, o.strength, o.iterations);
  Mesh fast, slow;
  const double t_fast = best_of(3, [&] { fast = cho::embed(m, kKey, payload, o); });
  const double t_slow = best_of(1, [&] { slow = cho::naive::embed(m, kKey, payload, o); });
  const double t_det = best_of(3, [&] { (void)cho::detect(fast, kKey, o); });
  metrics::DistanceResult dr;
  const double t_dist = best_of(1, [&] { dr = metrics::surface_distance(m, fast); });
  const double ber_fast = cho::bit_error_rate(payload, cho::detect(fast, kKey, o).bits);
  const double ber_slow = cho::bit_error_rate(payload, cho::detect(slow, kKey, o).bits);
  std::printf("embed (bisection on log k, canonical order)   %8.3f s   BER %.3f\n", t_fast, ber_fast);
  std::printf("embed naive (paper's Δk = 1e-3 steps)         %8.3f s   BER %.3f   ratio naive/fast %.1f\n", t_slow,
              ber_slow, t_slow / t_fast);
  std::printf("  max |fast − naive| vertex difference: %.3g %% of the diagonal (the Δk overshoot)\n",
              100 * max_displacement(fast, slow) / diag);
  std::printf("detect                                        %8.3f s\n", t_det);
  std::printf("surface_distance (METRO, 200k samples/side)   %8.3f s   MRMS %.4f %%  Hausdorff %.4f %%\n", t_dist,
              dr.rms_diag, dr.hausdorff_diag);
  std::printf("vertex-RMS displacement                                   %.4f %% of the diagonal\n", [&] {
    double s = 0;
    for (std::size_t i = 0; i < m.nv(); ++i) s += (m.V[i] - fast.V[i]).squaredNorm();
    return 100 * std::sqrt(s / static_cast<double>(m.nv())) / diag;
  }());
  cho::ChoCalibration cal;
  const double t_cal = best_of(1, [&] { cal = cho::calibrate_strength(m, kKey, payload, target, o); });
  std::printf("calibrate_strength to MRMS %.3f %%            %8.3f s   α = %.5f, MRMS %.5f %% (%d evaluations)\n",
              target, t_cal, cal.strength, cal.mrms_percent, cal.evaluations);
}

struct AttackCase {
  const char* label;
  attacks::AttackOptions opt;
};

void attack_table(const Mesh& m, const std::vector<std::uint8_t>& payload, double target, int seeds) {
  cho::ChoOptions o;
  const cho::ChoCalibration cal = cho::calibrate_strength(m, kKey, payload, target, o);
  o.strength = cal.strength;
  const Mesh w = cho::embed(m, kKey, payload, o);
  const double ber0 = cho::bit_error_rate(payload, cho::detect(w, kKey, o).bits);
  std::printf("\n== BER under attacks at MRMS %.4f %% (α = %.5f, %d bins, key %#llx); BER without attack %.3f ==\n",
              cal.mrms_percent, cal.strength, o.bins, static_cast<unsigned long long>(kKey), ber0);
  auto make = [](const char* type, double s) {
    attacks::AttackOptions a;
    a.type = type;
    a.strength = s;
    return a;
  };
  const std::vector<AttackCase> cases = {
      {"noise 0.02 %", make("noise", 0.02)},          {"noise 0.05 %", make("noise", 0.05)},
      {"noise 0.10 %", make("noise", 0.10)},          {"smoothing 2 it", make("smoothing", 2)},
      {"smoothing 5 it", make("smoothing", 5)},       {"smoothing 10 it", make("smoothing", 10)},
      {"decimation 30 %", make("decimation", 30)},    {"decimation 60 %", make("decimation", 60)},
      {"quantization 12 b", make("quantization", 12)}, {"quantization 9 b", make("quantization", 9)},
      {"cropping 1 %", make("cropping", 1)},          {"cropping 5 %", make("cropping", 5)},
      {"subdivision loop 1", make("subdivision", 1)}, {"rst", make("rst", 0)},
      {"reorder", make("reorder", 0)},
  };
  std::printf("%-20s %6s  %-30s %8s %8s\n", "attack", "seeds", "BER per seed", "mean", "attack s");
  for (const AttackCase& c : cases) {
    const bool random = c.opt.type == "noise" || c.opt.type == "cropping" || c.opt.type == "rst" || c.opt.type == "reorder";
    const int ns = random ? seeds : 1;
    std::string per;
    double sum = 0, t_att = 0;
    for (int s = 0; s < ns; ++s) {
      const double t0 = now();
      const attacks::AttackResult r = attacks::apply_attack(w, c.opt, mix_seed(0xA77AC4ull, static_cast<std::uint64_t>(s)));
      t_att += now() - t0;
      const double ber = cho::bit_error_rate(payload, cho::detect(r.mesh, kKey, o).bits);
      sum += ber;
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.3f ", ber);
      per += buf;
    }
    std::printf("%-20s %6d  %-30s %8.3f %8.2f\n", c.label, ns, per.c_str(), sum / ns, t_att / ns);
  }
  // A wrong key and an unmarked mesh, as the floor of the table.
  const double ber_wrong = cho::bit_error_rate(payload, cho::detect(w, kKey + 1, o).bits);
  const double ber_clean = cho::bit_error_rate(payload, cho::detect(m, kKey, o).bits);
  std::printf("%-20s %6d  %-30s %8.3f\n%-20s %6d  %-30s %8.3f\n", "wrong key", 1, "", ber_wrong, "unmarked mesh", 1, "",
              ber_clean);
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = std::string(UMBI_DEFAULT_DATA_DIR) + "/bunny00.off";
  bool do_timing = false, do_attacks = false;
  double target = 0.05;
  int seeds = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "timing") do_timing = true;
    else if (a == "attacks") do_attacks = true;
    else if (a == "--mesh" && i + 1 < argc) path = argv[++i];
    else if (a == "--target" && i + 1 < argc) target = std::atof(argv[++i]);
    else if (a == "--seeds" && i + 1 < argc) seeds = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_cho [timing] [attacks] [--mesh FILE] [--target PERCENT] [--seeds N]\n");
      return 2;
    }
  }
  if (!do_timing && !do_attacks) do_timing = do_attacks = true;
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "bench_cho: %s not found (./umbi fetches the default data, or pass --mesh)\n",
                 path.c_str());
    return 1;
  }
  const Mesh m = load_mesh(path).mesh;
  std::printf("mesh %s: %zu vertices, %zu faces, diagonal %.6g, %d threads\n", path.c_str(), m.nv(), m.nf(),
              bbox_diagonal(m), tbb::info::default_concurrency());
  const std::vector<std::uint8_t> payload = random_payload(cho::ChoOptions{}.bins, 2007);
  if (do_timing) timing(m, payload, target);
  if (do_attacks) attack_table(m, payload, target, seeds);
  return 0;
}
