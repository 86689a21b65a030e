#include "rovsmc/csv_log.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "rovsmc/metrics.hpp"

namespace rovsmc {

namespace {
constexpr std::size_t kBlock = 1 << 20;  // bytes written to the file at a time
// The most a row can have: t, 6 blocks of 4, the thrusts, 3 blocks of 4, the measured 4, the
// commands, the current's 3.
constexpr int kColumns = 1 + 6 * kDof + kMaxThrusters + 3 * kDof + kDof + kMaxThrusters + 3;
// Room for one number: the longest shortest-round-trip double, "-2.2250738585072014e-308", is
// 24 characters; 32 leaves to_chars a margin it never uses.
constexpr std::size_t kNumberRoom = 32;
constexpr std::size_t kMaxRow = kColumns * (kNumberRoom + 1) + 1;  // numbers, commas, newline

// The CSV's columns, in order, declared once: `out` sees each block's names and values.
//   out.put(name, value)                     one column
//   out.block(prefix, axes, suffix, values)  prefix + axis + suffix for each of the four
//   out.thrusts(values, n, prefix, suffix)   prefix + 1 + suffix .. prefix + n + suffix
template <class Out>
void visit_columns(const CsvColumns& columns, const LogRow& row, Out& out) {
  const ClosedLoopState& x = *row.state;
  const ClosedLoopOutputs& o = *row.outputs;
  out.put("t", row.t);
  out.block("", kPositionAxes, "", x.eta());
  out.block("", kVelocityAxes, "", x.nu());
  out.block("", kPositionAxes, "_hat", x.eta_hat());
  out.block("", kVelocityAxes, "_hat", x.nu_hat());
  out.block("", kPositionAxes, "_d", o.reference);
  out.block("tau_", kPositionAxes, "", o.tau);
  out.thrusts(x.thrust(), columns.thrusters, "u", "");
  out.block("s_", kPositionAxes, "", o.sliding_variable);
  out.block("K_", kPositionAxes, "", x.switching_gain());
  out.block("gamma2_", kPositionAxes, "", x.gamma2());
  if (columns.measured) {
    out.block("", kPositionAxes, "_meas", row.measured != nullptr ? *row.measured : Vec4(x.eta()));
  }
  if (columns.commands) out.thrusts(o.command, columns.thrusters, "f", "_cmd");
  if (columns.current) {
    const Vec3 v = columns.current->at(row.t).velocity;  // the plant's V_c(t) (current.hpp)
    out.put("current_x", v[0]);
    out.put("current_y", v[1]);
    out.put("current_z", v[2]);
  }
}

struct NameList {
  std::vector<std::string> names;
  void put(std::string_view name, double) { names.emplace_back(name); }
  template <class V>
  void block(std::string_view prefix, const std::array<std::string_view, kDof>& axes,
             std::string_view suffix, const V&) {
    for (const std::string_view a : axes) {
      ((names.emplace_back(prefix) += a) += suffix);
    }
  }
  template <class V>
  void thrusts(const V&, int n, std::string_view prefix, std::string_view suffix) {
    for (int i = 1; i <= n; ++i) ((names.emplace_back(prefix) += std::to_string(i)) += suffix);
  }
};

// `value` as append_double writes it (shortest round-trip text; nan, inf, -inf), at `p`.
char* write_number(char* p, double value) {
  if (std::isnan(value)) {
    std::memcpy(p, "nan", 3);
    return p + 3;
  }
  if (std::isinf(value)) {
    if (value > 0) {
      std::memcpy(p, "inf", 3);
      return p + 3;
    }
    std::memcpy(p, "-inf", 4);
    return p + 4;
  }
  return std::to_chars(p, p + kNumberRoom, value).ptr;
}

// The numbers of one row, in the column order of visit_columns.
struct RowValues {
  double v[kColumns];
};

struct ValueList {
  RowValues out;
  int c = 0;
  void put(std::string_view, double value) { out.v[c++] = value; }
  template <class V>
  void block(std::string_view, const std::array<std::string_view, kDof>&, std::string_view,
             const V& values) {
    for (int i = 0; i < kDof; ++i) out.v[c++] = values[i];
  }
  template <class V>
  void thrusts(const V& values, int n, std::string_view, std::string_view) {
    for (int i = 0; i < n; ++i) out.v[c++] = values[i];
  }
};

RowValues row_values(const LogRow& row, const CsvColumns& columns) {
  ValueList values;
  visit_columns(columns, row, values);
  return values.out;
}

// One row, newline included, into at least kMaxRow bytes at `p`; returns its end. Formats
// straight into the output buffer: no per-number std::string appends or capacity checks.
char* write_row(char* p, const RowValues& row, int columns) {
  for (int c = 0; c < columns; ++c) {
    if (c > 0) *p++ = ',';
    p = write_number(p, row.v[c]);
  }
  *p++ = '\n';
  return p;
}

}  // namespace

CsvColumns CsvColumns::of(const ClosedLoopParameters& loop) {
  CsvColumns c{static_cast<int>(resolved_layout(loop.thrusters).size()), !loop.sensor.ideal()};
  if (loop.current.enabled()) c.current = std::make_shared<const OceanCurrent>(loop.current);
  return c;
}

CsvColumns CsvColumns::of(const ClosedLoopParameters& loop, const SimulationSettings& settings) {
  CsvColumns c = of(loop);
  c.commands = settings.log_commands;
  return c;
}

std::vector<std::string> CsvColumns::names() const {
  static const ClosedLoopState kState;
  static const ClosedLoopOutputs kOutputs;
  NameList list;
  visit_columns(*this, LogRow{0.0, &kState, &kOutputs, nullptr}, list);
  return std::move(list.names);
}

std::string CsvColumns::header() const {
  std::string out;
  for (const std::string& name : names()) {
    if (!out.empty()) out += ',';
    out += name;
  }
  return out;
}

namespace {
struct ColumnCount {
  int n = 0;
  void put(std::string_view, double) { ++n; }
  template <class V>
  void block(std::string_view, const std::array<std::string_view, kDof>&, std::string_view,
             const V&) {
    n += kDof;
  }
  template <class V>
  void thrusts(const V&, int thrusters, std::string_view, std::string_view) {
    n += thrusters;
  }
};
}  // namespace

int CsvColumns::count() const {
  static const ClosedLoopState kState;
  static const ClosedLoopOutputs kOutputs;
  ColumnCount count;
  visit_columns(*this, LogRow{0.0, &kState, &kOutputs, nullptr}, count);
  return count.n;
}

int max_csv_columns() {
  return kColumns;
}

void append_csv_row(std::string& out, const LogRow& row, const CsvColumns& columns) {
  char text[kMaxRow];
  out.append(text, write_row(text, row_values(row, columns), columns.count()));
}

std::size_t csv_row_values(const LogRow& row, const CsvColumns& columns, std::span<double> out) {
  const auto count = static_cast<std::size_t>(columns.count());
  assert(out.size() >= count);
  const RowValues values = row_values(row, columns);
  std::copy_n(values.v, count, out.begin());
  return count;
}

void append_csv_values(std::string& out, std::span<const double> values) {
  assert(values.size() <= static_cast<std::size_t>(kColumns));
  RowValues row;
  std::copy(values.begin(), values.end(), row.v);
  char text[kMaxRow];
  out.append(text, write_row(text, row, static_cast<int>(values.size())));
}

namespace {

// The writer thread's side: formats rows into a block of about 1 MiB and writes full blocks.
// A number with the same bits as the one before it in the row or as the one above it in the
// previous row reuses that text (fixed gains, a reference that is the same on every DOF): the
// same characters as write_row, without formatting them again.
class BlockFormatter {
 public:
  BlockFormatter(AtomicFile& file, const CsvColumns& columns)
      : file_(file), block_(new char[kBlock + kMaxRow]), columns_(columns.count()) {
    const std::string header = columns.header();
    std::memcpy(block_.get(), header.data(), header.size());
    used_ = header.size();
    block_[used_++] = '\n';
  }

