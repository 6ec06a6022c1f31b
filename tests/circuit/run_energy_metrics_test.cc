// ganglion-run's energy.json carries NeuroBench's metrics (runtime/workload_metrics.h) of the circuit it ran:
// the hand-counted 3-layer network of tests/data/circuits/three_layers_metrics.yaml gives exactly the
// figures counted in its comment, at one thread on one core and at two threads over four cores.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace ganglion {
namespace {

namespace fs = std::filesystem;

#ifdef GANGLION_RUN_BINARY
nlohmann::json run_energy_json(const std::string& flags) {
  const fs::path out = fs::temp_directory_path() / ("ganglion-run-metrics-" + std::to_string(::getpid()));
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " GANGLION_TEST_DATA_DIR
                              "/circuits/three_layers_metrics.yaml --ticks 6 --quiet --force --out " +
                              out.string() + " " + flags + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command;
  std::ifstream in(out / "energy.json");
  const nlohmann::json energy = nlohmann::json::parse(in);
  fs::remove_all(out);
  return energy;
}

// By hand over ticks 0..5: in0 and in1 fire at 0, 2, 4; h0 and h1 at 1, 3, 5; o0 at 2 and 4; h2 and o1
// never (o1 integrates 0.4 at 2 and 4, its membrane changing at 2..5). A spike is delivered the next tick, so the last tick's are not. Dense is 6 ticks × 6 pairs per
// connection; a zero weight is delivered but not effective.
nlohmann::json hand_counted_metrics() {
  using nlohmann::json;
  const json ops_in = {{"Dense", 36}, {"Effective_MACs", 0}, {"Effective_ACs", 6}, {"delivered", 9}};
  const json ops_out = {{"Dense", 36}, {"Effective_MACs", 0}, {"Effective_ACs", 6}, {"delivered", 8}};
  return {{"neurons", 7},
          {"synapses", 8},
          {"possible_synapses", 12},
          {"ticks", 6},
          {"synaptic_operations", {{"Dense", 72}, {"Effective_MACs", 0}, {"Effective_ACs", 12}, {"delivered", 17}}},
          {"activation_sparsity", 1.0 - 8.0 / 30.0},
          {"membrane_updates", 12},
          {"connection_sparsity", 1.0 - 6.0 / 12.0},
          {"groups",
           {{{"name", "in"}, {"model", "periodic_source"}, {"input", true}, {"neurons", 2}, {"spikes", 6},
             {"activation_sparsity", 1.0 - 6.0 / 12.0}, {"membrane_updates", 0}, {"footprint_bytes", 0}},
            {{"name", "hidden"}, {"model", "paper_lif"}, {"input", false}, {"neurons", 3}, {"spikes", 6},
             {"activation_sparsity", 1.0 - 6.0 / 18.0}, {"membrane_updates", 6}, {"footprint_bytes", 36}},
            {{"name", "out"}, {"model", "paper_lif"}, {"input", false}, {"neurons", 2}, {"spikes", 2},
             {"activation_sparsity", 1.0 - 2.0 / 12.0}, {"membrane_updates", 6}, {"footprint_bytes", 24}}}},
          {"projections",
           {{{"name", "in->hidden"}, {"pre", "in"}, {"post", "hidden"}, {"plastic", false}, {"synapses", 3},
             {"dense_weights", 6}, {"nonzero_weights", 2}, {"connection_sparsity", 1.0 - 2.0 / 6.0},
             {"synaptic_operations", ops_in}},
            {{"name", "hidden->out"}, {"pre", "hidden"}, {"post", "out"}, {"plastic", false}, {"synapses", 5},
             {"dense_weights", 6}, {"nonzero_weights", 4}, {"connection_sparsity", 1.0 - 4.0 / 6.0},
             {"synaptic_operations", ops_out}}}}};
}

// The byte counts depend on the placement (rows and routes per core), so they are checked on one core.
void erase_placement_bytes(nlohmann::json& metrics) {
  for (const char* key : {"footprint_bytes", "synapse_bytes", "neuron_state_bytes", "routing_bytes"}) {
    metrics.erase(key);
  }
  for (auto& projection : metrics["projections"]) projection.erase("footprint_bytes");
}

TEST(RunEnergyMetrics, EnergyJsonHasTheHandCountedNeuroBenchMetricsOfTheCircuit) {
  nlohmann::json metrics = run_energy_json("--threads 1")["metrics"];
  // One core: synapses 9 B, routes 16 B a row (in: 2 rows; hidden: 3), 24 B for each projection's rows on
  // the core and no row table (neither learns); the fan-out table of 7 neurons and one past; 3 + 2 paper
  // LIF neurons of a double and an int32.
  EXPECT_EQ(metrics["projections"][0]["footprint_bytes"], 3 * 9 + 24 + 2 * 16);
  EXPECT_EQ(metrics["projections"][1]["footprint_bytes"], 5 * 9 + 24 + 3 * 16);
  EXPECT_EQ(metrics["routing_bytes"], 8 * 16);
  EXPECT_EQ(metrics["synapse_bytes"], 83 + 117 + 128);
  EXPECT_EQ(metrics["neuron_state_bytes"], 60);
  EXPECT_EQ(metrics["footprint_bytes"], 83 + 117 + 128 + 60);
  erase_placement_bytes(metrics);
  EXPECT_EQ(metrics, hand_counted_metrics()) << metrics.dump(2);
}

TEST(RunEnergyMetrics, MetricsAreTheSameAtTwoThreadsOverFourCores) {
  const nlohmann::json energy = run_energy_json("--threads 2 --set compartments=2");
  EXPECT_EQ(energy["counts"]["routed_messages"], 21);  // spikes now cross cores
  nlohmann::json metrics = energy["metrics"];
  erase_placement_bytes(metrics);
  EXPECT_EQ(metrics, hand_counted_metrics()) << metrics.dump(2);
}

TEST(RunEnergyMetrics, EnergyJsonKeepsTheLedgerCountsBesideTheMetrics) {
  const nlohmann::json energy = run_energy_json("--threads 1");
  EXPECT_EQ(energy["counts"]["spikes"], 14);
  EXPECT_EQ(energy["counts"]["synaptic_operations"], energy["metrics"]["synaptic_operations"]["delivered"]);
}
#endif

}  // namespace
}  // namespace ganglion
