// Golden files: a short run of the paper scenario compared byte for byte with the CSVs and
// metrics.json checked in under tests/golden/, and with a second identical run.
//
// With FP contraction off (CMakeLists.txt) the bytes depend on the compiler and the instruction
// set only, not on the CPU that runs them nor on the build type or sanitizers. A build whose
// signature equals tests/golden/BUILD (the default x86-64-v3 build of GCC 12, on any x86-64
// CPU) compares byte for byte. Any other build (another -march, another compiler) compares
// numbers within stated tolerances and all text exactly, so a regression fails everywhere and
// nothing skips. The tolerances come from measuring two builds (docs/reliability.md, "Across
// machines"): the SSE2-only build differs from x86-64-v3 by at most 2.2e-15 of a column's
// largest magnitude in the CSVs and 5.2e-14 (relative) in metrics.json; the tolerances below
// leave a margin of 450x and 1900x. After a change that moves the last bits on purpose,
// `scripts/regenerate-golden` rewrites the files and BUILD.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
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

// Tolerances of the comparison outside the reference build (see the top of this file).
constexpr double kCsvTolerance = 1e-12;      // of the column's largest magnitude
constexpr double kMetricsTolerance = 1e-10;  // relative to the larger of the two numbers

// A text cut into numbers and the text between them.
struct Tokens {
  std::vector<std::string> text;  // text[i] precedes number[i]; one more text than numbers
  std::vector<double> number;
};

bool starts_number(const std::string& s, std::size_t i) {
  const auto digit = [&](std::size_t k) { return k < s.size() && s[k] >= '0' && s[k] <= '9'; };
  if (digit(i))
    return i == 0 || !(std::isalpha(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '_');
  return s[i] == '-' && digit(i + 1);
}

Tokens tokenize(const std::string& s) {
  Tokens t;
  std::string pending;
  for (std::size_t i = 0; i < s.size();) {
    if (starts_number(s, i)) {
      std::size_t used = 0;
      const double v = std::stod(s.substr(i, 40), &used);
      t.text.push_back(pending);
      pending.clear();
      t.number.push_back(v);
      i += used;
    } else {
      pending += s[i++];
    }
  }
  t.text.push_back(pending);
  return t;
}

// Compares outside the reference build: the same text, the same count of numbers, and each
// number within tolerance. For a CSV (columns > 0) the scale is the column's largest magnitude.
std::string compare_within_tolerance(const std::string& golden, const std::string& now,
                                     std::size_t columns, double tolerance) {
  const Tokens a = tokenize(golden), b = tokenize(now);
  if (a.text != b.text || a.number.size() != b.number.size())
    return "the text differs: " + first_difference(golden, now);
  std::vector<double> scale(std::max<std::size_t>(columns, 1), 0.0);
  for (std::size_t i = 0; i < a.number.size(); ++i) {
    double& s = scale[columns > 0 ? i % columns : 0];
    s = std::max(s, std::abs(a.number[i]));
  }
  for (std::size_t i = 0; i < a.number.size(); ++i) {
    const double x = a.number[i], y = b.number[i];
    const double bound =
        tolerance * (columns > 0 ? scale[i % columns] : std::max(std::abs(x), std::abs(y)));
    if (!(std::abs(x - y) <= bound)) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "number %zu: golden %.17g, now %.17g (allowed difference %.3g)", i, x, y,
                    bound);
      return text;
    }
  }
  return "";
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
  const bool reference = signature == ROVSMC_BUILD_SIGNATURE;
  if (!reference) {
    std::cout << "tests/golden/ was made by " << signature << "; this build is "
              << ROVSMC_BUILD_SIGNATURE << ": comparing within tolerance, not bit for bit\n";
  }
  for (const std::string& f : kGoldenFiles) {
    const std::string golden = read(kGoldenDir / f);
    const std::string now = read(dir / f);
    if (reference) {
      EXPECT_TRUE(golden == now) << f << " differs from tests/golden/" << f << " at "
                                 << first_difference(golden, now)
                                 << "\nIf the change is intended, run scripts/regenerate-golden "
                                    "and commit tests/golden/ with the reason.";
      continue;
    }
    const bool csv = f.ends_with(".csv");
    const std::size_t columns =
        csv ? static_cast<std::size_t>(
                  std::count(golden.begin(), golden.begin() + golden.find('\n'), ',')) +
                  1
            : 0;
    // A CSV's header has no numbers in it (t, x, ..., u5): the columns are counted on it.
    const std::string problem =
        compare_within_tolerance(golden, now, columns, csv ? kCsvTolerance : kMetricsTolerance);
    EXPECT_EQ(problem, "") << f << " differs from tests/golden/" << f << " beyond tolerance";
  }
}

}  // namespace
