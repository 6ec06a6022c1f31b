// The example Izhikevich plug-in loads, runs with its known regular-spiking behaviour, and a plug-in
// built for another API version is rejected. A circuit's `plugins:` load relative to the file naming them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "kernels/circuit/plugin_loader.h"
#include "runtime/plugin_api.h"
#include "runtime/simulator.h"

namespace ganglion {
namespace {

const std::string kPluginDir = std::string(GANGLION_BINARY_DIR) + "/examples/izhikevich_plugin/";

// Izhikevich 2003, RS neuron, I = 10, dt = 1 ms with two half steps for v: the spike ticks, computed
// independently of the plug-in.
std::vector<Tick> reference_spike_ticks(int ticks) {
  double v = -65.0, u = 0.2 * -65.0;
  std::vector<Tick> out;
  for (int t = 0; t < ticks; ++t) {
    for (int half = 0; half < 2; ++half) v += 0.5 * (0.04 * v * v + 5.0 * v + 140.0 - u + 10.0);
    u += 0.02 * (0.2 * v - u);
    if (v >= 30.0) {
      out.push_back(t);
      v = -65.0;
      u += 8.0;
    }
  }
  return out;
}

TEST(Plugin, IzhikevichPluginLoadsAndSpikesAtTheExpectedTicks) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const auto info = circuit::load_plugin(kPluginDir + "libizhikevich_plugin.so", registry);
  EXPECT_EQ(info.name, "izhikevich");
  ASSERT_NE(registry.find_model("izhikevich"), nullptr);
  EXPECT_NE(registry.find_model("izhikevich")->origin.find("izhikevich"), std::string::npos);

  const std::string text = R"(format: ganglion-circuit/1
groups:
  - {name: rs, model: izhikevich, size: 1, params: {a: 0.02, b: 0.2, c: -65, d: 8}}
inputs:
  - {name: drive, generator: constant, target: rs, value: 10}
recorders:
  - {kind: spikes, group: rs}
)";
  circuit::Circuit c = circuit::parse_circuit(text, "rs.yaml", registry);
  runtime::Simulator sim(*c.network);
  circuit::CircuitSession session(c, sim);
  sim.run(300);
  auto& monitor = sim.add_spike_monitor(0);  // a fresh monitor sees nothing of the past
  EXPECT_TRUE(monitor.spikes().empty());
  std::vector<Tick> got;
  runtime::Registry unused;
  (void)unused;
  // Re-run from scratch with a monitor to collect ticks.
  circuit::Circuit c2 = circuit::parse_circuit(text, "rs.yaml", registry);
  runtime::Simulator sim2(*c2.network);
  circuit::CircuitSession session2(c2, sim2);
  auto& m2 = sim2.add_spike_monitor(0);
  sim2.run(300);
  for (const auto& s : m2.spikes()) got.push_back(s.tick);
  const auto expected = reference_spike_ticks(300);
  ASSERT_GE(expected.size(), 5u) << "regular spiking under I = 10";
  EXPECT_EQ(got, expected);
  // Regular spiking adapts: later intervals are longer than the first.
  EXPECT_GT(expected.back() - expected[expected.size() - 2], expected[1] - expected[0]);
}

TEST(Plugin, RejectsPluginBuiltForAnotherApiVersion) {
  runtime::Registry registry;
  const std::string path = kPluginDir + "libizhikevich_plugin_wrong_version.so";
  try {
    circuit::load_plugin(path, registry);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "plug-in '" + path + "'");
    EXPECT_EQ(e.field(), "api_version");
    const std::string expected = "built for plug-in API version 999; this ganglion expects version " +
                                 std::to_string(runtime::kPluginApiVersion);
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(registry.find_model("izhikevich"), nullptr) << "a rejected plug-in registers nothing";
}

TEST(Plugin, RejectsMissingLibraryAndNonPlugin) {
  runtime::Registry registry;
  EXPECT_THROW(circuit::load_plugin("/nonexistent/libnothing.so", registry), ConfigError);
  try {
    circuit::load_plugin("libc.so.6", registry);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be loaded"), std::string::npos) << e.what();
  }
}

// A plug-in file that is not whole is refused before dlopen maps it (a truncated one was a SIGBUS).
TEST(Plugin, TruncatedOrNonElfPluginIsRefusedBeforeItIsMapped) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ganglion_plugin_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string image;
  {
    std::ifstream in(kPluginDir + "libizhikevich_plugin.so", std::ios::binary);
    image.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(image.size(), 8192u);
  const auto error_of = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    runtime::Registry registry;
    try {
      circuit::load_plugin(dir / name, registry);
    } catch (const ConfigError& e) {
      EXPECT_EQ(registry.find_model("izhikevich"), nullptr);
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string where = "plug-in '" + (dir / "").string();
  EXPECT_EQ(error_of("half.so", image.substr(0, 8192)),
            where + "half.so': field 'path': is truncated: 8192 bytes, its ELF headers need " +
                std::to_string(image.size()));
  EXPECT_EQ(error_of("text.so", "not a library\n"),
            where + "text.so': field 'path': is not an ELF file (14 bytes, no ELF header)");
  EXPECT_EQ(error_of("empty.so", ""), where + "empty.so': field 'path': is not an ELF file (0 bytes, no ELF header)");
  std::string foreign = image;
  foreign[18] = static_cast<char>(0xB7);  // e_machine = EM_AARCH64 (or x86-64's 62 on an aarch64 host)
  foreign[19] = 0;
  if (image[18] == static_cast<char>(0xB7)) foreign[18] = 62;
  EXPECT_NE(error_of("foreign.so", foreign).find("is an ELF file for another machine"), std::string::npos);
  EXPECT_EQ(error_of("whole.so", image), "(loaded)");
  std::filesystem::remove_all(dir);
}

// A folder with a circuit that names the Izhikevich plug-in by a path relative to itself, and an
// included file in a subfolder that names the same library relative to itself.
class CircuitPlugins : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ganglion_plugins_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "lib");
    std::filesystem::create_directories(dir_ / "parts");
    std::filesystem::copy_file(kPluginDir + "libizhikevich_plugin.so", dir_ / "lib" / "libizhikevich_plugin.so");
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

