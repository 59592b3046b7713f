#pragma once
// The project's one pair of hash functions, for identities and seeds (header-only, no dependencies, so
// stages can derive their seeds the same way the engine does).
#include <cstdint>
#include <string_view>

namespace engine {

// FNV-1a, 64 bit.
constexpr std::uint64_t hash_string(std::string_view s) {
  std::uint64_t h = 1469598103934665603ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

// seed = hash(parent, value), splitmix64 finaliser: derive child streams from identity, never from order.
constexpr std::uint64_t mix_seed(std::uint64_t parent, std::uint64_t value) {
  std::uint64_t z = parent ^ (value + 0x9e3779b97f4a7c15ull + (parent << 6) + (parent >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace engine
