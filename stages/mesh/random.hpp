#pragma once
// Portable deterministic randomness. std::uniform_real_distribution & co. are implementation-defined,
// so stages draw from splitmix64 directly: the same seed gives the same bits on every platform and library.
#include <cstdint>
#include <string_view>

#include "engine/hash.hpp"

namespace umbi {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < 2^-64·n, irrelevant here).
  std::uint64_t below(std::uint64_t n) {
    __extension__ using u128 = unsigned __int128;
    return static_cast<std::uint64_t>((static_cast<u128>(next()) * n) >> 64);
  }

 private:
  std::uint64_t state_;
};

// Seeds derive from identity (engine/hash.hpp): seed = mix_seed(parent, hash_string(name)).
using engine::hash_string;
using engine::mix_seed;

}  // namespace umbi
