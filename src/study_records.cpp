// A study's runs as a binary record (encode_runs, decode_runs): how MPI ranks send their runs to
// rank 0, every double bit for bit, with no text in between. runs.csv (study_csv.cpp) stays the
// only file format.
//
// The record: the run count, then per run: sample, the value count and per value (a has-number
// byte, the number if it has one, the text), controller, status, reason, the metrics'
// thruster_count, allocation_reported, duration and the values of every metric of metric_list()
// (their count first, so a record of another metric list fails). Integers are 64-bit, doubles
// their IEEE bits, both little-endian; a string is its length and its bytes.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/study.hpp"
#include "rovsmc/types.hpp"

namespace rovsmc {

namespace {

class Writer {
 public:
  void integer(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) bytes_.push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
  }
  void number(double v) { integer(std::bit_cast<std::uint64_t>(v)); }
  void text(const std::string& s) {
    integer(s.size());
    bytes_ += s;
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  std::uint64_t integer() {
    need(8, "an integer");
    std::uint64_t v = 0;
    for (int b = 0; b < 8; ++b) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[at_ + b])) << (8 * b);
    }
    at_ += 8;
    return v;
  }
  double number() { return std::bit_cast<double>(integer()); }
  std::string text() {
    const std::uint64_t size = integer();
    need(size, "a string of " + std::to_string(size) + " bytes");
    std::string s(bytes_.substr(at_, size));
    at_ += size;
    return s;
  }
  // A count or index that must be at most `most`.
  std::uint64_t bounded(std::uint64_t most, const std::string& what) {
    const std::uint64_t v = integer();
    if (v > most) fail(what + " " + std::to_string(v) + "; allowed: 0.." + std::to_string(most));
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw StudyError(source_ + ": byte " + std::to_string(at_) + ": " + what);
  }

 private:
  void need(std::uint64_t n, const std::string& what) const {
    if (n > bytes_.size() - at_) fail("truncated record: " + what + " expected");
  }
  std::string_view bytes_;
  const std::string& source_;
  std::size_t at_ = 0;
};

constexpr std::uint64_t kLastStatus = static_cast<std::uint64_t>(StudyRun::Status::kInterrupted);

}  // namespace

std::string encode_runs(const std::vector<StudyRun>& runs) {
  Writer w;
  w.integer(runs.size());
  for (const StudyRun& run : runs) {
    w.integer(static_cast<std::uint64_t>(run.sample));
    w.integer(run.values.size());
    for (const StudyValue& v : run.values) {
      w.integer(v.number ? 1 : 0);
      if (v.number) w.number(*v.number);
      w.text(v.text);
    }
    w.text(run.controller);
    w.integer(static_cast<std::uint64_t>(run.status));
    w.text(run.reason);
    w.integer(static_cast<std::uint64_t>(run.metrics.thruster_count));
    w.integer(run.metrics.allocation_reported ? 1 : 0);
    w.number(run.metrics.duration);
    for (const MetricInfo& metric : metric_list()) {
      const std::span<const double> values = metric.values(run.metrics);
      w.integer(values.size());
      for (const double x : values) w.number(x);
    }
  }
  return w.take();
}

std::vector<StudyRun> decode_runs(const Study& study, std::string_view bytes,
                                  const std::string& source) {
  Reader r(bytes, source);
  const std::size_t value_count = study.value_columns().size();
  const std::uint64_t count = r.integer();  // runs are read until the bytes end, not reserved
  std::vector<StudyRun> runs;
  for (std::uint64_t i = 0; i < count; ++i) {
    StudyRun run;
    const auto last_sample =
        static_cast<std::uint64_t>(std::max<std::int64_t>(study.total_samples() - 1, 0));
    run.sample = static_cast<std::int64_t>(r.bounded(last_sample, "sample"));
    if (r.integer() != value_count) {
      r.fail("not " + std::to_string(value_count) + " values (the study's value columns)");
    }
    for (std::size_t v = 0; v < value_count; ++v) {
      StudyValue value;
      if (r.bounded(1, "has-number flag") == 1) value.number = r.number();
      value.text = r.text();
      run.values.push_back(std::move(value));
    }
    run.controller = r.text();
    if (std::find(study.controllers.begin(), study.controllers.end(), run.controller) ==
        study.controllers.end()) {
      r.fail("controller '" + run.controller + "' is not one of the study's");
    }
    run.status = static_cast<StudyRun::Status>(r.bounded(kLastStatus, "status"));
    run.reason = r.text();
    run.metrics.thruster_count = static_cast<int>(r.bounded(kMaxThrusters, "thruster count"));
    run.metrics.allocation_reported = r.bounded(1, "allocation-reported flag") == 1;
    run.metrics.duration = r.number();
    for (const MetricInfo& metric : metric_list()) {
      const std::span<double> values = metric.values(run.metrics);
      if (r.integer() != values.size()) {
        r.fail("metric '" + std::string(metric.name) + "' not with " +
               std::to_string(values.size()) + " values (another metric list?)");
      }
      for (double& x : values) x = r.number();
    }
    runs.push_back(std::move(run));
  }
  if (!r.done()) r.fail("bytes left after the last run");
  return runs;
}

}  // namespace rovsmc
