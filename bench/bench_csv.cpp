// The CSV writer alone: formatting rows into memory, and streaming them to a file.
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "rovsmc/csv_log.hpp"

namespace rovsmc::bench {
namespace {

// Realistic rows: 2000 consecutive log rows (2 s at 1 kHz) of an ANTSMC run from t = 5 s, so
// that every column changes from row to row as it does in a real file.
struct RecordedRows final : LogSink {
  std::vector<double> t;
  std::vector<ClosedLoopState> state;
  std::vector<ClosedLoopOutputs> outputs;
  void write(const LogRow& row) override {
    t.push_back(row.t);
    state.push_back(*row.state);
    outputs.push_back(*row.outputs);
  }
  std::size_t size() const { return t.size(); }
  LogRow row(std::size_t i) const { return {t[i], &state[i], &outputs[i]}; }
};

const RecordedRows& recorded_rows() {
  static const RecordedRows rows = [] {
    const ClosedLoop loop(paper_loop("antsmc"));
    SimulationSettings settings;
    settings.duration = 7.0;
    settings.settling_time = 0.0;
    RecordedRows all;
    simulate(loop, InitialConditions{}, settings, &all);
    RecordedRows last;
    for (std::size_t i = all.size() - 2000; i < all.size(); ++i) last.write(all.row(i));
    return last;
  }();
  return rows;
}

// append_csv_row into a string, cleared every ~1 MiB as CsvLog does. Rows/s and bytes/s.
void BM_CsvFormatRow(benchmark::State& st) {
  const RecordedRows& rows = recorded_rows();
  std::string buffer;
  buffer.reserve((1 << 20) + 4096);
  std::size_t i = 0;
  std::int64_t bytes = 0;
  for (auto _ : st) {
    append_csv_row(buffer, rows.row(i));
    i = i + 1 == rows.size() ? 0 : i + 1;
    if (buffer.size() >= (1 << 20)) {
      bytes += static_cast<std::int64_t>(buffer.size());
      benchmark::DoNotOptimize(buffer.data());
      buffer.clear();
    }
  }
  bytes += static_cast<std::int64_t>(buffer.size());
  st.SetItemsProcessed(st.iterations());  // items = rows
  st.SetBytesProcessed(bytes);
}
BENCHMARK(BM_CsvFormatRow);

// CsvLog::write to a temporary file, 50,001 rows (as many as a 50-s run at 1 kHz) per
// iteration, cycling through the recorded rows.
void BM_CsvLogFile(benchmark::State& st) {
  const RecordedRows& rows = recorded_rows();
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("rovsmc_bench_rows_" + std::to_string(static_cast<long>(::getpid())) + ".csv"))
          .string();
  constexpr std::int64_t kRows = 50001;
  for (auto _ : st) {
    CsvLog log(path);
    std::size_t i = 0;
    for (std::int64_t k = 0; k < kRows; ++k) {
      log.write(rows.row(i));
      i = i + 1 == rows.size() ? 0 : i + 1;
    }
    log.commit();
  }
  std::remove(path.c_str());
  st.SetItemsProcessed(st.iterations() * kRows);
}
BENCHMARK(BM_CsvLogFile)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rovsmc::bench
