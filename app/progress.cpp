#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace rovsmc::cli {

bool stderr_is_terminal() {
  return ::isatty(STDERR_FILENO) == 1;
}

std::string duration_text(double seconds) {
  if (seconds < 0) return "--";
  const auto s = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lldh%02lldm", s / 3600, s / 60 % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%lldm%02llds", s / 60, s % 60);
  }
  return buffer;
}

Progress::Progress(std::string label, double total, std::string unit, bool show, bool show_rate)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      show_(show),
      show_rate_(show_rate) {}

void Progress::update(double done, bool force) {
  if (!show_) return;
  const double fraction = total_ > 0 ? std::min(1.0, std::max(0.0, done / total_)) : 1.0;
  const int percent = static_cast<int>(fraction * 100.0);
  if (!force && percent == last_percent_) return;
  last_percent_ = percent;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '-');
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0.0;
  const double left = rate > 0 ? (total_ - done) / rate : -1.0;
  const bool whole = unit_ != "s";
  std::string counts = whole ? std::to_string(static_cast<long long>(done)) + "/" +
                                   std::to_string(static_cast<long long>(total_))
                             : std::string();
  if (!whole) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.1f/%.1f", done, total_);
    counts = buffer;
  }
  std::string rate_text;
  if (show_rate_) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "  %.1f %s/s", rate, unit_.c_str());
    rate_text = buffer;
  }
  std::fprintf(stderr, "\r[%s] %s%s%s %s%s  left %s\033[K", bar.c_str(), label_.c_str(),
               label_.empty() ? "" : " ", counts.c_str(), unit_.c_str(), rate_text.c_str(),
               duration_text(left).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (!show_) return;
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

void Progress::clear() {
  if (!show_ || !drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace rovsmc::cli
