// ganglion/runtime/stop_signals.h — SIGINT and SIGTERM as a request to stop at the next tick boundary
// (docs/reliability.md, "Signals").
//
// Contract
//   install_stop_signals() sets handlers for SIGINT and SIGTERM that only record the signal (an atomic
//   store: async-signal-safe), then unblocks both, so a signal that was already pending when the program
//   started (sent while it was being exec'd) takes effect at once. Call it at the start of main, before any
//   thread starts; calling it again changes nothing. A second signal, of either kind, after the first one
//   restores the default action and re-raises itself: pressing Ctrl-C twice ends a program that is slow to
//   reach its tick boundary, as users expect.
//   stop_signal() is 0, or the number of the first signal received.
//   stop_at_tick_boundary(simulator) adds an input hook that requests a stop once a signal has arrived:
//   the tick in progress completes (its learning step stays pending, as after any run()), and run()
//   returns with stopped_by_hook.
//   stop_signal_of_the_job(simulator) is the signal that stopped the run on any of the job's MPI ranks
//   (SIGTERM when ranks received both kinds), or stop_signal() in a process of its own. Across ranks it is
//   a collective: every rank calls it at the same point, after the run (a stop that one rank received stops
//   every rank after the same tick, runtime/simulator.h), so rank 0 can report it.
//   signal_exit_code(s) is 128 + s (130 for SIGINT, 143 for SIGTERM), what a shell reports for a process
//   the signal killed; signal_name(s) is "SIGINT" or "SIGTERM" ("signal N" otherwise).
//   reset_stop_signal_for_testing() clears the record (tests only; handlers stay installed).
#pragma once

#include <string>

namespace ganglion::runtime {

class Simulator;

void install_stop_signals();
int stop_signal();
void stop_at_tick_boundary(Simulator& simulator);
int stop_signal_of_the_job(Simulator& simulator);
inline int signal_exit_code(int signal) { return 128 + signal; }
std::string signal_name(int signal);
void reset_stop_signal_for_testing();

}  // namespace ganglion::runtime
