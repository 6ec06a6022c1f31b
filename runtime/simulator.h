// ganglion/runtime/simulator.h — the Loihi-style tick scheduler.
//
// One tick t runs these phases:
//   deliver  each core takes the spike messages its peers emitted at t−1 and adds each synapse's
//            weight into the target's accumulator slot for tick t−1+delay (one synaptic operation
//            per synapse). Handlers only deposit; nothing integrates here.
//   update   each core runs its groups' update handlers over slot t, which emit spikes(t) and leave
//            the slot zeroed; once a thread has updated all its cores, it writes one message per
//            (spike, route) into per-destination outboxes (routing). One thread running every core
//            writes none during a run: its deliver walks the spikes' routes in the outboxes' order, and
//            the end of a run fills the outboxes, so between runs they hold what is in flight.
//   io       on one thread: output hooks see spikes(t); the tick source paces; the ingress drains
//            the events that entered during t, in (tick, source, sequence) order; input hooks see
//            them and may set modulators (reward) and inject input for t+1. This is where Lava's
//            LoihiProtocol has its pre-learning management phase, so a reward for the action of
//            tick t reaches the learning of tick t.
//   learn    each core applies its projections' rules to the rows that carried spikes(t−1), with
//            post spikes(t) and the modulators of tick t.
// Cores run deliver+update+routing in parallel on a fixed worker pool; learn(t) runs at the start of the
// next parallel section, before deliver(t+1), so a tick costs exactly one barrier, whose completion
// step is the io phase. Cores are bound to threads statically and only ever write their own state,
// and every read of a peer's outbox happens after a barrier, so results are bit-identical at any
// thread count.
//
// Checkpoints capture the whole state between ticks (weights, neuron state, accumulators, in-flight
// messages, the pending learn step, modulators, ledgers, ingress sequence numbers) and are written
// atomically; a resumed run continues bit-identically.
//
// Cost of the outboxes. There is one outbox per ordered pair of cores and tick parity: 2·C² vectors
// for C cores, each reserved at construction to the routes between its pair (16 bytes a route). The
// vector headers alone take 48·C² bytes (48 MB at 1024 cores, 3 KB at 8), and each core's deliver
// looks at C outboxes a tick, so a tick reads C² outbox sizes even when nothing spiked. That is why
// circuit files limit the core count (CircuitLimits::max_cores, 1024).
//
// Who owns which state. The Network owns structure, weights and neuron state; the Simulator is their
// only writer while it exists (runtime/network.h). The Simulator owns everything else that changes
// per tick: per core (CoreState) the accumulator ring, spike flags, delivered rows, rule state per
// synapse, the ledger and the numerical warnings, each written only by the core's worker thread; the outboxes, written by
// their source core in routing and read by their destination core after the barrier; and, written
// only in the io phase or between runs, the tick, the pending learn step, modulators, spikes(t),
// monitors, probes and the ingress. Hooks run in the io phase on one thread and may call
// set_modulator, inject and the read-only accessors.
//
// Ranks. With SimulatorOptions::ranks (runtime/rank_exchange.h, a job of P processes started by mpirun or
// srun), every rank holds the whole Network, built from the same seed, and simulates only its block of
// cores: rank r runs cores [C·r/P, C·(r+1)/P), in id order, so the blocks of ranks 0..P−1 cover the cores
// in ascending order. Routing still fills every outbox of the rank's cores; the completion step then does
// one exchange: each rank sends every other rank the messages from its cores to theirs (per source core
// and destination core, in routing order), its spikes(t) and whether it wants to stop, into buffers sized
// at construction (no allocation per tick). The received messages go into the outboxes of the remote
// source cores, so deliver reads every source core's messages in the same order as one process does, and
// spikes(t) is the whole network's on every rank: results are bit-identical to one process at any ranks ×
// threads, and hooks, spike monitors and weight monitors see the same on every rank. At the end of each
// run() the ranks sum their cores' ledgers, warnings and group activity (integer counts), so counts(),
// core_counts(), numerical_warnings() and group_activity() give the one-process values on every rank.
// A stop that a hook, the tick source or a signal asks for on one rank reaches the others with the next
// tick's exchange: every rank stops after the same tick, one tick after the request. Learning is local:
// the learn step of a core needs the rows delivered to it, its own neurons' spikes and the modulators,
// which the hooks set alike on every rank, so each rank learns only its own cores and holds their weights
// and rule state. Whatever reads weights gets the owners' values at the moment it reads them, through
// RankExchange::broadcast of each core's plastic synapses from its owner: a weight monitor at the ticks it
// samples, and finish(), which also gathers the last learn step's ledger, so after finish() every rank's
// Network holds the one-process weights. A state probe's sample takes each neuron's value from its owner
// (one RankExchange::sum of the values' bits a probe and tick). These collectives need every rank to add
// the same monitors and probes, in the same order, and to call finish() at the same point, as programs
// that build the same description do. Not distributed yet, and refused with a ConfigError: ingress sources
// (their events would reach one rank only). inject() into another rank's core is ignored there (every rank
// runs the same hooks, and the owner injects it).
//
// Checkpoints across ranks. save_checkpoint is a collective. Each rank writes a part, "<name>.g<G>.t<T>.part<R>"
// beside `path` (G: a generation no file there carries yet, T: the tick), holding what it owns: its cores'
// sections (weights, accumulators, spikes and flags, delivered rows, rule state, ledger), the rows in flight
// to its cores from every core (what its next deliver reads), and its neurons' values of every group's state
// fields (the slice of each field on its cores; a group that spans ranks has a slice in each part). Once the
// sum of the ranks' "written" flags says every part is durable, rank 0 writes `path` itself as a manifest:
// the identity, the tick, what every rank holds alike (the pending learn step, barriers, modulators, the
// ingress tick and sequence numbers), rank 0's user section, and per part its file name, core range and
// FNV-1a checksum. A save that fails or is cut off before the manifest is renamed into place leaves the
// previous manifest and its parts as they were: the last complete checkpoint is kept. After the new manifest,
// rank 0 removes the part files of `path` that it does not name (those matching the pattern, nothing else).
// Parts and manifest are found through a shared folder: every rank must see `path`'s folder.
// load_checkpoint takes a manifest or a one-process image, in one process or on any number of ranks: a rank
// reads the manifest and the parts holding any of its cores (one process reads all), and keeps its cores and
// its neurons' values; from a one-process image each rank keeps its cores. Every check of a one-process load
// applies to each part; the manifest's own (its identity and tick, a rank count of 0, core ranges that do not
// cover the cores in order, a part that is missing or whose checksum differs, checked before any state is
// overwritten) and a part's (another save's generation, rank or core range than the manifest names) are
// ConfigErrors naming the file and field. If any rank refuses, every rank throws, and if any rank's state
// changed, every rank is damaged (it aborts on run or save until a checkpoint loads), so no rank runs on
// alone. After a load every rank holds the owners' weights and ledgers, as after finish().
//
// Misuse aborts (runtime/check.h): a Simulator over a Network that NetworkBuilder::build() did not
// make, and, from a hook during a run, run(), finish(), save_checkpoint(), load_checkpoint() or adding a
// hook, monitor or probe. Wrong values (an unknown modulator or neuron, a bad checkpoint file) are ConfigErrors.
#pragma once

