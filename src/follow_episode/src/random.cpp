#include "follow_episode/random.hpp"

namespace follow::episode {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

}  // namespace

std::mt19937_64 component_rng(std::uint64_t seed, std::uint32_t episode, std::string_view component) {
  return std::mt19937_64(splitmix64(splitmix64(seed) ^ splitmix64(episode + 0x51ull) ^ fnv1a(component)));
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  if (!(hi > lo)) return lo;
  // From the raw 64-bit output, not std::uniform_real_distribution, whose algorithm the
  // standard leaves to the library: the numbers must not change with the toolchain.
  const double u = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

}  // namespace follow::episode
