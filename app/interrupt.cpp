#include "interrupt.hpp"

#include <atomic>
#include <csignal>

namespace rovsmc::cli {

namespace {

// The signal number that arrived first, or 0. A lock-free atomic is all a handler may touch.
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void on_signal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  std::signal(signal, SIG_DFL);  // the second one kills (async-signal-safe)
}

}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool interrupted() {
  return g_signal.load(std::memory_order_relaxed) != 0;
}

const char* interrupt_name() {
  switch (g_signal.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

int interrupted_exit_status() {
  const int signal = g_signal.load();
  return 128 + (signal != 0 ? signal : SIGINT);  // 0: stopped on another MPI rank's signal
}

}  // namespace rovsmc::cli