constexpr const char* kIzhikevichGroup = R"(format: ganglion-circuit/1
groups:
  - {name: rs, model: izhikevich, size: 1}
)";

TEST_F(CircuitPlugins, LoadsThePluginsACircuitNamesRelativeToItsFile) {
  const auto file = write("c.yaml", std::string(kIzhikevichGroup) + "plugins: [lib/libizhikevich_plugin.so]\n");
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  const circuit::Circuit c = circuit::load_circuit(file, registry);
  ASSERT_EQ(c.plugins.size(), 1u);
  EXPECT_EQ(c.plugins[0], dir_ / "lib" / "libizhikevich_plugin.so");
  ASSERT_NE(registry.find_model("izhikevich"), nullptr);
  EXPECT_TRUE(registry.has_plugin_file(circuit::plugin_file_key(dir_ / "lib" / "libizhikevich_plugin.so")));
  EXPECT_EQ(c.network->group(0).model(), "izhikevich");
}

TEST_F(CircuitPlugins, ResolvesAnIncludedFilesPluginsAgainstThatFile) {
  write("parts/model.yaml", "format: ganglion-circuit/1\nplugins: [../lib/libizhikevich_plugin.so]\n");
  const auto file = write("c.yaml", std::string(kIzhikevichGroup) + "include: parts/model.yaml\n");
  runtime::Registry registry;
  const circuit::Circuit c = circuit::load_circuit(file, registry);
  ASSERT_EQ(c.plugins.size(), 1u);
  EXPECT_EQ(std::filesystem::weakly_canonical(c.plugins[0]),
            std::filesystem::weakly_canonical(dir_ / "lib" / "libizhikevich_plugin.so"));
}

TEST_F(CircuitPlugins, DoesNotLoadAPluginTwiceWhenItIsAlreadyLoadedFromTheSameFile) {
  const auto file = write("c.yaml", std::string(kIzhikevichGroup) + "plugins: [lib/libizhikevich_plugin.so]\n");
  runtime::Registry registry;
  // As --plugin would, by another spelling of the same path.
  circuit::load_plugin(dir_ / "parts" / ".." / "lib" / "libizhikevich_plugin.so", registry);
  EXPECT_NO_THROW(circuit::load_circuit(file, registry));
  EXPECT_NO_THROW(circuit::load_circuit(file, registry));
}

// The ConfigError that loading `file` throws.
template <class Registry>
ConfigError load_error(const std::filesystem::path& file, Registry& registry) {
  try {
    circuit::load_circuit(file, registry);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", "", "");
}

TEST_F(CircuitPlugins, ConstRegistryRejectsANamedPluginThatIsNotLoaded) {
  const auto file = write("c.yaml", std::string(kIzhikevichGroup) + "plugins: [lib/libizhikevich_plugin.so]\n");
  const runtime::Registry registry;
  const ConfigError e = load_error(file, registry);
  EXPECT_EQ(e.where(), file.string() + ":4:11");
  EXPECT_EQ(e.field(), "plugins[0]");
  EXPECT_NE(std::string(e.what()).find("is not loaded"), std::string::npos) << e.what();
}

TEST_F(CircuitPlugins, ReportsAPluginThatCannotBeLoadedAtItsEntry) {
  const auto file = write("c.yaml", std::string(kIzhikevichGroup) + "plugins:\n  - lib/libmissing.so\n");
  runtime::Registry registry;
  const ConfigError e = load_error(file, registry);
  EXPECT_EQ(e.where(), file.string() + ":5:5");
  EXPECT_EQ(e.field(), "plugins[0]");
  EXPECT_NE(std::string(e.what()).find("cannot be loaded"), std::string::npos) << e.what();
}

TEST(Registry, RejectsRegisteringANameTwice) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  try {
    kernels::register_builtin_kernels(registry);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is already registered by builtin"), std::string::npos) << e.what();
  }
}

TEST(Registry, ListsTheBuiltins) {
  runtime::Registry registry;
  kernels::register_builtin_kernels(registry);
  EXPECT_EQ(registry.model_names(), (std::vector<std::string>{"cuba_lif", "loihi_lif", "nir_neuron", "paper_lif"}));
  EXPECT_EQ(registry.generator_names(), (std::vector<std::string>{"periodic_source", "poisson_source", "relay_source"}));
  EXPECT_EQ(registry.rule_names(),
            (std::vector<std::string>{"improved", "literal", "pair_stdp", "paper", "reward_stdp"}));
}

}  // namespace
}  // namespace ganglion
