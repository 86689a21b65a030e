// libFuzzer: `--set KEY=VALUE` overrides on the built-in paper scenario, one per input line
// (at most 8). Any exception but ScenarioError, any sanitizer report, a crash or a hang is a
// finding; an accepted scenario must round-trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto overrides = rovsmc::fuzz::override_lines(text);
    if (!rovsmc::fuzz::check_accepted(rovsmc::default_scenario_with(overrides))) {
      __builtin_trap();
    }
  } catch (const rovsmc::ScenarioError&) {
  }
  return 0;
}
