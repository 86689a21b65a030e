// Output files that are never left half-written: data goes to a temporary next to the target
// and is renamed over it only when complete.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rovsmc {

/// Thrown when an output file cannot be created, written or renamed.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file written through a temporary `PATH.tmp.PID`, renamed to PATH by commit(). Destroyed
/// without commit(), it removes the temporary: the target is either complete or untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);
  /// Flushes, closes and renames the temporary over the target. Throws OutputError.
  void commit();
  /// Like commit(), to another target path (for example a `.partial` name).
  void commit_as(const std::string& path);

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temporary_;
  std::FILE* file_ = nullptr;
};

/// Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, std::string_view contents);

/// Shortest decimal text that parses back to exactly `value` ("nan", "inf", "-inf" if not
/// finite). Appends to `out`.
void append_double(std::string& out, double value);
std::string format_double(double value);

}  // namespace rovsmc