#include <barrier>
#include <boost/asio/io_context.hpp>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <semaphore>
#include <span>
#include <thread>
#include <vector>

#include "runtime/checkpoint_format.h"
#include "runtime/energy_ledger.h"
#include "runtime/ingress.h"
#include "runtime/network.h"
#include "runtime/numerical_warnings.h"
#include "runtime/rank_exchange.h"
#include "runtime/recording.h"
#include "runtime/tick_source.h"

namespace ganglion::runtime {

class Simulator;

// What one group's neurons did over the ticks a Simulator ran: the spikes and the updates the ledger counts
// (Counts::spikes, neuron_updates_active, neuron_updates_inactive), kept per core and group slice by the
// update phase (three additions per slice a tick). Not in checkpoints: load_checkpoint sets them to zero,
// so a resumed run's count from the resume on.
struct GroupActivity {
  std::uint64_t spikes = 0;
  std::uint64_t updates_active = 0;
  std::uint64_t updates_inactive = 0;
};

struct SimulatorOptions {
  unsigned threads = 1;
  std::size_t ingress_reserve = 4096;
  RankExchange* ranks = nullptr;  // the job's ranks, or null (or a job of one) for this process alone
};

// What io hooks see and may do. Valid only during the hook call.
class IoPhase {
 public:
  Tick tick() const { return tick_; }
  std::span<const NeuronId> spikes() const { return spikes_; }  // spikes(t), ascending global ids
  std::span<const Event> events() const { return events_; }     // input hooks only
  Simulator& simulator() { return simulator_; }
  void set_modulator(ModulatorId id, double value);
  void inject(NeuronId neuron, float value, std::uint32_t receptor = 0);  // arrives at t+1
  void request_stop() { stop_ = true; }

