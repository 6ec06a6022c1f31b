// ganglion/runtime/mpi/mpi_session.h — a program's place in an MPI job, or a process of its own.
//
// A program makes one Session at the top of main and passes exchange() to its Simulator
// (SimulatorOptions::ranks). Started by mpirun or srun (the launcher's environment names a rank:
// OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_RANK) in a build with MPI (GANGLION_WITH_MPI), the session
// initialises MPI (MPI_THREAD_SERIALIZED: the Simulator's exchange runs on whichever worker completes the
// tick's barrier, one at a time) and finalises it when destroyed. Otherwise it is rank 0 of 1, exchange()
// is null, and MPI is never touched, so a program started by hand costs nothing.
//
// In a job of several ranks, what the user sees comes from rank 0: the other ranks' standard output goes
// to /dev/null, and every line a rank writes to std::cerr starts with "rank R: ", so a failure says where
// it happened. finish(code) is main's return: a code other than 0 on any rank prints
//   rank R: PROGRAM: rank R of P failed (exit status C, the cause is above); ending the job
// and ends the whole job with MPI_Abort, so the other ranks do not wait forever in the next exchange. The
// exception is a stop by SIGINT or SIGTERM (runtime/stop_signals.h): the ranks agree on it in the exchange
// and stop after the same tick, so each returns its code and finalises, also a rank that returns 130 or 143
// for a signal another rank received (ganglion-run's rank 0 reports every stop).
//
// gather_to_root(bytes) is a collective for programs that share out independent work (ganglion-hexapod
// sweep): every rank calls it once with a byte string of any length; rank 0 gets every rank's string in
// rank order, the other ranks get an empty list; a process of its own gets its own string back. barrier()
// returns once every rank has called it. After collectives_done() (say, after the job's last barrier) no
// rank waits for this one any more, so finish(code) returns any code without ending the job (rank 0
// reporting a stop that only another rank received, say).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/rank_exchange.h"

namespace ganglion::mpi {

class Session {
 public:
  Session(int& argc, char**& argv, std::string program);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  bool is_root() const { return rank_ == 0; }
  // The job's ranks for a Simulator; null for a process of its own.
  runtime::RankExchange* exchange() const { return exchange_.get(); }
  // Returns `code`, or ends the job when it is not 0 and there are other ranks (it does not return then).
  int finish(int code);
  std::vector<std::string> gather_to_root(std::string_view bytes);
  void barrier();
  void collectives_done() { collectives_done_ = true; }

 private:
  std::string program_;
  int rank_ = 0;
  int ranks_ = 1;
  bool collectives_done_ = false;
  std::unique_ptr<runtime::RankExchange> exchange_;
  struct Streams;
  std::unique_ptr<Streams> streams_;
};

}  // namespace ganglion::mpi
