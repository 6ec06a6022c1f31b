// bench/host_cost_bench.cc — host cost per operation against network size and activity.
//
// What it shows: where the event-driven design pays. The random sparse network of
// apps/energy/random_network.h (half Poisson sources, half LIF neurons, expected fan-out 100) runs for
// kTicksPerIteration ticks an iteration on one thread, and the counters split the CPU cost of a tick
// (thread CPU time, so a loaded machine does not inflate them as much as wall time would):
//   ns_per_neuron_update       the cost of a tick of the same network at activity 0 (no spike, so no
//                              synaptic work: the update phase alone), divided by its neurons
//   ns_per_synaptic_operation  the marginal cost: (tick − tick at activity 0) / synaptic operations a tick
//   ns_per_tick, synaptic_operations_per_tick, neuron_updates_per_tick, neurons, activity
// Two sweeps:
//   BM_HostCostVsSize      activity 1%, 10^3 .. 10^6 neurons: ns per synaptic operation and per neuron
//                          update stay flat, so a tick costs neurons·c_update + synops·c_synop
//   BM_HostCostVsActivity  10^5 neurons, activity 0 .. 10%: the tick's cost grows with activity (the
//                          synaptic work), at a fixed size
// The update phase visits every neuron every tick (runtime/neuron_model.h), so that part grows with size;
// the deliver phase touches only the rows of neurons that spiked, so it grows with activity × fan-out and
// not with size. Networks are built outside the timed loop. Timing lives here, never in tests.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cstdint>

#include "apps/energy/random_network.h"
#include "runtime/simulator.h"

namespace {

namespace energy = ganglion::apps::energy;
namespace runtime = ganglion::runtime;

constexpr ganglion::Tick kTicksPerIteration = 10;
constexpr ganglion::Tick kWarmupTicks = 20;
constexpr ganglion::Tick kBaselineTicks = 50;

// CPU time of the calling thread, ns. The simulator runs on one thread (the caller), and CPU time rather
// than wall time keeps the figures meaningful on a shared machine.
double thread_cpu_nanoseconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

// CPU nanoseconds a tick of `simulator`, over `ticks` ticks.
double nanoseconds_per_tick(runtime::Simulator& simulator, ganglion::Tick ticks) {
  const double start = thread_cpu_nanoseconds();
  simulator.run(ticks);
  return (thread_cpu_nanoseconds() - start) / static_cast<double>(ticks);
}

void host_cost(benchmark::State& state, std::uint64_t neurons, double activity) {
  energy::RandomNetworkOptions options;
  options.neurons = neurons;
  options.activity = activity;

  // The same network (same seed, so the same synapses) at activity 0: the update phase alone.
  double baseline_ns = 0.0;
  {
    auto quiet_options = options;
    quiet_options.activity = 0.0;
    runtime::Network quiet = energy::build_random_network(quiet_options);
    runtime::Simulator simulator(quiet);
    simulator.run(kWarmupTicks);
    baseline_ns = nanoseconds_per_tick(simulator, kBaselineTicks);
  }

  runtime::Network network = energy::build_random_network(options);
  runtime::Simulator simulator(network);
  simulator.run(kWarmupTicks);
  const runtime::Counts before = simulator.counts();
  const double start = thread_cpu_nanoseconds();
  for (auto _ : state) simulator.run(kTicksPerIteration);
  const double elapsed = thread_cpu_nanoseconds() - start;
  const runtime::Counts counts = simulator.counts() - before;

  const double ticks = static_cast<double>(counts.ticks);
  const double ns_per_tick = elapsed / ticks;
  const double synops_per_tick = static_cast<double>(counts.synaptic_operations) / ticks;
  const double updates_per_tick =
      static_cast<double>(counts.neuron_updates_active + counts.neuron_updates_inactive) / ticks;
  state.counters["neurons"] = static_cast<double>(neurons);
  state.counters["activity"] = activity;
  state.counters["ns_per_tick"] = ns_per_tick;
  state.counters["synaptic_operations_per_tick"] = synops_per_tick;
  state.counters["neuron_updates_per_tick"] = updates_per_tick;
  state.counters["ns_per_neuron_update"] = baseline_ns / static_cast<double>(neurons);
  state.counters["ns_per_synaptic_operation"] = synops_per_tick > 0 ? (ns_per_tick - baseline_ns) / synops_per_tick : 0.0;
}

void BM_HostCostVsSize(benchmark::State& state) {
  host_cost(state, static_cast<std::uint64_t>(state.range(0)), 0.01);
}
BENCHMARK(BM_HostCostVsSize)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);

void BM_HostCostVsActivity(benchmark::State& state) {
  host_cost(state, 100000, static_cast<double>(state.range(0)) / 1000.0);
}
// Activity in per mille: 0, 0.1%, 1%, 5%, 10%.
BENCHMARK(BM_HostCostVsActivity)
    ->Arg(0)->Arg(1)->Arg(10)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
