// ganglion/kernels/nir/run_nir.h — `ganglion-run MODEL.nir ...`: runs a NIR graph file.
//
// Contract
//   run_nir(options, out, err) runs the graph options.model for options.ticks NIR steps of options.dt seconds.
//   The flags that fill NirRunOptions are the program's (apps/run/nir_command.h, docs/nir.md); the options
//   arrive checked: dt > 0, ticks >= 1, threads 0 (auto) or a count, --current updated not with exact.
//   Each input array has shape (N, *the Input node's shape), values 0 or 1; an unnamed input drives the
//   graph's only Input node. Writes into options.out: output.npy (float64, shape (N, *the Output node's
//   shape)), or output_NAME.npy per Output node when there are several; energy.json (with NeuroBench's
//   "metrics", runtime/workload_metrics.h; the Input nodes' relay groups are inputs, not activation layers)
//   and config.json (the graph's groups and projections, the options and the run), as ganglion-run does for
//   circuits. The network runs N + latency ticks, so that every step's output has left the pipeline
//   (importer.h). Prints the energy report to `out` unless options.quiet, and every failure to `err` as
//   "ganglion-run: MESSAGE".
//   Returns ganglion-run's exit codes: 0 ok, 1 run failed, 2 the --out folder is another run's or busy,
//   3 model, input or profile rejected.
//   Across MPI ranks (options.ranks, from mpirun or srun): every rank reads the graph and the inputs and
//   builds the whole network, and simulates its block of cores (runtime/simulator.h, "Ranks"); inputs
//   and biases reach the neurons' owners, Output nodes read the whole network's spikes and each neuron's v
//   from its owner, and the counts are summed. Rank 0 alone opens the folder and writes the files, which
//   are those of one process, byte for byte; the other ranks return 0 once the run is over.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "kernels/nir_neuron.h"
#include "runtime/rank_exchange.h"

namespace ganglion::nir {

struct NirRunOptions {
  std::filesystem::path model;                                     // the graph file
  double dt = 0.0;                                                 // seconds a step
  std::int64_t ticks = 0;                                          // NIR steps to run
  std::filesystem::path out;                                       // the run folder
  std::vector<std::pair<std::string, std::filesystem::path>> inputs;  // Input node name ("": the only one), .npy file
  unsigned threads = 0;                                            // 0: auto (runtime::auto_thread_count)
  std::uint64_t seed = 1;
  kernels::NirNeuron::Reset reset = kernels::NirNeuron::Reset::kToValue;
  kernels::NirNeuron::Current current = kernels::NirNeuron::Current::kPrevious;
  kernels::NirNeuron::Integration integration = kernels::NirNeuron::Integration::kEuler;
  std::vector<std::string> energy;                                 // profile names or files; empty: loihi
  bool quiet = false;                                              // no energy report on `out`
  bool force = false;                                              // empty an existing out folder first
  runtime::RankExchange* ranks = nullptr;                          // the job's ranks, or null: one process
};

int run_nir(const NirRunOptions& options, std::ostream& out, std::ostream& err);

}  // namespace ganglion::nir