 private:
  friend class Simulator;
  IoPhase(Simulator& simulator, Tick tick, std::span<const NeuronId> spikes)
      : simulator_(simulator), tick_(tick), spikes_(spikes) {}
  Simulator& simulator_;
  Tick tick_;
  std::span<const NeuronId> spikes_;
  std::span<const Event> events_;
  bool stop_ = false;
};

struct RunResult {
  Tick ticks_run = 0;
  bool stopped_by_hook = false;
  bool stopped_by_source = false;
};

// How many threads this machine runs at once, measured once per process (about 50 ms): the same fixed
// integer loop on one thread, then on k threads together (k = std::thread::hardware_concurrency(), at
// most 8), the best of three of each. The capacity is k × (one thread's time) / (the k threads' time),
// rounded to the nearest integer, between 1 and k. A shared or throttled virtual machine can offer more
// hardware threads than it runs at once: on the 2-vCPU machines this project is built on, two busy
// threads get 0.7 to 1.0 times the throughput of one (docs/benchmarks.md, "Threads").
unsigned parallel_capacity();

// The thread count programs use when none is given (`--threads auto`, their default): one thread per
// kAutoNeuronsPerThread neurons, at most one per core of the network and at most `capacity`
// (parallel_capacity() unless given), and at least one. Below that share a tick is short enough that a
// second thread's barrier costs more than the thread saves: where it was measured, CUBA at 4000 and 16000
// neurons ran 3 and 2 times slower on two threads. The capacity is measured only when the network is big
// enough for two. Results do not depend on the count: they are the same at any.
inline constexpr std::size_t kAutoNeuronsPerThread = 50000;
unsigned auto_thread_count(const Network& network);
unsigned auto_thread_count(const Network& network, unsigned capacity);

class Simulator {
 public:
  using IoHook = std::function<void(IoPhase&)>;