  void add(const RowValues& values) {
    char* const start = block_.get() + used_;
    char* p = start;
    const char* left = nullptr;  // text of the previous number in this row
    std::size_t left_length = 0;
    std::uint64_t left_bits = 0;
    for (int c = 0; c < columns_; ++c) {
      if (c > 0) *p++ = ',';
      const auto bits = std::bit_cast<std::uint64_t>(values.v[c]);
      PreviousNumber& above = previous_[c];
      char* const text = p;
      if (left != nullptr && bits == left_bits) {
        std::memcpy(p, left, left_length);
        p += left_length;
      } else if (above.length > 0 && bits == above.bits) {
        std::memcpy(p, above.text, above.length);
        p += above.length;
      } else {
        p = write_number(p, values.v[c]);
      }
      const auto length = static_cast<std::size_t>(p - text);
      if (above.bits != bits || above.length == 0) {
        above.bits = bits;
        above.length = static_cast<std::uint8_t>(length);
        std::memcpy(above.text, text, length);
      }
      left = above.text;
      left_length = length;
      left_bits = bits;
    }
    *p++ = '\n';
    used_ += static_cast<std::size_t>(p - start);
    if (used_ >= kBlock) flush();
  }

  void flush() {
    file_.write(std::string_view(block_.get(), used_));
    used_ = 0;
  }

