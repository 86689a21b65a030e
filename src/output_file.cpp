#include "rovsmc/output_file.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rovsmc {

namespace {
std::string errno_text() {
  return std::strerror(errno);
}
}  // namespace

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)),
      temporary_(path_ + ".tmp." + std::to_string(static_cast<long>(::getpid()))) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (file_ == nullptr) {
    throw OutputError("cannot create '" + temporary_ + "': " + errno_text());
  }
}

AtomicFile::~AtomicFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(temporary_.c_str());
  }
}

void AtomicFile::write(std::string_view data) {
  if (file_ == nullptr) throw OutputError("write to closed file '" + path_ + "'");
  if (std::fwrite(data.data(), 1, data.size(), file_) != data.size()) {
    throw OutputError("cannot write '" + temporary_ + "': " + errno_text());
  }
}

void AtomicFile::commit() {
  commit_as(path_);
}

void AtomicFile::commit_as(const std::string& target) {
  if (file_ == nullptr) throw OutputError("file '" + path_ + "' already committed");
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) {
    const std::string reason = errno_text();
    std::remove(temporary_.c_str());
    throw OutputError("cannot write '" + temporary_ + "': " + reason);
  }
  if (std::rename(temporary_.c_str(), target.c_str()) != 0) {
    const std::string reason = errno_text();
    std::remove(temporary_.c_str());
    throw OutputError("cannot rename '" + temporary_ + "' to '" + target + "': " + reason);
  }
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.write(contents);
  file.commit();
}

void append_double(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  if (std::isinf(value)) {
    out += value > 0 ? "inf" : "-inf";
    return;
  }
  std::array<char, 32> buffer;
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), result.ptr);
}

std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

}  // namespace rovsmc
