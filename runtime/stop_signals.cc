#include "runtime/stop_signals.h"

#include <signal.h>

#include <array>
#include <atomic>
#include <cstdint>

#include "runtime/simulator.h"

namespace ganglion::runtime {
namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler stores into this atomic");

extern "C" void record_stop_signal(int signal) {
  int none = 0;
  if (received.compare_exchange_strong(none, signal)) return;
  // A second signal: the default action (termination), now.
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  sigaction(signal, &action, nullptr);
  raise(signal);
}

}  // namespace

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // a blocking read or write goes on; the program looks at its tick boundary
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_UNBLOCK, &stop, nullptr);
}

int stop_signal() { return received.load(std::memory_order_relaxed); }

void stop_at_tick_boundary(Simulator& simulator) {
  simulator.add_input_hook([](IoPhase& phase) {
    if (stop_signal() != 0) phase.request_stop();
  });
}

int stop_signal_of_the_job(Simulator& simulator) {
  std::array<std::uint64_t, 2> received_here{stop_signal() == SIGINT ? 1u : 0u, stop_signal() == SIGTERM ? 1u : 0u};
  simulator.sum_over_ranks(received_here);
  return received_here[1] != 0 ? SIGTERM : received_here[0] != 0 ? SIGINT : stop_signal();
}

std::string signal_name(int signal) {
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(signal);
}

void reset_stop_signal_for_testing() { received.store(0); }

}  // namespace ganglion::runtime
