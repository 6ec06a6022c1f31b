// `ganglion-run MODEL.nir` (nir::run_nir, kernels/nir/run_nir.h) writes NeuroBench's metrics (runtime/workload_metrics.h)
// into energy.json: on NIR task T1 (one Input → Affine 1×1 → LIF) they are counted by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "kernels/nir/run_nir.h"
#include "nir_test_support.h"

namespace ganglion::nir {
namespace {

namespace fs = std::filesystem;
using testing::test_file;

// T1's input has 34 spikes over its 1000 steps; the LIF fires 4 times (importer_test.cc). The run is 1000
// steps + 1 tick of latency. The input relay group is an input; the LIF group is the one activation
// layer, so the total membrane updates are its own.
// Every input spike is delivered through the one synapse (weight 1): 34 delivered and effective operations;
// Dense is one pair every tick.
TEST(RunNirMetrics, EnergyJsonHasTheHandCountedNeuroBenchMetricsOfTaskT1) {
  const fs::path out = fs::temp_directory_path() / ("ganglion-run-nir-metrics-" + std::to_string(::getpid()));
  fs::remove_all(out);
  std::ostringstream stdout_text, stderr_text;
  NirRunOptions options;
  options.model = test_file("t1_lif.nir");
  options.dt = 1e-4;
  options.ticks = 1000;
  options.inputs = {{"", test_file("t1_input.npy")}};
  options.quiet = true;
  options.out = out;
  const int status = run_nir(options, stdout_text, stderr_text);
  ASSERT_EQ(status, 0) << stderr_text.str();
  std::ifstream in(out / "energy.json");
  const nlohmann::json energy = nlohmann::json::parse(in);
  fs::remove_all(out);
  const nlohmann::json& m = energy.at("metrics");

  EXPECT_EQ(m["ticks"], 1001);
  EXPECT_EQ(m["neurons"], 2);
  EXPECT_EQ(m["synapses"], 1);
  EXPECT_EQ(m["possible_synapses"], 1);
  EXPECT_EQ(m["synaptic_operations"],
            (nlohmann::json{{"Dense", 1001}, {"Effective_MACs", 0}, {"Effective_ACs", 34}, {"delivered", 34}}));
  EXPECT_EQ(m["synaptic_operations"]["delivered"], energy["counts"]["synaptic_operations"]);
  EXPECT_EQ(m["connection_sparsity"], 0.0);
  EXPECT_EQ(m["activation_sparsity"], 1.0 - 4.0 / 1001.0);
  // The importer makes the LIF node's group first and the Input node's relay group after it.
  ASSERT_EQ(m["groups"].size(), 2u);
  const nlohmann::json& lif = m["groups"][0];
  const nlohmann::json& input = m["groups"][1];
  EXPECT_EQ(input["model"], "relay_source");
  EXPECT_EQ(input["input"], true);
  EXPECT_EQ(input["spikes"], 34);
  EXPECT_EQ(input["membrane_updates"], 0);
  EXPECT_EQ(lif["model"], "nir_neuron");
  EXPECT_EQ(lif["input"], false);
  EXPECT_EQ(lif["spikes"], 4);
  EXPECT_EQ(lif["activation_sparsity"], 1.0 - 4.0 / 1001.0);
  EXPECT_EQ(m["membrane_updates"], lif["membrane_updates"]);
  ASSERT_EQ(m["projections"].size(), 1u);
  EXPECT_EQ(m["projections"][0]["synaptic_operations"], m["synaptic_operations"]);
  EXPECT_EQ(m["projections"][0]["nonzero_weights"], 1);
}

}  // namespace
}  // namespace ganglion::nir
