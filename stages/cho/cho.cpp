#include "cho/cho.hpp"

#include "mesh/random.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace umbi::cho {

namespace {

void check_options(const ChoOptions& o, const char* where) {
  if (o.bins < 1) throw std::invalid_argument(std::string(where) + ": bins must be >= 1, got " + std::to_string(o.bins));
  if (!(o.strength >= 0.0 && o.strength < 0.5))
    throw std::invalid_argument(std::string(where) + ": strength must be in [0, 0.5), got " + std::to_string(o.strength));
  if (o.iterations < 1)
    throw std::invalid_argument(std::string(where) + ": iterations must be >= 1, got " + std::to_string(o.iterations));
}

// Centroid of the surface with the faces summed in the order given (callers pass a canonical mesh).
Vec3 centroid_in_order(const Mesh& m) {
  Vec3 s = Vec3::Zero();
  double area = 0;
  for (std::size_t f = 0; f < m.nf(); ++f) {
    const Vec3 &a = m.V[m.F[f][0]], &b = m.V[m.F[f][1]], &c = m.V[m.F[f][2]];
    const double A = 0.5 * (b - a).cross(c - a).norm();
    s += (A / 3.0) * (a + b + c);
    area += A;
  }
  if (!(area > 0) || !std::isfinite(area)) throw std::invalid_argument("cho: the mesh has no surface area");
  return s / area;
}

// The bin layout of a mesh about its centroid: the per-vertex norm, its bin and normalised norm ρ̃.
struct Layout {
  Vec3 c;
  double rmin = 0, rmax = 0;
  std::vector<double> rho;      // ρ_i = |v_i − c|
  // CSR by bin: the vertices of bin n are members[first[n] .. first[n+1]), ascending vertex index; the
  // vertices at exactly ρ_min or ρ_max (the bin layout's anchors) belong to no bin.
  std::vector<int> first, members;
  std::vector<double> tilde;    // ρ̃ of members[j], in [0, 1]
};

Layout make_layout(const Mesh& m, int bins) {
  if (m.F.empty()) throw std::invalid_argument("cho: the mesh has no faces");
  Layout L;
  L.c = centroid_in_order(m);
  const std::size_t nv = m.nv();
  L.rho.resize(nv);
  L.rmin = std::numeric_limits<double>::infinity();
  L.rmax = -L.rmin;
  // Only vertices that a face references count: an isolated vertex is no part of the surface.
  std::vector<char> used(nv, 0);
  for (const Face& f : m.F)
    for (int v : f) used[v] = 1;
  for (std::size_t i = 0; i < nv; ++i) {
    L.rho[i] = (m.V[i] - L.c).norm();
    if (!used[i]) continue;
    L.rmin = std::min(L.rmin, L.rho[i]);
    L.rmax = std::max(L.rmax, L.rho[i]);
  }
  if (!(L.rmax > L.rmin) || !std::isfinite(L.rmax))
    throw std::invalid_argument("cho: all vertices are at the same distance from the centroid (no norm range)");
  const double range = L.rmax - L.rmin;
  std::vector<int> bin(nv, -1);
  std::vector<double> t(nv, 0.0);
  L.first.assign(static_cast<std::size_t>(bins) + 1, 0);
  for (std::size_t i = 0; i < nv; ++i) {
    if (!used[i] || L.rho[i] == L.rmin || L.rho[i] == L.rmax) continue;
    // Position in bin units; the integer part is the bin, the fraction is ρ̃ (bin edges ρ_min + n·range/N).
    const double u = (L.rho[i] - L.rmin) / range * bins;
    const int n = std::clamp(static_cast<int>(std::floor(u)), 0, bins - 1);
    bin[i] = n;
    t[i] = std::clamp(u - n, 0.0, 1.0);
    ++L.first[n + 1];
  }
  for (int n = 0; n < bins; ++n) L.first[n + 1] += L.first[n];
  L.members.resize(L.first[bins]);
  L.tilde.resize(L.first[bins]);
  std::vector<int> fill(L.first.begin(), L.first.end() - 1);
  for (std::size_t i = 0; i < nv; ++i)
    if (bin[i] >= 0) {
      L.members[fill[bin[i]]] = static_cast<int>(i);
      L.tilde[fill[bin[i]]++] = t[i];
    }
  return L;
}

double bin_mean(const Layout& L, int n) {
  const int a = L.first[n], b = L.first[n + 1];
  if (a == b) return 0.5;
  double s = 0;
  for (int j = a; j < b; ++j) s += L.tilde[j];
  return s / (b - a);
}

// mean of ρ̃^k over bin n, with log ρ̃ precomputed (ρ̃ = 0 gives −inf and contributes exp(−inf) = 0).
double mapped_mean(const std::vector<double>& logt, double k) {
  double s = 0;
  for (double l : logt) s += std::exp(k * l);
  return s / static_cast<double>(logt.size());
}

// The exponent k of the histogram mapping ρ̃' = ρ̃^k that brings the bin mean to the target: the mean is a
// decreasing function of k, so bisection on log k, keeping the end that meets the target (≥ for bit 1,
// ≤ for bit 0). Bisection instead of the paper's fixed Δk steps: the target is met to rounding, never
// overshot by a step, and the result does not depend on a step size.
double solve_exponent(const std::vector<double>& logt, double target, bool raise) {
  constexpr double kLogBound = 13.815510557964274;  // |log k| ≤ log 1e6
  double ok = raise ? -kLogBound : kLogBound;  // end that meets the target (if any end does)
  double bad = 0.0;                            // k = 1: the current mean, which does not
  for (int it = 0; it < 60 && std::abs(ok - bad) > 1e-13; ++it) {
    const double mid = 0.5 * (ok + bad);
    const double m = mapped_mean(logt, std::exp(mid));
    const bool meets = raise ? m >= target : m <= target;
    (meets ? ok : bad) = mid;
  }
  return std::exp(ok);
}

// One embedding pass on a canonical-order mesh: re-measures every bin about the current centroid and
// remaps the bins that miss their target. Returns the number of bins changed.
int embed_pass(Mesh& w, const std::vector<std::uint8_t>& bit_of_bin, const ChoOptions& o) {
  const Layout L = make_layout(w, o.bins);
  const double range = L.rmax - L.rmin;
  std::vector<char> changed(o.bins, 0);
  // Bins are independent (disjoint vertex sets, one fixed centroid), so the result is the same at any
  // thread count.
  tbb::parallel_for(0, o.bins, [&](int n) {
    const int a = L.first[n], b = L.first[n + 1];
    if (a == b) return;  // an empty bin carries nothing; detection reads 1/2 → 0 there
    const bool one = bit_of_bin[n] != 0;
    const double target = one ? 0.5 + o.strength : 0.5 - o.strength;
    const double mean = bin_mean(L, n);
    if (one ? mean >= target : mean <= target) return;
    std::vector<double> logt(b - a);
    for (int j = a; j < b; ++j) logt[j - a] = std::log(L.tilde[j]);
    const double k = solve_exponent(logt, target, one);
    for (int j = a; j < b; ++j) {
      const int i = L.members[j];
      if (!(L.rho[i] > 0)) continue;  // a vertex at the centroid has no direction (and ρ̃ = 0 stays 0)
      const double t2 = std::exp(k * logt[j - a]);
      const double rho2 = L.rmin + (n + t2) * range / o.bins;
      w.V[i] = L.c + (rho2 / L.rho[i]) * (w.V[i] - L.c);  // radial move, v' = c + ρ'·(v − c)/ρ
    }
    changed[n] = 1;
  });
  int count = 0;
  for (char c : changed) count += c;
  return count;
}

}  // namespace