 private:
  struct PreviousNumber {
    std::uint64_t bits = 0;
    std::uint8_t length = 0;  // 0: none yet
    char text[kNumberRoom];
  };
  AtomicFile& file_;
  std::unique_ptr<char[]> block_;  // one block plus room for the longest row
  std::size_t used_ = 0;
  int columns_;
  PreviousNumber previous_[kColumns];
};

constexpr int kBatches = 4;      // batches of rows in flight between write() and the thread
constexpr int kBatchRows = 512;  // rows per batch (188 KB of numbers)

}  // namespace

// Rows travel from write() to the writer thread in a ring of kBatches batches: write() fills
// one, hands it over when full and takes the next free one; the thread formats the queued
// ones in order. Batch contents pass under the mutex (hand-over and release), never shared.
struct CsvLog::Writer {
  struct Batch {
    std::unique_ptr<RowValues[]> rows{new RowValues[kBatchRows]};
    int count = 0;
  };

  Writer(std::string path, const CsvColumns& row_columns)
      : file(std::move(path)), columns(row_columns) {}
  ~Writer() { stop(); }

  void run();        // the thread
  void hand_over();  // write(): queue the full batch, take a free one
  void finish();     // commit: queue the rest, drain, join; rethrows the thread's error
  void stop();       // join without caring for errors (destruction)

  AtomicFile file;
  const CsvColumns columns;
  Batch batches[kBatches];
  int filling = 0;       // the batch write() fills (write()'s alone)
  bool stopped = false;  // finish() ran (write()'s side)

  std::mutex mutex;  // guards the members below
  std::condition_variable batch_queued;
  std::condition_variable batch_released;
  int queued = 0;  // full batches waiting or being formatted, the oldest at `oldest`
  int oldest = 0;
  bool closing = false;
  std::exception_ptr error;  // the first failure of the thread

  std::thread thread;  // last: starts when everything above exists
};

void CsvLog::Writer::run() {
  BlockFormatter out(file, columns);
  bool failed = false;
  for (;;) {
    int index = 0;
    {
      std::unique_lock lock(mutex);
      batch_queued.wait(lock, [&] { return queued > 0 || closing; });
      if (queued == 0) break;  // closing, and every batch written
      index = oldest;
    }
    const Batch& batch = batches[index];
    if (!failed) {
      try {
        for (int i = 0; i < batch.count; ++i) out.add(batch.rows[i]);
      } catch (...) {
        const std::lock_guard lock(mutex);
        error = std::current_exception();
        failed = true;  // keep releasing batches so that write() never waits forever
      }
    }
    {
      const std::lock_guard lock(mutex);
      oldest = (oldest + 1) % kBatches;
      --queued;
    }
    batch_released.notify_one();
  }
  if (!failed) {
    try {
      out.flush();
    } catch (...) {
      const std::lock_guard lock(mutex);
      error = std::current_exception();
    }
  }
}

void CsvLog::Writer::hand_over() {
  std::unique_lock lock(mutex);
  ++queued;  // batches[filling] is the newest queued batch
  batch_queued.notify_one();
  // The next batch in the ring is free once fewer than all of them are queued.
  batch_released.wait(lock, [&] { return queued < kBatches; });
  if (error) std::rethrow_exception(error);
  filling = (filling + 1) % kBatches;
  batches[filling].count = 0;
}

void CsvLog::Writer::finish() {
  if (stopped) throw OutputError("file '" + file.path() + "' already committed");
  stopped = true;
  {
    const std::lock_guard lock(mutex);
    if (batches[filling].count > 0) ++queued;
    closing = true;
  }
  batch_queued.notify_one();
  thread.join();
  if (error) std::rethrow_exception(error);
}

void CsvLog::Writer::stop() {
  if (!thread.joinable()) return;
  {
    const std::lock_guard lock(mutex);
    closing = true;
  }
  batch_queued.notify_one();
  thread.join();
}

CsvLog::CsvLog(std::string path, const CsvColumns& columns)
    : writer_(std::make_unique<Writer>(std::move(path), columns)) {
  writer_->thread = std::thread([w = writer_.get()] { w->run(); });
}

CsvLog::~CsvLog() = default;

void CsvLog::write(const LogRow& row) {
  Writer& w = *writer_;
  if (w.stopped) throw OutputError("write to closed file '" + w.file.path() + "'");
  Writer::Batch& batch = w.batches[w.filling];
  batch.rows[batch.count++] = row_values(row, w.columns);
  if (batch.count == kBatchRows) w.hand_over();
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
  writer_->finish();
  writer_->file.commit();
  std::remove(partial_csv_path(writer_->file.path()).c_str());  // an older run's, now stale
}

std::string CsvLog::commit_partial() {
  writer_->finish();
  const std::string target = partial_csv_path(writer_->file.path());
  writer_->file.commit_as(target);
  std::remove(writer_->file.path().c_str());  // an older run's complete file is not this run's
  return target;
}

}  // namespace rovsmc
