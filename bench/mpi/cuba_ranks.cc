// ganglion-cuba-ranks — times Simulator::run on CUBA × SCALE (kernels/cuba_network.h) in one process or on
// the ranks of an MPI job (docs/scaling.md), one thread a rank; bench/mpi/run_cuba_x16.sh compares the two.
//
//   [mpirun -np P] ganglion-cuba-ranks [SCALE] [TICKS]     (defaults 16 and 2000)
//
// The network is placed 4000 neurons a core without fan limits (CUBA × 16: 64 000 neurons on 16 cores).
// After 20 warm-up ticks, which also line the ranks up past their network builds, rank 0 prints one line:
//   ranks P cores C ticks T spikes S seconds W us_per_tick U
// where W is the wall-clock of run(T) alone and S the spikes of all the ticks (equal at any P).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "kernels/cuba_network.h"
#include "runtime/mpi/mpi_session.h"
#include "runtime/simulator.h"

namespace {

int bench(int argc, char** argv, const ganglion::mpi::Session& mpi) {
  namespace runtime = ganglion::runtime;
  ganglion::kernels::CubaNetworkOptions options;
  options.scale = argc > 1 ? std::stod(argv[1]) : 16.0;
  const ganglion::Tick ticks = argc > 2 ? std::stoll(argv[2]) : 2000;
  options.limits = {4000, 0, 0};
  runtime::Network network = ganglion::kernels::build_cuba_network(options);
  runtime::Simulator simulator(network, {.threads = 1, .ranks = mpi.exchange()});
  simulator.run(20);
  const auto start = std::chrono::steady_clock::now();
  simulator.run(ticks);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  std::printf("ranks %d cores %zu ticks %lld spikes %llu seconds %.4f us_per_tick %.1f\n", mpi.ranks(),
              network.cores().size(), static_cast<long long>(ticks),
              static_cast<unsigned long long>(simulator.counts().spikes), elapsed.count(),
              1e6 * elapsed.count() / static_cast<double>(ticks));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ganglion::mpi::Session mpi(argc, argv, "ganglion-cuba-ranks");
  int code = 1;
  try {
    code = bench(argc, argv, mpi);
  } catch (const std::exception& e) {
    std::cerr << "ganglion-cuba-ranks: " << e.what() << "\n";
  }
  return mpi.finish(code);
}
