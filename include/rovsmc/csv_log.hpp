// The time-series CSV of one run (the command-line contract): one row per log interval,
// columns in the fixed order of kCsvHeader, every number in shortest round-trip form.
#pragma once

#include <string>
#include <string_view>

#include "rovsmc/output_file.hpp"
#include "rovsmc/simulation.hpp"

namespace rovsmc {

/// The header line, without the newline. Stable: other tools depend on it.
inline constexpr std::string_view kCsvHeader =
    "t,x,y,z,psi,u,v,w,r,x_hat,y_hat,z_hat,psi_hat,u_hat,v_hat,w_hat,r_hat,x_d,y_d,z_d,psi_d,"
    "tau_x,tau_y,tau_z,tau_psi,u1,u2,u3,u4,u5,s_x,s_y,s_z,s_psi,K_x,K_y,K_z,K_psi,gamma2_x,"
    "gamma2_y,gamma2_z,gamma2_psi";

/// Appends one CSV row (with newline) for `row` to `out`.
void append_csv_row(std::string& out, const LogRow& row);

/// `path` with `.csv` replaced by (or, without it, followed by) `.partial.csv`.
std::string partial_csv_path(const std::string& path);

/// A LogSink that streams rows to a file through AtomicFile, in blocks of about 1 MiB, so
/// memory stays flat however long the run.
class CsvLog final : public LogSink {
 public:
  explicit CsvLog(std::string path);
  void write(const LogRow& row) override;
  /// Writes the remaining rows and moves the file into place (removing a stale
  /// partial_csv_path() of an earlier run).
  void commit();
  /// As commit(), under partial_csv_path(), for a run that stopped early; removes a complete
  /// file of an earlier run at `path`, which would otherwise pass for this run's. Returns the
  /// path written.
  std::string commit_partial();

 private:
  void flush();
  AtomicFile file_;
  std::string buffer_;
};

}  // namespace rovsmc