std::vector<int> bin_permutation(std::uint64_t key, int bins) {
  if (bins < 1) throw std::invalid_argument("cho::bin_permutation: bins must be >= 1");
  std::vector<int> p(bins);
  for (int i = 0; i < bins; ++i) p[i] = i;
  Rng rng(mix_seed(key, hash_string("cho-bins")));
  for (int i = bins; i > 1; --i) std::swap(p[i - 1], p[rng.below(static_cast<std::uint64_t>(i))]);
  return p;
}

Vec3 surface_centroid(const Mesh& m) {
  if (m.F.empty()) throw std::invalid_argument("cho::surface_centroid: the mesh has no faces");
  return centroid_in_order(canonical_order(m).mesh);
}

Mesh embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const ChoOptions& o) {
  check_options(o, "cho::embed");
  if (payload.size() != static_cast<std::size_t>(o.bins))
    throw std::invalid_argument("cho::embed: payload has " + std::to_string(payload.size()) + " bits, bins = " +
                                std::to_string(o.bins));
  for (std::size_t j = 0; j < payload.size(); ++j)
    if (payload[j] > 1)
      throw std::invalid_argument("cho::embed: payload bit " + std::to_string(j) + " is " +
                                  std::to_string(payload[j]) + ", not 0 or 1");
  if (m.F.empty()) throw std::invalid_argument("cho::embed: the mesh has no faces");
  const std::vector<int> perm = bin_permutation(key, o.bins);
  std::vector<std::uint8_t> bit_of_bin(o.bins);
  for (int j = 0; j < o.bins; ++j) bit_of_bin[perm[j]] = payload[j];

  // Work in the canonical order: every sum (centroid, bin means) then runs in an order fixed by the geometry.
  const CanonicalMesh C = canonical_order(m);
  Mesh w = C.mesh;
  for (int pass = 0; pass < o.iterations; ++pass)
    if (embed_pass(w, bit_of_bin, o) == 0) break;  // every bin meets its target about the current centroid

  Mesh out = m;
  for (std::size_t i = 0; i < w.nv(); ++i) out.V[C.vertex_original[i]] = w.V[i];
  return out;
}

