// A study's runs as typed values: StudyValue (a drawn value's number and text) and the binary
// record MPI ranks exchange (encode_runs, decode_runs), which must give back every run bit for
// bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rovsmc/metrics.hpp"
#include "rovsmc/output_file.hpp"
#include "rovsmc/study.hpp"

namespace {

using rovsmc::Study;
using rovsmc::StudyRun;
using rovsmc::StudyValue;

Study parse(const std::string& text) {
  return rovsmc::parse_study(text, "study.yaml", ".");
}

// Two values of the choice (one diverging at once), a uniform draw and a sweep over names: every
// status but interrupted, numbers and names among the values.
const std::string kStudy =
    "set: [simulation.duration=1, simulation.settling_time=0.5]\n"
    "controllers: [antsmc, smc]\nsamples: 2\n"
    "sweep:\n  vehicle: {values: [polaris, bluerov2_heavy]}\n"
    "vary:\n  simulation.divergence_limit: {choice: [1000000, 0.3]}\n"
    "  disturbance.frequency_hz: {uniform: [0.1, 0.3]}\n";

std::uint64_t bits(double x) {
  return std::bit_cast<std::uint64_t>(x);
}

// Every field of a and b the same, each double bit for bit (NaN payloads, the sign of zero).
void expect_same(const StudyRun& a, const StudyRun& b) {
  EXPECT_EQ(a.sample, b.sample);
  EXPECT_EQ(a.controller, b.controller);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t v = 0; v < a.values.size(); ++v) {
    EXPECT_EQ(a.values[v].text, b.values[v].text);
    ASSERT_EQ(a.values[v].number.has_value(), b.values[v].number.has_value()) << v;
    if (a.values[v].number) {
      EXPECT_EQ(bits(*a.values[v].number), bits(*b.values[v].number));
    }
  }
  EXPECT_EQ(a.metrics.thruster_count, b.metrics.thruster_count);
  EXPECT_EQ(a.metrics.allocation_reported, b.metrics.allocation_reported);
  EXPECT_EQ(bits(a.metrics.duration), bits(b.metrics.duration));
  for (const rovsmc::MetricInfo& metric : rovsmc::metric_list()) {
    const auto x = metric.values(a.metrics);
    const auto y = metric.values(b.metrics);
    ASSERT_EQ(x.size(), y.size()) << metric.name;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(bits(x[i]), bits(y[i])) << metric.name;
  }
}

