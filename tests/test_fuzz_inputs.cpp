// The fuzz targets' inputs replayed in the ordinary (and sanitizer) test build: the committed
// seed corpus (fuzz/corpus/TARGET) and every input a fuzzer ever found a problem with
// (tests/fuzz_regressions/TARGET). Each is refused with a ScenarioError or accepted, prints
// back to the same scenario and runs a few steps; nothing else may happen.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../fuzz/fuzz_check.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> out;
  for (const char* dir : {"/fuzz/corpus/", "/tests/fuzz_regressions/"}) {
    const fs::path d = std::string(ROVSMC_SOURCE_DIR) + dir + target;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
    }
  }
  return out;
}

TEST(FuzzInputs, ScenarioYamlRefusedOrRoundTrips) {
  const std::vector<fs::path> files = inputs("scenario_yaml");
  EXPECT_GE(files.size(), 5u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    try {
      EXPECT_TRUE(rovsmc::fuzz::check_accepted(rovsmc::parse_scenario(read(f), f.string())));
    } catch (const rovsmc::ScenarioError&) {
    }
  }
}

TEST(FuzzInputs, OverridesRefusedOrRoundTrip) {
  const std::vector<fs::path> files = inputs("scenario_override");
  EXPECT_GE(files.size(), 5u);
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    try {
      EXPECT_TRUE(rovsmc::fuzz::check_accepted(
          rovsmc::default_scenario_with(rovsmc::fuzz::override_lines(read(f)))));
    } catch (const rovsmc::ScenarioError&) {
    }
  }
}

}  // namespace
