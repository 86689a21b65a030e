// The names of a closed set of values (an enum's, the presets'), declared once as a table beside
// the values. The scenario reader's allowed list, the writer's text, the C API's and Python's
// messages and the docs all read the table; tests/meta/spelled_once.py checks that no source
// spells one of these names a second time.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace rovsmc {

/// One entry of a name table: the name a file or a caller uses, and its value.
template <class T>
struct Named {
  const char* name;
  T value;
};

/// The value called `text`, or nothing.
template <class T, std::size_t N>
constexpr std::optional<T> value_named(const std::array<Named<T>, N>& table,
                                       std::string_view text) {
  for (const Named<T>& entry : table) {
    if (std::string_view(entry.name) == text) return entry.value;
  }
  return std::nullopt;
}

/// The name of `value` (the first entry with it); "" when the table has none.
template <class T, std::size_t N>
constexpr const char* name_of(const std::array<Named<T>, N>& table, T value) {
  for (const Named<T>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "";
}

/// The names, in the table's order (a reader's allowed list).
template <class T, std::size_t N>
constexpr std::array<std::string_view, N> names_of(const std::array<Named<T>, N>& table) {
  std::array<std::string_view, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = table[i].name;
  return out;
}

/// The names as a message lists them: "a, b, c".
template <class T, std::size_t N>
std::string listed_names(const std::array<Named<T>, N>& table) {
  std::string out;
  for (const Named<T>& entry : table) {
    if (!out.empty()) out += ", ";
    out += entry.name;
  }
  return out;
}

namespace detail {

// The names of `Table` as "a or b", "a, b or c", built at compile time (a key table's allowed
// text is a string_view into it).
template <const auto& Table>
struct NamesText {
  static constexpr std::size_t kCount = Table.size();
  static constexpr std::size_t length() {
    std::size_t n = 0;
    for (std::size_t i = 0; i < kCount; ++i) {
      n += std::string_view(Table[i].name).size();
      if (i + 2 < kCount) n += 2;   // ", "
      if (i + 2 == kCount) n += 4;  // " or "
    }
    return n;
  }
  static constexpr std::array<char, length() + 1> kChars = [] {
    std::array<char, length() + 1> out{};
    std::size_t at = 0;
    const auto put = [&](std::string_view text) {
      for (char c : text) out[at++] = c;
    };
    for (std::size_t i = 0; i < kCount; ++i) {
      put(Table[i].name);
      if (i + 2 < kCount) put(", ");
      if (i + 2 == kCount) put(" or ");
    }
    return out;
  }();
};

}  // namespace detail

/// The names of a table (a constexpr object) as "a or b", "a, b or c".
template <const auto& Table>
inline constexpr std::string_view names_text{detail::NamesText<Table>::kChars.data(),
                                             detail::NamesText<Table>::length()};

}  // namespace rovsmc
