#include "rovsmc/random.hpp"

#include <cmath>
#include <numbers>

namespace rovsmc {

namespace {
std::uint64_t splitmix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                           std::uint64_t draw) {
  return splitmix(splitmix(splitmix(splitmix(seed) ^ sample) ^ key) ^ draw);
}

double counter_uniform(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                       std::uint64_t draw) {
  // (k + 0.5) 2^-53 for the top 53 bits k: never exactly 0 or 1.
  return (static_cast<double>(counter_hash(seed, sample, key, draw) >> 11) + 0.5) * 0x1.0p-53;
}

double counter_normal(std::uint64_t seed, std::uint64_t sample, std::uint64_t key,
                      std::uint64_t draw) {
  const double u1 = counter_uniform(seed, sample, key, draw);
  const double u2 = counter_uniform(seed, sample, key, draw + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace rovsmc
