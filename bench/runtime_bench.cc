// ganglion-bench: the runtime's benchmark cases (docs/benchmarks.md).
//
//   BM_Cuba                  the CUBA network (4000 neurons), 1 s of model time (10000 ticks), 1 thread
//   BM_SynapticEvents/N      synaptic events per second against network size N = 10^3 .. 10^6
//   BM_IngressLatency        post from another thread -> input hook -> injected spike -> output hook
//   BM_CubaThreads/scale/T   thread scaling, CUBA at 1×, 4× and 16× size, T = 1, 2 and 0 (auto_thread_count)
//   BM_CubaUpdate            the CUBA neuron update alone, a tick of the 4000 neurons an iteration
//   BM_MemoryCopy/bytes      this machine's copy bandwidth, one thread: memcpy of a buffer of that size
// Network construction is never timed. Counters are per run of the case unless named *_per_second.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "kernels/cuba_lif.h"
#include "kernels/cuba_network.h"
#include "kernels/sources.h"
#include "runtime/ingress.h"
#include "runtime/network.h"
#include "runtime/simulator.h"

namespace {

namespace kernels = ganglion::kernels;
namespace runtime = ganglion::runtime;
using ganglion::Tick;

double bytes_per_synapse(const runtime::Network& network) {
  return static_cast<double>(network.synapse_bytes()) / static_cast<double>(network.synapse_count());
}

void BM_Cuba(benchmark::State& state) {
  constexpr Tick kTicks = 10000;  // 1 s at dt = 0.1 ms
  runtime::Counts counts;
  double bytes = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    runtime::Network network = kernels::build_cuba_network();
    bytes = bytes_per_synapse(network);
    {
      runtime::Simulator simulator(network, {.threads = 1});
      state.ResumeTiming();
      simulator.run(kTicks);
      state.PauseTiming();
      counts = simulator.counts();
    }
    state.ResumeTiming();
  }
  state.counters["spikes"] = static_cast<double>(counts.spikes);
  state.counters["mean_rate_hz"] = static_cast<double>(counts.spikes) / 4000.0;
  state.counters["synaptic_operations"] = static_cast<double>(counts.synaptic_operations);
  state.counters["bytes_per_synapse"] = bytes;
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(counts.synaptic_operations));
}
BENCHMARK(BM_Cuba)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// N Poisson sources (1% a tick) each reaching 100 of N relay neurons (which never fire), so the
// synaptic work per tick is N events at every size: 100 · 0.01 · N. 65536 compartments a core and
// no fan-in/fan-out limit keep the core count (and the outbox matrix) moderate at 10^6.
void BM_SynapticEvents(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  constexpr double kFanOut = 100.0;
  constexpr Tick kTicks = 50;
  runtime::NetworkConfig config;
  config.max_delay = 4;
  config.limits = {65536, 0, 0};
  config.seed = 11;
  runtime::NetworkBuilder builder(config);
  builder.add_group<kernels::PoissonSource>("sources", n, {.probability = 0.01, .stream = 0});
  builder.add_group<kernels::RelaySource>("targets", n, {.threshold = 1e30});
  builder.connect("sources->targets", "sources", "targets",
                  runtime::Connectivity::fixed_probability(std::min(1.0, kFanOut / static_cast<double>(n))),
                  runtime::WeightInit::uniform(0.0f, 1.0f), 1);
  runtime::Network network = std::move(builder).build();
  runtime::Simulator simulator(network, {.threads = 1});
  simulator.run(5);  // warm-up
  const runtime::Counts before = simulator.counts();
  for (auto _ : state) simulator.run(kTicks);
  const runtime::Counts done = simulator.counts() - before;
  state.SetItemsProcessed(static_cast<std::int64_t>(done.synaptic_operations));
  state.counters["neurons"] = static_cast<double>(2 * n);
  state.counters["synapses"] = static_cast<double>(network.synapse_count());
  state.counters["bytes_per_synapse"] = bytes_per_synapse(network);
  state.counters["synaptic_events_per_tick"] =
      static_cast<double>(done.synaptic_operations) / static_cast<double>(done.ticks);
}
BENCHMARK(BM_SynapticEvents)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

