// Counter-based random numbers: every value is a pure function of its counter (seed, sample,
// key, draw), so a result does not depend on thread count, order of execution or on how many
// other values were drawn before it. Used by robustness studies (study.hpp) and by the sensor
// noise (sensor.hpp). Real-time safe: no state, no allocation.
#pragma once

#include <cstdint>

namespace rovsmc {

/// SplitMix64's finaliser of (seed, sample, key, draw): a 64-bit hash, statistically uniform.
std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                           std::uint64_t draw);
/// Uniform in the open interval (0, 1), from the top 53 bits of counter_hash.
double counter_uniform(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                       std::uint64_t draw);
/// Standard normal by Box-Muller (cosine branch) on the two uniforms of counters `draw` and
/// `draw + 1`: sqrt(-2 ln u1) cos(2 pi u2).
double counter_normal(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                      std::uint64_t draw);

}  // namespace rovsmc
