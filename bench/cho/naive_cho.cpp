#include "naive_cho.hpp"

#include <cmath>
#include <stdexcept>

namespace umbi::cho::naive {

Mesh embed(const Mesh& m, std::uint64_t key, const std::vector<std::uint8_t>& payload, const ChoOptions& o,
           double delta_k) {
  if (payload.size() != static_cast<std::size_t>(o.bins)) throw std::invalid_argument("naive::embed: payload size");
  const std::vector<int> perm = bin_permutation(key, o.bins);
  std::vector<std::uint8_t> bit_of_bin(o.bins);
  for (int j = 0; j < o.bins; ++j) bit_of_bin[perm[j]] = payload[j];
  Mesh w = m;
  for (int pass = 0; pass < o.iterations; ++pass) {
    // Centroid in input order.
    Vec3 c = Vec3::Zero();
    double area = 0;
    for (std::size_t f = 0; f < w.nf(); ++f) {
      const Vec3 &a = w.V[w.F[f][0]], &b = w.V[w.F[f][1]], &d = w.V[w.F[f][2]];
      const double A = 0.5 * (b - a).cross(d - a).norm();
      c += A * (a + b + d) / 3.0;
      area += A;
    }
    c /= area;
    std::vector<double> rho(w.nv());
    double rmin = 1e300, rmax = -1e300;
    for (std::size_t i = 0; i < w.nv(); ++i) {
      rho[i] = (w.V[i] - c).norm();
      rmin = std::min(rmin, rho[i]);
      rmax = std::max(rmax, rho[i]);
    }
    const double width = (rmax - rmin) / o.bins;
    for (int n = 0; n < o.bins; ++n) {
      const double lo = rmin + n * width, hi = lo + width;
      std::vector<int> idx;
      std::vector<double> t;
      for (std::size_t i = 0; i < w.nv(); ++i) {
        if (rho[i] == rmin || rho[i] == rmax) continue;
        const bool in = n + 1 == o.bins ? (rho[i] >= lo) : (rho[i] >= lo && rho[i] < hi);
        if (!in) continue;
        idx.push_back(static_cast<int>(i));
        t.push_back(std::min(1.0, std::max(0.0, (rho[i] - lo) / width)));
      }
      if (idx.empty()) continue;
      const bool one = bit_of_bin[n] != 0;
      const double target = one ? 0.5 + o.strength : 0.5 - o.strength;
      auto mean = [&](double k) {
        double s = 0;
        for (double x : t) s += std::pow(x, k);
        return s / static_cast<double>(t.size());
      };
      double k = 1.0, step = delta_k;
      if (one ? mean(k) >= target : mean(k) <= target) continue;
      while (one ? mean(k) < target : mean(k) > target) {
        if (one) {
          while (k - step <= 0) step *= 0.5;  // keep k > 0
          k -= step;
        } else {
          k += step;
          if (k > 1e6) break;
        }
      }
      for (std::size_t j = 0; j < idx.size(); ++j) {
        const int i = idx[j];
        if (!(rho[i] > 0)) continue;
        const double r2 = lo + std::pow(t[j], k) * width;
        w.V[i] = c + (r2 / rho[i]) * (w.V[i] - c);
      }
    }
  }
  return w;
}

}  // namespace umbi::cho::naive
