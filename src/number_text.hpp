// How the library writes a number into a message or a scenario file. Internal (not installed):
// one formatter for the scenario parser, the sensor checks and the kernel's checks.
#pragma once

#include <array>
#include <charconv>
#include <cstdio>
#include <string>

namespace rovsmc::detail {

/// Shortest text that reads back to exactly `value`: fixed notation while it stays short
/// ("0.0002", "1000000"), else scientific ("1e-300"); "nan", "inf", "-inf".
inline std::string shortest_text(double value) {
  std::array<char, 64> buffer;
  char* const first = buffer.data();
  char* const last = first + buffer.size();
  auto result = std::to_chars(first, last, value, std::chars_format::fixed);
  if (result.ec == std::errc() && result.ptr - first <= 24) return std::string(first, result.ptr);
  result = std::to_chars(first, last, value);
  return std::string(first, result.ptr);
}

/// A computed value for a message, without rounding noise (0.0002 * 3 prints as 0.0006).
inline std::string rounded_text(double value) {
  std::array<char, 32> buffer;
  std::snprintf(buffer.data(), buffer.size(), "%.12g", value);
  return buffer.data();
}

}  // namespace rovsmc::detail