// One relay neuron. A poster thread posts a kSpikeInput event and stamps the time; the input hook of
// the tick that drains it injects into the neuron, which fires at the next tick, where an output hook
// stamps the time again. One event in flight at a time; latency = output stamp − post stamp.
void BM_IngressLatency(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  constexpr int kSamples = 5000;
  runtime::NetworkBuilder builder;
  builder.add_group<kernels::RelaySource>("relay", 1, {.threshold = 0.5});
  runtime::Network network = std::move(builder).build();
  std::vector<double> latencies_us;
  latencies_us.reserve(kSamples);
  for (auto _ : state) {
    runtime::Simulator simulator(network, {.threads = 1});
    const runtime::SourceId source = simulator.ingress().add_source("bench");
    std::atomic<Clock::rep> posted_at{0};
    std::atomic<bool> in_flight{false};
    std::atomic<bool> quit{false};
    latencies_us.clear();
    simulator.add_input_hook([](runtime::IoPhase& io) {
      for (const runtime::Event& e : io.events()) {
        if (e.kind == runtime::EventKind::kSpikeInput) {
          io.inject(static_cast<ganglion::NeuronId>(e.code), static_cast<float>(e.value[0]));
        }
      }
    });
    simulator.add_output_hook([&](runtime::IoPhase& io) {
      if (io.spikes().empty()) return;
      const Clock::duration waited{Clock::now().time_since_epoch().count() - posted_at.load(std::memory_order_acquire)};
      latencies_us.push_back(std::chrono::duration<double, std::micro>(waited).count());
      in_flight.store(false, std::memory_order_release);
      if (latencies_us.size() >= static_cast<std::size_t>(kSamples)) io.request_stop();
    });
    std::thread poster([&] {
      while (!quit.load(std::memory_order_acquire)) {
        if (in_flight.load(std::memory_order_acquire)) continue;
        // Space the posts so each lands at a random point of a tick.
        const auto until = Clock::now() + std::chrono::microseconds(20);
        while (Clock::now() < until) {
        }
        in_flight.store(true, std::memory_order_release);
        posted_at.store(Clock::now().time_since_epoch().count(), std::memory_order_release);
        simulator.ingress().post(source, runtime::EventKind::kSpikeInput, 0, {1.0});
      }
    });
    simulator.run(Tick{1} << 40);
    quit.store(true, std::memory_order_release);
    poster.join();
  }
  std::sort(latencies_us.begin(), latencies_us.end());
  const auto at = [&](double q) {
    return latencies_us[static_cast<std::size_t>(q * static_cast<double>(latencies_us.size() - 1))];
  };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = latencies_us.back();
  state.counters["samples"] = static_cast<double>(latencies_us.size());
}
BENCHMARK(BM_IngressLatency)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// CUBA at scale 1 (5 cores of 800) and 4 (16000 neurons, 8 cores of 2000, fan-in/out unlimited),
// 2000 ticks, at 1 and 2 threads. Spikes are the same at both thread counts.
void BM_CubaThreads(benchmark::State& state) {
  const auto scale = static_cast<double>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  constexpr Tick kTicks = 2000;
  runtime::Counts counts;
  for (auto _ : state) {
    state.PauseTiming();
    kernels::CubaNetworkOptions options;
    options.scale = scale;
    if (scale != 1.0) options.limits = {2000, 0, 0};
    runtime::Network network = kernels::build_cuba_network(options);
    {
      const unsigned used = threads == 0 ? runtime::auto_thread_count(network) : threads;
      state.counters["threads_used"] = used;
      runtime::Simulator simulator(network, {.threads = used});
      state.ResumeTiming();
      simulator.run(kTicks);
      state.PauseTiming();
      counts = simulator.counts();
    }
    state.ResumeTiming();
  }
  state.counters["spikes"] = static_cast<double>(counts.spikes);
  state.counters["ticks_per_second"] =
      benchmark::Counter(static_cast<double>(kTicks) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(counts.synaptic_operations));
}
// What the machine gives: the capacity runtime::auto_thread_count works with (threads it runs at once).
void BM_ParallelCapacity(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(runtime::parallel_capacity());
  state.counters["hardware_threads"] = std::thread::hardware_concurrency();
  state.counters["parallel_capacity"] = runtime::parallel_capacity();
}
BENCHMARK(BM_ParallelCapacity)->Iterations(1);

