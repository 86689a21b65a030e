// Bit-for-bit equality of two vectors, for the tests that compare the kernel with the
// simulation (a == b would take -0 for +0 and fail on NaN).
#pragma once

#include <bit>
#include <cstdint>

namespace rovsmc::test {

inline bool same(const auto& a, const auto& b) {
  if (a.size() != b.size()) return false;
  for (decltype(a.size()) i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  }
  return true;
}

}  // namespace rovsmc::test
