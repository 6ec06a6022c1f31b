#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kernels/cuba_lif.h"
#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "runtime/network.h"

namespace ganglion {
namespace {

using runtime::Connectivity;
using runtime::NetworkBuilder;
using runtime::NetworkConfig;
using runtime::WeightInit;

// Runs `f`, expects a ConfigError, and returns its message.
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return {};
}

TEST(ConfigErrors, CoreOverCapacityNamesCoreGroupAndField) {
  NetworkConfig config;
  config.limits.compartments = 1024;
  NetworkBuilder b(config);
  const auto big = b.add_group<kernels::PaperLif>("big", 2000, {});
  b.place(big, 0);
  EXPECT_EQ(config_error([&] { std::move(b).build(); }),
            "core 0: field 'compartments': group 'big' needs 2000 compartments, but core 0 has 1024 of 1024 left");
}

TEST(ConfigErrors, FanInOverLimitNamesCore) {
  NetworkConfig config;
  config.limits = {1024, 100, 0};
  NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", 150, {});
  b.add_group<kernels::PaperLif>("lif", 10, {});
  b.connect("drive->lif", "drive", "lif", Connectivity::all_to_all(), WeightInit::constant(0.1f));
  EXPECT_EQ(config_error([&] { std::move(b).build(); }),
            "core 0: field 'fan_in': 150 incoming axons exceed the limit of 100");
}

TEST(ConfigErrors, DelayOfZeroIsRejected) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(config_error([&] { b.connect("a->a", "a", "a", Connectivity::all_to_all(), WeightInit::constant(1), 0); }),
            "projection 'a->a': field 'delay': 0 is out of range [1, 16]");
}

TEST(ConfigErrors, DelayAboveMaxIsRejected) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(config_error([&] { b.connect("a->a", "a", "a", Connectivity::all_to_all(), WeightInit::constant(1), 17); }),
            "projection 'a->a': field 'delay': 17 is out of range [1, 16]");
}

TEST(ConfigErrors, ListSynapseDelayNamesTheSynapse) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  auto list = Connectivity::explicit_list({{0, 1, 0.5f, 1}, {1, 0, 0.5f, 40}});
  EXPECT_EQ(config_error([&] { b.connect("a->a", "a", "a", list); }),
            "projection 'a->a': field 'synapses[1].delay': 40 is out of range [1, 16]");
}

TEST(ConfigErrors, NanTimeConstantNamesGroupAndField) {
  NetworkBuilder b;
  kernels::CubaLif::Params p;
  p.tau_m_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(config_error([&] { b.add_group<kernels::CubaLif>("exc", 10, p); }),
            "group 'exc': field 'tau_m_ms': must be finite and positive, got nan");
}

TEST(ConfigErrors, NegativeTimeConstantNamesGroupAndField) {
  NetworkBuilder b;
  kernels::CubaLif::Params p;
  p.tau_e_ms = -5.0;
  EXPECT_EQ(config_error([&] { b.add_group<kernels::CubaLif>("exc", 10, p); }),
            "group 'exc': field 'tau_e_ms': must be finite and positive, got -5.000000");
}

TEST(ConfigErrors, ConnectionToMissingGroupNamesProjectionAndEnd) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(config_error([&] { b.connect("a->ghost", "a", "ghost", Connectivity::all_to_all()); }),
            "projection 'a->ghost': field 'post': no group named 'ghost'");
  EXPECT_EQ(config_error([&] { b.connect("ghost->a", "ghost", "a", Connectivity::all_to_all()); }),
            "projection 'ghost->a': field 'pre': no group named 'ghost'");
}

TEST(ConfigErrors, ReceptorOutOfRangeNamesModel) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(
      config_error([&] { b.connect("a->a", "a", "a", Connectivity::all_to_all(), WeightInit::constant(1), 1, 1); }),
      "projection 'a->a': field 'receptor': 1 is out of range: model 'paper_lif' of group 'a' has 1 receptor(s)");
}

// A model with more receptors than a row message can name (it carries the receptor in 8 bits).
struct ManyReceptors {
  static constexpr const char* kName = "many_receptors";
  static constexpr std::size_t kReceptors = 300;
  struct Params {};
  using State = kernels::NoState;
  static void validate(const Params&, std::string_view) {}
  static runtime::UpdateResult update(const Params&, State&, std::uint32_t, const float*,
                                      const runtime::UpdateContext&) {
    return {false, false};
  }
};

TEST(ConfigErrors, ReceptorBeyondWhatARowMessageCarriesIsRejected) {
  NetworkBuilder b;
  b.add_group<ManyReceptors>("m", 1, {});
  EXPECT_EQ(
      config_error([&] { b.connect("m->m", "m", "m", Connectivity::all_to_all(), WeightInit::constant(1), 1, 256); }),
      "projection 'm->m': field 'receptor': 256 is out of range [0, 255]");
}

TEST(ConfigErrors, MoreCoresThanARowMessageCanAddressAreRejected) {
  NetworkConfig config;
  config.limits = {1, 0, 0};
  NetworkBuilder b(config);
  b.add_group<kernels::PaperLif>("a", 65537, {});
  EXPECT_EQ(config_error([&] { std::move(b).build(); }),
            "network: field 'cores': 65537 cores exceed the limit of 65536");
}

TEST(ConfigErrors, HugeGroupIsRejectedBeforeAllocating) {
  NetworkBuilder b;
  EXPECT_EQ(config_error([&] { b.add_group<kernels::PaperLif>("huge", 1'000'000'000'000ULL, {}); }),
            "group 'huge': field 'size': 1000000000000 neurons would take the network past 2^32 - 1 neurons");
}

TEST(ConfigErrors, DenseProjectionOverSynapseLimitIsRejected) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 100000, {});
  EXPECT_EQ(config_error([&] { b.connect("a->a", "a", "a", Connectivity::all_to_all()); }),
            "projection 'a->a': field 'connectivity': would create about 10000000000 synapses, more than the "
            "limit of 2147483648");
}

TEST(ConfigErrors, DuplicateGroupAndZeroSizeAreRejected) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(config_error([&] { b.add_group<kernels::PaperLif>("a", 2, {}); }),
            "group 'a': field 'name': a group with this name already exists");
  EXPECT_EQ(config_error([&] { b.add_group<kernels::PaperLif>("z", 0, {}); }),
            "group 'z': field 'size': must be at least 1");
}

TEST(ConfigErrors, PaperLifLeakMustExceedOne) {
  NetworkBuilder b;
  EXPECT_EQ(config_error([&] { b.add_group<kernels::PaperLif>("cpg", 6, {0.9, 1.0, 0.0, 1}); }),
            "group 'cpg': field 'alpha': leak divisor must be finite and > 1, got 0.900000");
}

TEST(ConfigErrors, ProbabilityOutOfRangeIsRejected) {
  NetworkBuilder b;
  b.add_group<kernels::PaperLif>("a", 2, {});
  EXPECT_EQ(config_error([&] { b.connect("a->a", "a", "a", Connectivity::fixed_probability(1.5)); }),
            "projection 'a->a': field 'probability': must be in [0, 1], got 1.500000");
}

}  // namespace
}  // namespace ganglion
