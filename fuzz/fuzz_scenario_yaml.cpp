// libFuzzer: scenario text through parse_scenario(). Any exception but ScenarioError, any
// sanitizer report, a crash or a hang is a finding; an accepted scenario must round-trip.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (!rovsmc::fuzz::check_accepted(rovsmc::parse_scenario(text, "fuzz.yaml"))) {
      __builtin_trap();
    }
  } catch (const rovsmc::ScenarioError&) {
    // Refused with a message: the expected outcome for most inputs.
  }
  return 0;
}
