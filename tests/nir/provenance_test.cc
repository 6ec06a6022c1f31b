#include "kernels/nir/provenance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include "kernels/builtin_registry.h"
#include "kernels/nir/circuit_writer.h"
#include "nir_test_support.h"

namespace ganglion::nir {
namespace {

using ::testing::HasSubstr;

// A file through `ganglion-nir convert IN.nir OUT.yaml` and `convert OUT.yaml BACK.nir`, in memory.
struct RoundTrip {
  std::string text;                  // the circuit file
  circuit::Circuit circuit;
  CircuitExport exported;
};

RoundTrip convert(const std::string& file, ImportOptions options, double dt, const std::string& edit_from = "",
                  const std::string& edit_to = "") {
  options.dt = dt;
  const NirFile nir = read_nir(testing::test_file(file));
  RoundTrip out;
  out.text = circuit_text(nir, import_nir(nir, options), options, file);
  if (!edit_from.empty()) {
    const auto at = out.text.find(edit_from);
    EXPECT_NE(at, std::string::npos) << edit_from;
    if (at != std::string::npos) out.text.replace(at, edit_from.size(), edit_to);
  }
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  out.circuit = circuit::parse_circuit(out.text, file + ".yaml", registry);
  out.exported = export_circuit(out.circuit, ExportOptions{dt, {}});
  return out;
}

// Every dataset of `back` is the one of `original` at the same path: kind, dtype width, signedness,
// scalar or not, shape, and the values bit for bit (float32 values compare as their exact doubles).
void expect_same_group(const Group& original, const Group& back) {
  ASSERT_EQ(back.datasets.size(), original.datasets.size()) << original.path;
  for (std::size_t k = 0; k < original.datasets.size(); ++k) {
    const Dataset& a = original.datasets[k];
    const Dataset& b = back.datasets[k];
    SCOPED_TRACE(a.path);
    ASSERT_EQ(b.name, a.name);
    EXPECT_EQ(b.kind, a.kind);
    EXPECT_EQ(b.dtype(), a.dtype());
    EXPECT_EQ(b.element_bytes, a.element_bytes);
    EXPECT_EQ(b.scalar, a.scalar);
    EXPECT_EQ(b.shape, a.shape);
    ASSERT_EQ(b.floats.size(), a.floats.size());
    if (!a.floats.empty()) {  // (memcmp of an empty vector's null data() is undefined)
      EXPECT_EQ(std::memcmp(b.floats.data(), a.floats.data(), a.floats.size() * sizeof(double)), 0);
    }
    EXPECT_EQ(b.integers, a.integers);
    EXPECT_EQ(b.strings, a.strings);
  }
  ASSERT_EQ(back.groups.size(), original.groups.size()) << original.path;
  for (std::size_t k = 0; k < original.groups.size(); ++k) {
    ASSERT_EQ(back.groups[k].path, original.groups[k].path);
    expect_same_group(original.groups[k], back.groups[k]);
  }
}

// The round trip written to disk and read back, compared with the original file, tree for tree.
void expect_round_trip(const std::string& file, const ImportOptions& options, double dt) {
  const RoundTrip trip = convert(file, options, dt);
  ASSERT_TRUE(trip.exported.recorded_graph) << trip.exported.note;
  EXPECT_EQ(trip.exported.note, "");
  const auto back = testing::test_files() / ("back_" + file);
  write_hdf5_tree(back, trip.exported.tree);
  expect_same_group(read_hdf5_tree(testing::test_file(file)).root, read_hdf5_tree(back).root);
  // The file written back reads as a NIR graph that builds the same network again.
  const NirFile reread = read_nir(back);
  ImportOptions with_dt = options;
  with_dt.dt = dt;
  EXPECT_EQ(import_nir(reread, with_dt).network->synapse_count(), trip.circuit.network->synapse_count());
}

TEST(NirToCircuitToNir, LifChainWithAffineLinearScaleAndDelayKeepsEveryDataset) {
  expect_round_trip("rt_lif_chain.nir", {}, 1e-4);
}

TEST(NirToCircuitToNir, PaperLifTaskKeepsItsFloat32FieldsVersionAndMissingVReset) {
  expect_round_trip("t1_lif.nir", {}, 1e-4);
}

TEST(NirToCircuitToNir, RecurrentCubaLifOfTheT3ShapeKeepsEveryDataset) {
  expect_round_trip("rt_t3_rnn.nir", {}, 1e-4);
}

TEST(NirToCircuitToNir, SpikingCnnOfTheT2ShapeKeepsConvPoolFlattenAndAffineNodes) {
  expect_round_trip("rt_t2_cnn.nir", {}, 1.0);
}

TEST(NirToCircuitToNir, ConvolutionWithPaddingSameKeepsItsPaddingString) {
  expect_round_trip("rt_conv_same.nir", {}, 1.0);
}

// Import a graph, export it: the parsed file is written back as it was read.
TEST(ExportGraph, WritesEveryParsedFileBackWithItsDatasets) {
  for (const char* file : {"conv1d.nir", "avgpool_li.nir", "v020_conv_cubalif.nir", "controller.nir", "conv_counts.nir",
                           "per_neuron_tau.nir"}) {
    SCOPED_TRACE(file);
    const auto back = testing::test_files() / (std::string("exported_") + file);
    write_hdf5_tree(back, export_graph(read_nir(testing::test_file(file))));
    expect_same_group(read_hdf5_tree(testing::test_file(file)).root, read_hdf5_tree(back).root);
  }
}

TEST(NirToCircuitToNir, NestedRecurrentGraphKeepsItsSubgraphAndOptions) {
  ImportOptions options;
  options.reset = kernels::NirNeuron::Reset::kSubtract;
  options.integration = kernels::NirNeuron::Integration::kExact;
  expect_round_trip("nested_rleaky.nir", options, 1e-4);
  const RoundTrip trip = convert("nested_rleaky.nir", options, 1e-4);
  const auto provenance = read_provenance(trip.circuit);
  ASSERT_TRUE(provenance.has_value());
  EXPECT_EQ(provenance->options.reset, kernels::NirNeuron::Reset::kSubtract);
  EXPECT_EQ(provenance->options.integration, kernels::NirNeuron::Integration::kExact);
}

TEST(NirToCircuitToNir, Float64WeightsKeepTheirBitsWhileTheCircuitRunsTheirFloat32Rounding) {
  expect_round_trip("rt_inexact_weights.nir", {}, 1e-3);
  const RoundTrip trip = convert("rt_inexact_weights.nir", {}, 1e-3);
  const auto synapses = synapses_by_projection(*trip.circuit.network);
  ASSERT_EQ(synapses.size(), 1u);
  ASSERT_EQ(synapses[0].size(), 2u);
  EXPECT_EQ(synapses[0][0].weight, 0.1f);
  EXPECT_EQ(synapses[0][1].weight, static_cast<float>(1.0 / 3.0));
  EXPECT_THAT(trip.text, HasSubstr("weight: {dtype: float64, shape: [1, 2], values: \"0.10000000000000001 0.33333333333333331\"}"));
}

TEST(NirToCircuitToNir, EditedWeightIsWrittenFromTheNetworkWithANote) {
  const RoundTrip trip = convert("rt_t3_rnn.nir", {}, 1e-4, "        - [0, 0, ", "        - [0, 0, 0.75, 1]\n        - [0, 0, ");
  EXPECT_FALSE(trip.exported.recorded_graph);
  EXPECT_THAT(trip.exported.note, HasSubstr("connection 'input->lif1.lif': its synapses differ"));
  EXPECT_EQ(trip.exported.outputs, std::vector<std::string>{"lif2"});
}

TEST(NirToCircuitToNir, EditedNeuronParameterIsWrittenFromTheNetworkWithANote) {
  const RoundTrip trip = convert("rt_lif_chain.nir", {}, 1e-4, "v_threshold: 0.5,", "v_threshold: 0.625,");
  EXPECT_FALSE(trip.exported.recorded_graph);
  EXPECT_THAT(trip.exported.note, HasSubstr("group 'lif': v_threshold differs"));
}

TEST(NirToCircuitToNir, ChangedBiasIsWrittenFromTheNetworkWithANote) {
  const RoundTrip trip = convert("rt_lif_chain.nir", {}, 1e-4, "generator: constant, target: \"lif\", value: 0.25",
                                 "generator: constant, target: \"lif\", value: 0.5");
  EXPECT_FALSE(trip.exported.recorded_graph);
  EXPECT_THAT(trip.exported.note, HasSubstr("its constant inputs are not the graph's biases"));
}

TEST(NirToCircuitToNir, AnotherDtIsRefusedSayingWhyTheRecordedGraphWasNotWritten) {
  ImportOptions options;
  options.dt = 1e-4;
  const NirFile nir = read_nir(testing::test_file("t1_lif.nir"));
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const circuit::Circuit c = circuit::parse_circuit(circuit_text(nir, import_nir(nir, options), options, "t1"), "t1.yaml", registry);
  try {
    export_circuit(c, ExportOptions{2e-4, {}});
    ADD_FAILURE() << "a circuit of dt 1e-4 was written with dt 2e-4";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("group '1': field 'dt': built with dt"));
    EXPECT_THAT(e.what(), HasSubstr("the recorded graph was not written because the circuit is no longer the NIR graph of "
                                    "its nir: section (it was converted with dt 0.0001, not --dt 0.00020000000000000001)"));
  }
}

// The error that reading the t1_lif.nir circuit's section gives once convert() has replaced `from` with `to`.
std::string section_error(const std::string& from, const std::string& to) {
  try {
    const RoundTrip trip = convert("t1_lif.nir", {}, 1e-4, from, to);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "the section was read";
}

TEST(NirToCircuitToNir, RejectsASectionWhoseValuesDoNotFillTheShape) {
  EXPECT_EQ(section_error("weight: {dtype: float32, shape: [1, 1], values: \"1\"}",
                          "weight: {dtype: float32, shape: [1, 2], values: \"1\"}"),
            "t1_lif.nir.yaml:31:59: field 'nir.graph.nodes[0].fields.weight.values': holds 1 values; the shape has 2");
}

TEST(NirToCircuitToNir, RejectsASectionWithAFieldItsNodeTypeLacks) {
  EXPECT_EQ(section_error("fields:\n          bias:",
                          "fields:\n          tau: {dtype: float64, shape: [1], values: \"1\"}\n          bias:"),
            "t1_lif.nir.yaml:19:3 (the nir section): HDF5 path '/node/nodes/0/tau': unexpected dataset; a Affine node "
            "has weight, bias");
}

TEST(NirToCircuitToNir, RejectsAnUnknownSectionKeyAtTheKeyListingTheKnownOnes) {
  EXPECT_EQ(section_error("  integration: euler\n", "  integration: euler\n  intgration: exact\n"),
            "t1_lif.nir.yaml:24:3: field 'nir.intgration': unknown key 'intgration'; expected one of: dt, reset, current, "
            "integration, version, graph");
}

TEST(NirToCircuitToNir, RejectsAMistypedOptionOrExtentAtItsValue) {
  EXPECT_EQ(section_error("  reset: value\n", "  reset: zero\n"),
            "t1_lif.nir.yaml:21:10: field 'nir.reset': expected value or subtract, got 'zero'");
  EXPECT_EQ(section_error("shape: [1, 1]", "shape: [1, -1]"),
            "t1_lif.nir.yaml:31:47: field 'nir.graph.nodes[0].fields.weight.shape[1]': expected an integer in [0, 67108864], "
            "got '-1'");
  EXPECT_EQ(section_error("  dt: ", "  dt: [1]\n  old_dt: "),
            "t1_lif.nir.yaml:20:7: field 'nir.dt': expected a finite number, found a list");
}

}  // namespace
}  // namespace ganglion::nir