// The runs of kStudy, and two made by hand with what a record must carry exactly: NaN with a
// payload, infinities, -0, denormals; an empty reason, commas, quotes and newlines in texts.
std::vector<StudyRun> runs_of(const Study& s) {
  std::vector<std::int64_t> samples;
  for (std::int64_t i = 0; i < s.total_samples(); ++i) samples.push_back(i);
  std::vector<StudyRun> runs = rovsmc::run_samples(s, samples, 1);
  StudyRun odd = runs.front();
  odd.reason = "";
  odd.values[0] = {std::nullopt, "a,b \"c\"\nd"};
  odd.values[2] = {-0.0, "-0"};
  odd.metrics.thruster_count = 8;
  odd.metrics.allocation_reported = true;
  odd.metrics.duration = std::numeric_limits<double>::denorm_min();
  double mark = 0.0;
  for (const rovsmc::MetricInfo& metric : rovsmc::metric_list()) {
    for (double& x : metric.values(odd.metrics)) x = (mark += 0.1);
  }
  odd.metrics.tracking_rms[0] = std::bit_cast<double>(std::uint64_t{0x7ff8'0000'0000'1234});
  odd.metrics.tracking_rms[1] = std::numeric_limits<double>::infinity();
  odd.metrics.tracking_rms[2] = -std::numeric_limits<double>::infinity();
  odd.metrics.control_energy = -0.0;
  runs.push_back(odd);
  StudyRun failed = runs.back();
  failed.status = StudyRun::Status::kInterrupted;
  failed.reason = "stopped, at t = 0.5 s";
  failed.metrics = {};
  runs.push_back(failed);
  return runs;
}

TEST(StudyValue, ANumberWhereTheTextIsOnePlainNumber) {
  EXPECT_EQ(rovsmc::study_value("0.10"), (StudyValue{0.1, "0.10"}));
  EXPECT_EQ(rovsmc::study_value("1e-3"), (StudyValue{1e-3, "1e-3"}));
  EXPECT_EQ(rovsmc::study_value("-2"), (StudyValue{-2.0, "-2"}));
  // Names, paths, lists and fractions are text: the sample reads them as text.
  for (const char* text :
       {"polaris", "vehicles/heavy.yaml", "[1,2,3,4]", "[0.5]", "1/2", "true", "nan", ".inf", ""}) {
    EXPECT_EQ(rovsmc::study_value(text), (StudyValue{std::nullopt, text})) << text;
  }
}

TEST(StudyValue, SamplesCarryTheDoublesTheyRanWith) {
  const Study s = parse(kStudy);
  ASSERT_EQ(s.value_columns(), (std::vector<std::string>{"vehicle", "simulation.divergence_limit",
                                                         "disturbance.frequency_hz"}));
  for (std::int64_t i = 0; i < s.total_samples(); ++i) {
    const rovsmc::Sample sample = rovsmc::draw_sample(s, i);
    EXPECT_FALSE(sample.values[0].number) << sample.values[0].text;  // a vehicle's name
    const double limit = sample.values[1].number.value();            // a numeric choice
    EXPECT_TRUE(limit == 1e6 || limit == 0.3) << limit;
    const rovsmc::Scenario scenario = rovsmc::sample_scenario(s, sample);
    EXPECT_EQ(scenario.simulation.divergence_limit, limit);
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(scenario.loop.disturbance.frequency_hz[j], sample.values[2].number.value());
    }
    EXPECT_EQ(sample.values[2].text, rovsmc::format_double(*sample.values[2].number));
  }
}

TEST(StudyRecords, GiveBackEveryRunBitForBit) {
  const Study s = parse(kStudy);
  const std::vector<StudyRun> runs = runs_of(s);
  int diverged = 0;
  for (const StudyRun& r : runs) diverged += r.status == StudyRun::Status::kDiverged ? 1 : 0;
  ASSERT_GT(diverged, 0);  // the study exercises more than ok runs
  const std::string record = rovsmc::encode_runs(runs);
  const std::vector<StudyRun> back = rovsmc::decode_runs(s, record, "record");
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(i);
    expect_same(back[i], runs[i]);
  }
  EXPECT_EQ(rovsmc::encode_runs(back), record);
  EXPECT_TRUE(rovsmc::decode_runs(s, rovsmc::encode_runs({}), "record").empty());
}

TEST(StudyRecords, ARunsCsvOfDecodedRunsHasTheSameBytes) {
  const Study s = parse(kStudy);
  std::vector<StudyRun> runs = runs_of(s);
  runs.resize(runs.size() - 2);  // the study's own runs (runs.csv holds at most its columns)
  EXPECT_EQ(rovsmc::runs_csv(s, rovsmc::decode_runs(s, rovsmc::encode_runs(runs), "record")),
            rovsmc::runs_csv(s, runs));
}

TEST(StudyRecords, ABrokenRecordIsAStudyErrorNamingTheByte) {
  const Study s = parse(kStudy);
  const std::vector<StudyRun> runs = runs_of(s);
  const std::string record = rovsmc::encode_runs(runs);
  const auto error_of = [&](const Study& study, const std::string& bytes) -> std::string {
    try {
      (void)rovsmc::decode_runs(study, bytes, "(rank 1)");
    } catch (const rovsmc::StudyError& e) {
      return e.what();
    }
    return "(no error)";
  };
  // Every truncation, and a byte too many.
  for (std::size_t n = 0; n < record.size(); n += 1 + n / 64) {
    ASSERT_EQ(error_of(s, record.substr(0, n)).rfind("(rank 1): byte ", 0), 0u) << n;
  }
  EXPECT_NE(error_of(s, record + '\0').find("bytes left after the last run"), std::string::npos);
  // A record of another study: other controllers, other value columns.
  const Study other = parse(
      "set: [simulation.duration=1, simulation.settling_time=0.5]\ncontrollers: [antsmc, smc]\n"
      "samples: 4\n");
  EXPECT_NE(error_of(other, record).find("not 0 values"), std::string::npos)
      << error_of(other, record);
  std::vector<StudyRun> renamed = runs;
  renamed[0].controller = "pid";
  EXPECT_NE(error_of(s, rovsmc::encode_runs(renamed)).find("controller 'pid'"), std::string::npos);
}

}  // namespace
