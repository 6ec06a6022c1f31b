#include "runtime/mpi/mpi_session.h"

#include <mpi.h>

#include <algorithm>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <span>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include "runtime/stop_signals.h"

namespace ganglion::mpi {

namespace {

// Started by a launcher that gives this process a rank (Open MPI's mpirun, or srun through PMIx or PMI-2).
bool launched_as_rank() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

// The rank exchange of runtime/rank_exchange.h on a communicator of the job's ranks: the byte counts
// first (MPI_Alltoall, one int a pair of ranks), then the blocks (MPI_Alltoallv). MPI's default error
// handler ends the job on a failure.
class MpiExchange final : public runtime::RankExchange {
 public:
  MpiExchange() {
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
  }
  ~MpiExchange() override { MPI_Comm_free(&comm_); }
  int rank() const override { return rank_; }
  int ranks() const override { return ranks_; }
  void exchange(const std::byte* send, std::span<const int> send_counts, std::span<const int> send_offsets,
                std::byte* receive, std::span<int> receive_counts, std::span<const int> receive_offsets) override {
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, receive_counts.data(), 1, MPI_INT, comm_);
    MPI_Alltoallv(send, send_counts.data(), send_offsets.data(), MPI_BYTE, receive, receive_counts.data(),
                  receive_offsets.data(), MPI_BYTE, comm_);
  }
  void sum(std::span<std::uint64_t> values) override {
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_UINT64_T, MPI_SUM, comm_);
  }
  void broadcast(std::byte* data, std::size_t bytes, int root) override {
    // One MPI call moves at most INT_MAX elements: larger spans go in pieces, the same on every rank.
    constexpr std::size_t kPiece = std::size_t{1} << 30;
    for (std::size_t done = 0; done < bytes; done += kPiece) {
      MPI_Bcast(data + done, static_cast<int>(std::min(kPiece, bytes - done)), MPI_BYTE, root, comm_);
    }
  }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  int ranks_ = 1;
};

// Writes through to `out` a whole line at a time, each starting with `prefix`, so the lines of ranks that
// share one terminal do not interleave mid-line. A line without its end is written when the buffer goes.
class PrefixedLines final : public std::streambuf {
 public:
  PrefixedLines(std::streambuf* out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  ~PrefixedLines() override {
    if (!line_.empty()) write_line();
    out_->pubsync();
  }

 protected:
  int_type overflow(int_type ch) override {
    if (traits_type::eq_int_type(ch, traits_type::eof())) return traits_type::not_eof(ch);
    line_ += traits_type::to_char_type(ch);
    if (line_.back() == '\n') write_line();
    return ch;
  }
  std::streamsize xsputn(const char* text, std::streamsize count) override {
    for (std::streamsize i = 0; i < count; ++i) overflow(traits_type::to_int_type(text[i]));
    return count;
  }
  int sync() override { return out_->pubsync(); }

 private:
  void write_line() {
    const std::string text = prefix_ + line_;
    out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
    line_.clear();
  }
  std::streambuf* out_;
  std::string prefix_;
  std::string line_;
};

}  // namespace

struct Session::Streams {
  Streams(int rank) : error_lines(std::cerr.rdbuf(), "rank " + std::to_string(rank) + ": ") {
    original_error = std::cerr.rdbuf(&error_lines);
  }
  ~Streams() { std::cerr.rdbuf(original_error); }
  PrefixedLines error_lines;
  std::streambuf* original_error = nullptr;
};

Session::Session(int& argc, char**& argv, std::string program) : program_(std::move(program)) {
  if (!launched_as_rank()) return;
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  auto exchange = std::make_unique<MpiExchange>();
  rank_ = exchange->rank();
  ranks_ = exchange->ranks();
  if (provided < MPI_THREAD_SERIALIZED && rank_ == 0) {
    std::cerr << program_ << ": this MPI library calls from one thread only; run with --threads 1\n";
  }
  if (ranks_ > 1) {
    exchange_ = std::move(exchange);
    streams_ = std::make_unique<Streams>(rank_);
    if (rank_ != 0 && std::freopen("/dev/null", "w", stdout) == nullptr) {
      std::cerr << program_ << ": cannot send this rank's standard output to /dev/null\n";
    }
  }
}

Session::~Session() {
  if (!launched_as_rank()) return;
  std::fflush(stdout);
  streams_.reset();
  exchange_.reset();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

int Session::finish(int code) {
  // A stop by SIGINT or SIGTERM is agreed in the exchange: every rank stopped after the same tick and none
  // waits for another, so the ranks finalise as after a full run and mpirun passes the status on. A rank
  // that reports a stop another rank received returns the signal's code without having received it.
  const bool stopped = runtime::stop_signal() != 0 || code == runtime::signal_exit_code(SIGINT) ||
                       code == runtime::signal_exit_code(SIGTERM);
  if (code == 0 || ranks_ < 2 || stopped || collectives_done_) return code;
  std::fflush(stdout);
  std::cerr << program_ << ": rank " << rank_ << " of " << ranks_ << " failed (exit status " << code
            << ", the cause is above); ending the job\n";
  std::cerr.flush();
  MPI_Abort(MPI_COMM_WORLD, code);
  return code;
}

std::vector<std::string> Session::gather_to_root(std::string_view bytes) {
  if (ranks_ < 2) return {std::string(bytes)};
  // The lengths first, then the strings into one buffer at their offsets (one MPI call moves at most
  // INT_MAX bytes, so a rank's string is refused above that rather than cut).
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    std::cerr << program_ << ": rank " << rank_ << " has " << bytes.size()
              << " bytes to gather, more than one MPI call moves\n";
    std::cerr.flush();
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  const int length = static_cast<int>(bytes.size());
  std::vector<int> lengths(is_root() ? static_cast<std::size_t>(ranks_) : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(lengths.size());
  std::size_t total = 0;
  for (std::size_t q = 0; q < lengths.size(); ++q) {
    if (total + static_cast<std::size_t>(lengths[q]) > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
      std::cerr << program_ << ": the ranks' strings add up to more bytes than one MPI call moves\n";
      std::cerr.flush();
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    offsets[q] = static_cast<int>(total);
    total += static_cast<std::size_t>(lengths[q]);
  }
  std::string all(total, '\0');
  MPI_Gatherv(bytes.data(), length, MPI_BYTE, all.data(), lengths.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
  std::vector<std::string> strings;
  for (std::size_t q = 0; q < lengths.size(); ++q) {
    strings.push_back(all.substr(static_cast<std::size_t>(offsets[q]), static_cast<std::size_t>(lengths[q])));
  }
  return strings;
}

void Session::barrier() {
  if (ranks_ > 1) MPI_Barrier(MPI_COMM_WORLD);
}

}  // namespace ganglion::mpi