ChoDetection detect(const Mesh& m, std::uint64_t key, const ChoOptions& o) {
  if (o.bins < 1) throw std::invalid_argument("cho::detect: bins must be >= 1, got " + std::to_string(o.bins));
  if (m.F.empty()) throw std::invalid_argument("cho::detect: the mesh has no faces");
  const Layout L = make_layout(canonical_order(m).mesh, o.bins);
  const std::vector<int> perm = bin_permutation(key, o.bins);
  ChoDetection d;
  d.bits.resize(o.bins);
  d.bin_means.resize(o.bins);
  d.bin_counts.resize(o.bins);
  for (int j = 0; j < o.bins; ++j) {
    const int n = perm[j];
    d.bin_means[j] = bin_mean(L, n);
    d.bin_counts[j] = L.first[n + 1] - L.first[n];
    d.bits[j] = d.bin_means[j] > 0.5 ? 1 : 0;
  }
  return d;
}

double bit_error_rate(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty())
    throw std::invalid_argument("cho::bit_error_rate: bit strings of lengths " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()));
  std::size_t e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e += (a[i] != 0) != (b[i] != 0);
  return static_cast<double>(e) / static_cast<double>(a.size());
}

ChoCalibration calibrate_strength(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload,
                                  double target_rms_percent, const ChoOptions& o, const CalibrationOptions& c) {
  if (!(target_rms_percent > 0) || !std::isfinite(target_rms_percent))
    throw std::invalid_argument("cho::calibrate_strength: target MRMS must be > 0 (% of the diagonal)");
  if (c.max_evaluations < 2) throw std::invalid_argument("cho::calibrate_strength: max_evaluations must be >= 2");
  if (!(c.strength_max > 0 && c.strength_max < 0.5))
    throw std::invalid_argument("cho::calibrate_strength: strength_max must be in (0, 0.5)");
  ChoCalibration best;
  double best_err = std::numeric_limits<double>::infinity();
  auto eval = [&](double alpha) {
    ChoOptions oo = o;
    oo.strength = alpha;
    const Mesh w = embed(m, key, payload, oo);
    const double r = metrics::surface_distance(m, w, c.distance).rms_diag;
    ++best.evaluations;
    const double err = std::abs(r / target_rms_percent - 1.0);
    if (err < best_err) best_err = err, best.strength = alpha, best.mrms_percent = r;
    return r;
  };
  // Bracket: MRMS grows with α (α = 0 still moves the bins whose mean lies on the wrong side of 1/2).
  double lo = 0.0, hi = c.strength_max;
  double r_hi = eval(hi);
  while (r_hi < target_rms_percent && hi < 0.49 && best.evaluations < c.max_evaluations) {
    lo = hi;
    hi = std::min(0.49, 2 * hi);
    r_hi = eval(hi);
  }
  if (r_hi < target_rms_percent && best_err > c.tolerance)
    throw std::runtime_error("cho::calibrate_strength: even strength " + std::to_string(hi) + " gives MRMS " +
                             std::to_string(r_hi) + " % < target " + std::to_string(target_rms_percent) + " %");
  while (best_err > c.tolerance && best.evaluations < c.max_evaluations) {
    const double mid = 0.5 * (lo + hi);
    (eval(mid) < target_rms_percent ? lo : hi) = mid;
  }
  return best;
}

}  // namespace umbi::cho
