// The time-series CSV of one run (the command-line contract): one row per log interval,
// columns in the fixed order of CsvColumns, every number in shortest round-trip form.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rovsmc/output_file.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {

/// The columns of a run's CSV. In order: t, x,y,z,psi, u,v,w,r, x_hat..psi_hat, u_hat..r_hat,
/// x_d..psi_d, tau_x..tau_psi, u1..uN (the actual thrusts), s_x..s_psi, K_x..K_psi,
/// gamma2_x..gamma2_psi, and x_meas..psi_meas when the run has a sensor (a non-ideal `sensor:`:
/// the measured position the observer and the controller see, at the row's instant;
/// docs/sensors.md), and f1_cmd..fN_cmd, the commands after the allocation, with
/// simulation.log_commands, and current_x, current_y, current_z, the ocean current V_c(t)
/// (earth-fixed, NED [m/s]; current.hpp), when the run has one. For the paper's vehicle (5
/// thrusters, ideal sensor) the header is the 42 columns other tools depend on. The list is
/// declared once, in csv_log.cpp, and gives both the names and the values.
struct CsvColumns {
  int thrusters = 5;      ///< N, columns u1..uN
  bool measured = false;  ///< the measured position at the end
  bool commands = false;  ///< f1_cmd..fN_cmd after the measured position
  /// The run's current (the same V_c(t) as its plant's): current_x..z last; null: none.
  std::shared_ptr<const OceanCurrent> current;

  /// The columns of a run of `loop` (its thruster count and sensor).
  static CsvColumns of(const ClosedLoopParameters& loop);
  /// The same with the commands when settings.log_commands.
  static CsvColumns of(const ClosedLoopParameters& loop, const SimulationSettings& settings);

  /// Every column name, in order.
  std::vector<std::string> names() const;
  /// The header line, without the newline.
  std::string header() const;
  /// Number of columns.
  int count() const;
};

/// The most columns a row can have (kMaxThrusters thrusters, a sensor, the commands and a
/// current).
int max_csv_columns();

/// Appends one CSV row (with newline) for `row` to `out`: the numbers of `columns`, with the
/// measured position row.measured (or the true eta if null) when columns.measured.
void append_csv_row(std::string& out, const LogRow& row, const CsvColumns& columns = {});

/// The numbers of `row` in the order of `columns`, the values append_csv_row writes as text,
/// into `out`, which must have room for columns.count() of them (max_csv_columns() is enough).
/// Returns how many it wrote. No text, no allocation: for a sink that keeps the numbers (the
/// Python module's numpy columns).
std::size_t csv_row_values(const LogRow& row, const CsvColumns& columns, std::span<double> out);

/// Appends one CSV row (with newline) of `values`, as append_csv_row writes the same numbers:
/// a row kept by csv_row_values() turns into the same bytes as the row itself.
void append_csv_values(std::string& out, std::span<const double> values);

/// `path` with `.csv` replaced by (or, without it, followed by) `.partial.csv`.
std::string partial_csv_path(const std::string& path);

/// A LogSink that streams rows to a file through AtomicFile, so memory stays flat however long
/// the run. write() only copies the row's numbers; a writer thread formats them and
/// writes the file in blocks of about 1 MiB, so the text formatting runs beside the simulation (on
/// a second core, when there is one) rather than inside its loop. The file is the same, byte for
/// byte, as the header followed by append_csv_row() of every row.
class CsvLog final : public LogSink {
 public:
  /// Creates the temporary file (throws OutputError) and starts the writer thread. Rows have
  /// `columns` (CsvColumns::of(the run's loop)).
  explicit CsvLog(std::string path, const CsvColumns& columns = {});
  /// Without commit: stops the writer and removes the temporary (the target is untouched).
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// Queues one row. Throws OutputError if writing earlier rows failed, or after commit.
  void write(const LogRow& row) override;
  /// Writes the remaining rows and moves the file into place (removing a stale
  /// partial_csv_path() of an earlier run). Throws OutputError.
  void commit();
  /// As commit(), under partial_csv_path(), for a run that stopped early; removes a complete
  /// file of an earlier run at `path`, which would otherwise pass for this run's. Returns the
  /// path written.
  std::string commit_partial();

 private:
  struct Writer;
  std::unique_ptr<Writer> writer_;
};

}  // namespace rovsmc
