// ganglion/runtime/rank_exchange.h — what a Simulator needs from the processes (ranks) of a job that
// share one network, without naming MPI: runtime/mpi/mpi_session.h implements it with MPI.
//
// Every rank of the job calls each function at the same point of the same run, in the same order: they
// are collectives. All buffers belong to the caller and are sized by it once; nothing here allocates.
//   exchange  rank r sends send_counts[q] bytes, read from `send` at send_offsets[q], to every rank q,
//             and receives from every rank q into `receive` at receive_offsets[q]; receive_counts[q] is
//             filled in with how many bytes came (at most what the caller left room for). Counts and
//             offsets are bytes, one per rank; a rank's own entries are 0.
//   sum       replaces `values` with their sum over all ranks, on every rank (integer counts, so the
//             total is exact in any order).
//   broadcast replaces `bytes` bytes at `data` with rank `root`'s, on every rank (the Simulator shares the
//             weights of each core from the rank that learns them, when something reads weights).
// A failure on one rank ends the job (MPI_Abort); no call returns an error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace ganglion::runtime {

class RankExchange {
 public:
  virtual ~RankExchange() = default;
  virtual int rank() const = 0;
  virtual int ranks() const = 0;
  virtual void exchange(const std::byte* send, std::span<const int> send_counts, std::span<const int> send_offsets,
                        std::byte* receive, std::span<int> receive_counts, std::span<const int> receive_offsets) = 0;
  virtual void sum(std::span<std::uint64_t> values) = 0;
  virtual void broadcast(std::byte* data, std::size_t bytes, int root) = 0;
};

}  // namespace ganglion::runtime
