#include "rovsmc/csv_log.hpp"

#include <cstdio>

namespace rovsmc {

namespace {
constexpr std::size_t kBlock = 1 << 20;

template <class V>
void append_all(std::string& out, const V& v) {
  for (int i = 0; i < v.size(); ++i) {
    out += ',';
    append_double(out, v[i]);
  }
}
}  // namespace

void append_csv_row(std::string& out, const LogRow& row) {
  const ClosedLoopState& x = *row.state;
  const ClosedLoopOutputs& o = *row.outputs;
  append_double(out, row.t);
  append_all(out, x.eta());
  append_all(out, x.nu());
  append_all(out, x.eta_hat());
  append_all(out, x.nu_hat());
  append_all(out, o.reference);
  append_all(out, o.tau);
  append_all(out, x.thrust());
  append_all(out, o.sliding_variable);
  append_all(out, x.switching_gain());
  append_all(out, x.gamma2());
  out += '\n';
}

CsvLog::CsvLog(std::string path) : file_(std::move(path)) {
  buffer_.reserve(kBlock + 4096);
  buffer_.append(kCsvHeader);
  buffer_ += '\n';
}

void CsvLog::write(const LogRow& row) {
  append_csv_row(buffer_, row);
  if (buffer_.size() >= kBlock) flush();
}

void CsvLog::flush() {
  file_.write(buffer_);
  buffer_.clear();
}

std::string partial_csv_path(const std::string& path) {
  std::string target = path;
  const std::string suffix = ".csv";
  if (target.size() >= suffix.size() &&
      target.compare(target.size() - suffix.size(), suffix.size(), suffix) == 0) {
    target.resize(target.size() - suffix.size());
  }
  target += ".partial.csv";
  return target;
}

void CsvLog::commit() {
  flush();
  file_.commit();
  std::remove(partial_csv_path(file_.path()).c_str());  // an older run's, now stale
}

std::string CsvLog::commit_partial() {
  flush();
  const std::string target = partial_csv_path(file_.path());
  file_.commit_as(target);
  std::remove(file_.path().c_str());  // an older run's complete file is not this run's
  return target;
}

}  // namespace rovsmc
