#pragma once
// Per-component randomness: every component draws from its own stream, seeded from the
// run seed, the episode and the component's name. Same seed, same episode: same numbers,
// whichever process draws them and in whatever order the components run.
#include <cstdint>
#include <random>
#include <string_view>

namespace follow::episode {

/// A generator for `component` in `episode` of a run seeded with `seed`.
std::mt19937_64 component_rng(std::uint64_t seed, std::uint32_t episode, std::string_view component);

/// Uniform in [lo, hi] (lo when they are equal).
double uniform(std::mt19937_64& rng, double lo, double hi);

}  // namespace follow::episode