  explicit Simulator(Network& network, SimulatorOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  Network& network() { return network_; }
  const Network& network() const { return network_; }
  Ingress& ingress() { return ingress_; }
  boost::asio::io_context& io_context() { return io_; }
  unsigned threads() const { return static_cast<unsigned>(workers_.size() + 1); }
  // The cores this rank simulates: [first, end); all of them in one process.
  CoreId first_local_core() const { return first_core_; }
  CoreId end_local_core() const { return end_core_; }
  bool simulates(CoreId core) const { return local(core); }
  // Replaces `values` with their sum over the job's ranks, on every rank: a collective, called by every rank
  // at the same point between runs. Nothing in one process.
  void sum_over_ranks(std::span<std::uint64_t> values) {
    if (ranks_ != nullptr) ranks_->sum(values);
  }

  // The next tick to run.
  Tick tick() const { return tick_; }

  // Hooks, monitors and probes are added between runs; adding one from a hook aborts (runtime/check.h).
  void add_output_hook(IoHook hook);
  void add_input_hook(IoHook hook);

  // Runs up to `ticks` ticks, paced by `source` (free-running when omitted). Stops early when a hook
  // asks or the source ends the run. An exception from a hook ends the run and is rethrown here.
  RunResult run(Tick ticks, TickSource& source);
  RunResult run(Tick ticks);

  // Applies the learning step left pending by the last tick. run() does this itself before the
  // next tick; call it to see final weights (across ranks, on every rank at the same point: see "Ranks").
  void finish();

  // Between runs or from hooks.
  void set_modulator(ModulatorId id, double value);
  double modulator(ModulatorId id) const { return modulators_.at(id); }
  void inject(NeuronId neuron, float value, std::uint32_t receptor = 0);

  // Totals over cores, including barriers.
  Counts counts() const;
  // Numerical trouble the models and rules reported, summed over cores (runtime/numerical_warnings.h).
  NumericalWarnings numerical_warnings() const;
  const Counts& core_counts(CoreId core) const { return core_state_.at(core).counts; }
  // Summed over the cores the group is placed on; the sums over groups are the ledger's spikes and updates.
  GroupActivity group_activity(GroupId group) const;
  std::span<const NeuronId> last_spikes() const { return spikes_; }

  SpikeMonitor& add_spike_monitor(GroupId group, Tick begin = 0, Tick end = kForever);
  StateProbe& add_state_probe(GroupId group, std::string field, std::vector<std::uint32_t> neurons);
  // Snapshots of a projection's weights at every tick t with t % every == 0 (runtime/recording.h).
  WeightMonitor& add_weight_monitor(ProjectionId projection, Tick every);

  // Whole-state checkpoint; `user` is an opaque section the app saves beside it (its own loop state), and
  // `identity` names the run it belongs to. The bytes are a function of the state alone (no padding, no
  // time), so the same state always gives the same file. Across ranks a collective writing a part per rank
  // and a manifest at `path` (see "Checkpoints across ranks"); a failure on any rank is a ConfigError on
  // every rank, and the last complete checkpoint is kept.
  void save_checkpoint(const std::filesystem::path& path, std::span<const std::byte> user = {},
                       const RunIdentity& identity = {}) const;
  // Restores a checkpoint made from the same network description and run, one process's or a manifest of
  // any number of ranks' parts (across ranks, a collective); returns the user section (rank 0's).
  // The file is read through read_bounded_file (kCheckpointFileBound) and every field is checked: the
  // identity equals `expected.identity`; 0 <= tick <= expected.max_tick, the barrier count equals the tick and
  // the ingress tick is the tick or the one before; modulators, weights and rule state are finite, weights inside their rule's clip
  // range; spike lists, delivered rows and in-flight rows name neurons and rows that exist. A refusal is a
  // ConfigError naming the file and the field; it leaves the state partly overwritten, so the Simulator
  // then refuses to run or save (an abort) until a checkpoint loads.
  std::vector<std::byte> load_checkpoint(const std::filesystem::path& path, const CheckpointExpectation& expected = {});
  // The same from a checkpoint image in memory; `name` stands in for the file name in errors (and a
  // manifest's parts are read from its folder).
  std::vector<std::byte> load_checkpoint_image(std::vector<std::byte> image, const std::string& name,
                                               const CheckpointExpectation& expected = {});

  static constexpr Tick kForever = std::numeric_limits<Tick>::max();

 private:
  struct CoreState {
    std::vector<float> accumulators;            // [slot][local][receptor]
    std::vector<std::uint32_t> spiked;          // local ids that spiked this tick
    std::vector<std::uint8_t> spiked_flag;      // per local neuron, this tick
    std::vector<std::uint32_t> arrived_rows;    // rows delivered this tick (plastic projections only)
    std::vector<LearnRow> learn_rows;           // scratch for the learn phase
    std::vector<double> synapse_state;          // [synapse][state_stride_] for rules with kSynapseState
    std::vector<std::uint8_t> row_arrived;      // per row: carried a spike this learn step (every-row rules)
    bool learns_every_row = false;              // holds rows of a projection whose rule may learn every row
    std::uint8_t uniform_delay = 0;             // the delay of every synapse here, or 0 if they differ
    Counts counts;
    NumericalWarnings warnings;                 // not checkpointed
    std::vector<GroupActivity> segment_activity;  // per Core::segments entry; not checkpointed
  };
  struct Completion {
    Simulator* simulator;
    void operator()() noexcept { simulator->io_phase(); }
  };

  void section(unsigned thread);
  void learn(CoreId core);
  void deliver(CoreId core);
  void deliver_spikes();
  std::size_t emitted_slot() const;
  void add_row(const Core& core, CoreState& state, const RowMessage& m, std::size_t base);
  void update(CoreId core);
  void prefetch_routes(CoreId core) const;
  // Counts core's spikes' messages and hops and prefetches the rows they feed; with into_outboxes, also
  // writes the messages into the outboxes of `parity`.
  void route(CoreId core, unsigned parity, bool into_outboxes);
  // The messages of core's spikes into the outboxes of `parity`, as route() writes them, counting nothing.
  void fill_outboxes(CoreId core, unsigned parity);
  void io_phase() noexcept;
  bool local(CoreId core) const { return core >= first_core_ && core < end_core_; }
  void plan_exchange();
  void exchange_with_ranks();
  void gather_core_results();
  // Every rank's copy of the weights of plastic projections (one, or all when none is named) becomes
  // their owner's; a collective, called at the same point on every rank.
  void share_weights(std::optional<ProjectionId> projection);
  // Every rank's last sample of state probe `probe` gets the owners' values of its neurons; a collective.
  void share_probe_sample(std::size_t probe);
  void worker_loop(unsigned thread);

  // Checkpoints (simulator.cc). A core's section, and the rows in flight from core `from` to core `to`.
  void write_core(CheckpointWriter& out, CoreId c) const;
  void write_in_flight(CheckpointWriter& out, CoreId from, CoreId to) const;
  // Reads core c's section into its state, or into `scratch` when another rank owns c (checked, then
  // dropped); `scratch` is only sized here.
  void read_core(CheckpointReader& in, CoreId c, CoreState& scratch);
  // Reads the rows in flight from `from` to `to` at `parity` and, if this rank owns `to`, restores them.
  // `routes_by_row[from]` is filled on first use: `from`'s routes sorted by (destination, row).
  void read_in_flight(CheckpointReader& in, CoreId from, CoreId to, unsigned parity,
                      std::vector<std::vector<std::uint32_t>>& routes_by_row, std::vector<std::uint32_t>& rows);
  void save_part_and_manifest(const std::filesystem::path& path, std::span<const std::byte> user,
                              const RunIdentity& identity) const;
  std::vector<std::byte> part_image(std::uint64_t generation, const RunIdentity& identity) const;
  // Loads a one-process image or a manifest and its parts, on this rank alone.
  std::vector<std::byte> load_any(std::vector<std::byte> image, const std::string& name, const CheckpointExpectation& expected);
  std::vector<std::byte> load_image(std::vector<std::byte> image, const std::string& name, const CheckpointExpectation& expected);
  std::vector<std::byte> load_manifest(std::vector<std::byte> image, const std::string& name,
                                       const CheckpointExpectation& expected);
  // Across ranks: runs `load` on every rank, and succeeds on all or fails on all (a collective).
  std::vector<std::byte> load_collectively(const std::string& name, const std::function<std::vector<std::byte>()>& load);

  std::vector<RowMessage>& outbox(unsigned parity, CoreId from, CoreId to) {
    return outboxes_[(parity * cores_ + from) * cores_ + to];
  }
  const std::vector<RowMessage>& outbox(unsigned parity, CoreId from, CoreId to) const {
    return outboxes_[(parity * cores_ + from) * cores_ + to];
  }

  Network& network_;
  std::size_t cores_;
  std::size_t slots_;
  std::vector<CoreState> core_state_;
  std::vector<std::vector<RowMessage>> outboxes_;     // [parity][from][to] -> row messages
  std::vector<bool> plastic_;                         // per projection
  std::vector<bool> every_row_;                       // per projection: its rule may ask for every row
  std::uint32_t state_stride_ = 0;                    // doubles of rule state per synapse (max over rules)
  std::vector<double> modulators_;
  std::vector<NeuronId> spikes_;
  Ingress ingress_;
  boost::asio::io_context io_;
  std::vector<IoHook> output_hooks_;
  std::vector<IoHook> input_hooks_;
  std::vector<std::unique_ptr<SpikeMonitor>> spike_monitors_;
  std::vector<std::unique_ptr<StateProbe>> state_probes_;
  // Across ranks, per state probe: which of its neurons this rank simulates, and room for one sample's bits.
  struct ProbeShare {
    std::vector<std::uint8_t> local;
    std::vector<std::uint64_t> bits;
  };
  std::vector<ProbeShare> probe_shares_;
  std::vector<std::unique_ptr<WeightMonitor>> weight_monitors_;

  // Ranks: null in one process. The rank block layout (to rank q, and from it): a u32 stop flag, a u32
  // spike count and the spikes (global ids), then for each source core of the sender and each destination
  // core of the receiver, in id order, a u32 message count and the messages (16 B each).
  RankExchange* ranks_ = nullptr;
  CoreId first_core_ = 0;
  CoreId end_core_ = 0;
  std::vector<CoreId> rank_first_core_;  // per rank, and one past the last
  std::vector<std::byte> send_buffer_;
  std::vector<std::byte> receive_buffer_;
  std::vector<int> send_counts_, send_offsets_, receive_counts_, receive_offsets_;
  std::vector<std::uint64_t> gathered_;  // the cores' counts, warnings and activity, summed over ranks per run
  bool stop_requested_ = false;  // this rank asked to stop; the next exchange tells the others
  bool stop_agreed_ = false;     // some rank asked at the tick before

  // One thread and one process: deliver walks the spikes of t−1 and their routes instead of outboxes.
  bool deliver_from_spikes_ = false;
  // The messages of t−1 are in the outboxes: always between runs and at a run's first tick, and at every
  // tick unless deliver_from_spikes_.
  bool in_outboxes_ = true;
  Tick tick_ = 0;
  bool learn_pending_ = false;
  bool running_ = false;  // inside run(): hooks may not start another run or change the hook lists
  bool damaged_ = false;  // a refused checkpoint left the state partly overwritten
  std::uint64_t barriers_ = 0;

  // Run control, written only in the io phase (ordered by the barrier).
  Tick run_end_ = 0;
  Tick run_ticks_ = 0;
  TickSource* source_ = nullptr;
  bool done_ = true;
  RunResult result_;
  std::exception_ptr error_;

  // Worker pool: threads 1..T−1; the caller of run() is thread 0.
  std::barrier<Completion> barrier_;
  std::counting_semaphore<> start_{0};
  std::barrier<> finish_barrier_;
  bool quit_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace ganglion::runtime
