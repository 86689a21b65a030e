// Golden files: a short run of the paper scenario compared byte for byte with the CSVs and
// metrics.json checked in under tests/golden/, and with a second identical run.
//
// The bytes depend on the compiler, its version, the build type and the instruction set
// (-march=native: FMA contraction and Eigen's vector paths change the last bits), so the
// comparison with the checked-in files runs only in a build whose signature equals
// tests/golden/BUILD; elsewhere it is skipped with the reason. After a change that moves the
// last bits on purpose, `scripts/regenerate-golden` rewrites the files and BUILD.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using rovsmc::test::read;
using rovsmc::test::Result;
using rovsmc::test::rovsmc;

// The golden run: every controller of the paper scenario for 2 s, a row every 20 ms (the
// metrics still see every 0.2-ms step).
const std::string kGoldenArguments =
    "run -q --set simulation.duration=2 --set simulation.settling_time=1 "
    "--set simulation.log_interval=0.02";
const std::vector<std::string> kGoldenFiles = {"antsmc.csv", "ntsmc.csv", "smc.csv",
                                               "metrics.json"};

const fs::path kGoldenDir = fs::path(ROVSMC_SOURCE_DIR) / "tests" / "golden";

fs::path run_golden(const std::string& name) {
  const fs::path dir = rovsmc::test::fresh_dir("rovsmc_golden_", name);
  const Result r = rovsmc(kGoldenArguments + " --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.output;
  return dir;
}

// "line N: expected ... got ..." for the first line that differs.
std::string first_difference(const std::string& expected, const std::string& actual) {
  std::size_t line = 1, start = 0;
  for (;;) {
    const std::size_t a = expected.find('\n', start);
    const std::size_t b = actual.find('\n', start);
    const std::string le = expected.substr(start, a == std::string::npos ? a : a - start);
    const std::string la = actual.substr(start, b == std::string::npos ? b : b - start);
    if (le != la) {
      return "line " + std::to_string(line) + ":\n  golden: " + le.substr(0, 300) +
             "\n  now:    " + la.substr(0, 300);
    }
    if (a == std::string::npos || b == std::string::npos || a != b) return "length differs";
    start = a + 1;
    ++line;
  }
}

TEST(Golden, RepeatedRunsAreByteIdentical) {
  const fs::path a = run_golden("repeat_a");
  const fs::path b = run_golden("repeat_b");
  for (const std::string& f : kGoldenFiles) EXPECT_EQ(read(a / f), read(b / f)) << f;
}

TEST(Golden, ShortPaperRunMatchesTheCheckedInFiles) {
  const fs::path dir = run_golden("compare");
  if (std::getenv("ROVSMC_REGENERATE_GOLDEN") != nullptr) {
    // scripts/regenerate-golden: write the files and the build's signature, compare nothing.
    fs::create_directories(kGoldenDir);
    for (const std::string& f : kGoldenFiles)
      fs::copy_file(dir / f, kGoldenDir / f, fs::copy_options::overwrite_existing);
    std::ofstream(kGoldenDir / "BUILD") << ROVSMC_BUILD_SIGNATURE << '\n';
    GTEST_SKIP() << "regenerated " << kGoldenDir << " for " << ROVSMC_BUILD_SIGNATURE;
  }
  std::string signature = read(kGoldenDir / "BUILD");
  while (!signature.empty() && signature.back() == '\n') signature.pop_back();
  if (signature != ROVSMC_BUILD_SIGNATURE) {
    GTEST_SKIP() << "tests/golden/ was made by another build (" << signature << "); this is "
                 << ROVSMC_BUILD_SIGNATURE
                 << ". The last bits depend on compiler, build type, sanitizers and instruction "
                    "set, so only that build compares; scripts/regenerate-golden remakes the "
                    "files from this machine's release build (commit them only from the "
                    "reference machine).";
  }
  for (const std::string& f : kGoldenFiles) {
    const std::string golden = read(kGoldenDir / f);
    const std::string now = read(dir / f);
    EXPECT_TRUE(golden == now) << f << " differs from tests/golden/" << f << " at "
                               << first_difference(golden, now)
                               << "\nIf the change is intended, run scripts/regenerate-golden "
                                  "and commit tests/golden/ with the reason.";
  }
}

}  // namespace
