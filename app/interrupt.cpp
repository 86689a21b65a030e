#include "interrupt.hpp"

#include <atomic>
#include <csignal>
#include <ctime>

namespace rovsmc::cli {

namespace {

// The signal number that arrived first, or 0, and when [CLOCK_MONOTONIC ns]. Lock-free
// atomics are all a handler may touch.
std::atomic<int> g_signal{0};
std::atomic<long long> g_first_ns{0};
static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<long long>::is_always_lock_free);

// A repeat this soon after the first signal is the same request delivered twice, not a second
// one: GNU timeout sends its signal to the command and then to the command's process group.
constexpr long long kRepeatNs = 500'000'000;

extern "C" void on_signal(int signal) {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe, as are the calls below
  const long long ns = static_cast<long long>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
  long long unset = 0;
  g_first_ns.compare_exchange_strong(unset, ns);
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signal)) return;
  if (ns - g_first_ns.load() < kRepeatNs) return;
  std::signal(signal, SIG_DFL);  // a real second signal kills: blocked here, delivered on return
  std::raise(signal);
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