BENCHMARK(BM_CubaThreads)
    ->ArgsProduct({{1, 4, 16}, {1, 2, 0}})
    ->ArgNames({"scale", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

// The CUBA network's neuron update alone, one tick an iteration: CubaLif::update_batch over 4000 neurons in
// the five 800-neuron cores of the Loihi layout, with the inputs of a tick of the network: 184 weights (18.4 M
// synaptic operations in 100 000 ticks), four excitatory to one inhibitory. Per neuron it reads and writes
// v, ge, gi, refractory and the two input slots: 48 B, counted in bytes_moved_per_second to set beside
// BM_MemoryCopy/96000, which reads and writes the same 192 000 B a tick.
void BM_CubaUpdate(benchmark::State& state) {
  constexpr std::uint32_t kNeurons = 4000, kCore = 800;
  const kernels::CubaLif::Params params;
  kernels::CubaLif::State s;
  s.resize(kNeurons, params, runtime::StateInit{1, 0});
  std::vector<float> input(2 * kNeurons, 0.0f);
  std::vector<std::uint8_t> spiked(runtime::kUpdateBatch);
  // Random targets drawn before timing, 64 ticks' worth replayed in turn: an input slot, 2·neuron for ge and
  // 2·neuron + 1 for gi.
  constexpr std::uint32_t kEventsPerTick = 184, kPatterns = 64;
  std::vector<std::uint32_t> inputs(kEventsPerTick * kPatterns);
  std::minstd_rand draw(1);
  for (auto& slot : inputs) {
    const auto target = static_cast<std::uint32_t>(draw() % kNeurons);
    slot = 2 * target + (draw() % 5 == 0 ? 1 : 0);
  }
  std::uint64_t spikes = 0;
  Tick tick = 0;
  for (auto _ : state) {
    // The network's weights, four excitatory (ge, +1.62 mV) to one inhibitory (gi, −9 mV).
    const std::uint32_t* events = inputs.data() + (tick % kPatterns) * kEventsPerTick;
    for (std::uint32_t k = 0; k < kEventsPerTick; ++k) input[events[k]] += (events[k] & 1) != 0 ? -9.0f : 1.62f;
    const runtime::UpdateContext context{tick++, 1, 0};
    for (std::uint32_t first = 0; first < kNeurons; first += kCore) {
      spikes += kernels::CubaLif::update_batch(params, s, first, first + kCore, input.data() + 2 * first, 2, context,
                                               spiked.data())
                    .spikes;
    }
    benchmark::DoNotOptimize(spikes);
  }
  state.counters["spikes_per_tick"] = static_cast<double>(spikes) / static_cast<double>(state.iterations());
  state.counters["bytes_moved_per_second"] = benchmark::Counter(
      48.0 * kNeurons * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CubaUpdate)->Unit(benchmark::kMicrosecond);

// The bandwidth the synaptic work is measured against (docs/benchmarks.md): one thread copies a buffer of
// `bytes` into another, so the bytes moved are 2 × bytes a copy (read and written). 96 000 B is what a CUBA
// tick's update reads (BM_CubaUpdate); 1 MiB stays in the caches; 256 MiB goes to DRAM.
void BM_MemoryCopy(benchmark::State& state) {
  const auto bytes = static_cast<std::size_t>(state.range(0));
  std::vector<char> from(bytes, 1);
  std::vector<char> to(bytes, 0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), bytes);
    benchmark::ClobberMemory();
  }
  state.counters["bytes_moved_per_second"] =
      benchmark::Counter(2.0 * static_cast<double>(bytes) * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MemoryCopy)->Arg(96000)->Arg(1 << 20)->Arg(1 << 28)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
