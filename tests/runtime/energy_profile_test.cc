#include "runtime/energy_profile.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "runtime/types.h"

namespace ganglion::runtime {
namespace {

const std::filesystem::path kShippedDirectory = std::filesystem::path(GANGLION_SOURCE_DIR) / "runtime" / "profiles";
const std::filesystem::path kBadDirectory = std::filesystem::path(GANGLION_TEST_DATA_DIR) / "profiles";

// The message of the ConfigError that loading `file` throws, or "" when it loads.
std::string load_error(const std::filesystem::path& file) {
  try {
    load_energy_profile(file);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

std::string bad(const std::string& name) { return (kBadDirectory / name).string(); }

EnergyProfile shipped(const std::string& name) {
  const std::array<std::filesystem::path, 1> search_path = {kShippedDirectory};
  return find_energy_profile(name, search_path);
}

std::optional<double> joules(const EnergyProfile& profile, CountKind kind) {
  const EnergyPrice* price = profile.price(kind);
  return price ? std::optional<double>(price->joules) : std::nullopt;
}

TEST(EnergyProfileTest, CountNamesFollowCountsFieldOrder) {
  const std::vector<std::string_view> expected = {
      "spikes",           "synaptic_operations", "neuron_updates_active", "neuron_updates_inactive", "learning_updates",
      "routed_messages", "hops_east_west",      "hops_north_south",      "ticks"};
  const auto names = count_names();
  EXPECT_EQ(std::vector<std::string_view>(names.begin(), names.end()), expected);

  Counts counts;
  counts.spikes = 1;
  counts.synaptic_operations = 2;
  counts.neuron_updates_active = 3;
  counts.neuron_updates_inactive = 4;
  counts.learning_updates = 5;
  counts.routed_messages = 6;
  counts.hops_east_west = 7;
  counts.hops_north_south = 8;
  counts.ticks = 9;
  ASSERT_EQ(count_kinds().size(), kCountKindCount);
  for (std::size_t i = 0; i < kCountKindCount; ++i) {
    const CountKind kind = count_kinds()[i];
    EXPECT_EQ(static_cast<std::size_t>(kind), i);
    EXPECT_EQ(count_value(counts, kind), i + 1) << count_name(kind);
    EXPECT_EQ(count_kind_from_name(count_name(kind)), kind);
  }
  EXPECT_EQ(count_kind_from_name("sops"), std::nullopt);
}

TEST(EnergyProfileTest, ShippedProfilesAreTheFiveDesignProfiles) {
  const std::array<std::filesystem::path, 1> search_path = {kShippedDirectory};
  const std::vector<std::string> expected = {"loihi", "paper", "spinnaker", "spinnaker2", "truenorth"};
  EXPECT_EQ(energy_profile_names(search_path), expected);
  EXPECT_EQ(shipped_energy_profile_names(), expected);
}

TEST(EnergyProfileTest, EveryShippedProfileLoadsAsASourcedEstimate) {
  for (const auto& name : shipped_energy_profile_names()) {
    SCOPED_TRACE(name);
    const EnergyProfile profile = find_energy_profile(name);
    EXPECT_EQ(profile.name, name);
    EXPECT_EQ(profile.file.stem().string(), name);
    EXPECT_TRUE(profile.estimate);
    EXPECT_FALSE(profile.description.empty());
    int priced = 0;
    for (const auto kind : count_kinds()) {
      if (const EnergyPrice* price = profile.price(kind)) {
        ++priced;
        EXPECT_FALSE(price->source.empty()) << count_name(kind);
      }
    }
    EXPECT_GT(priced, 0);
  }
}

TEST(EnergyProfileTest, LoihiPricesMatchDaviesTable2) {
  const EnergyProfile loihi = shipped("loihi");
  EXPECT_EQ(joules(loihi, CountKind::kSpikes), 1.7e-12);
  EXPECT_EQ(joules(loihi, CountKind::kSynapticOperations), 23.6e-12);
  EXPECT_EQ(joules(loihi, CountKind::kNeuronUpdatesActive), 81e-12);
  EXPECT_EQ(joules(loihi, CountKind::kNeuronUpdatesInactive), 52e-12);
  EXPECT_EQ(joules(loihi, CountKind::kLearningUpdates), 120e-12);
  EXPECT_EQ(joules(loihi, CountKind::kRoutedMessages), std::nullopt);
  EXPECT_EQ(joules(loihi, CountKind::kHopsEastWest), 3.0e-12);
  EXPECT_EQ(joules(loihi, CountKind::kHopsNorthSouth), 4.0e-12);
  EXPECT_EQ(joules(loihi, CountKind::kTicks), std::nullopt);
  EXPECT_NE(loihi.price(CountKind::kSynapticOperations)->source.find("Davies"), std::string::npos);
}

TEST(EnergyProfileTest, TrueNorthPricesSynapticEventsAndHopsOnly) {
  const EnergyProfile truenorth = shipped("truenorth");
  for (const auto kind : count_kinds()) {
    SCOPED_TRACE(count_name(kind));
    switch (kind) {
      case CountKind::kSynapticOperations: EXPECT_EQ(joules(truenorth, kind), 26e-12); break;
      case CountKind::kHopsEastWest:
      case CountKind::kHopsNorthSouth: EXPECT_EQ(joules(truenorth, kind), 2.3e-12); break;
      default: EXPECT_EQ(joules(truenorth, kind), std::nullopt);
    }
  }
  EXPECT_NE(truenorth.price(CountKind::kSynapticOperations)->note.find("total-energy"), std::string::npos);
}

TEST(EnergyProfileTest, SpinnakerProfilesPriceSynapticOperationsAndEveryNeuronUpdate) {
  struct Expected {
    std::string name;
    double synaptic_operation;
    double neuron_update;
  };
  for (const auto& expected : {Expected{"spinnaker", 13.3e-9, 26e-9}, Expected{"spinnaker2", 450e-12, 2.19e-9}}) {
    const EnergyProfile profile = shipped(expected.name);
    for (const auto kind : count_kinds()) {
      SCOPED_TRACE(expected.name + " " + std::string(count_name(kind)));
      switch (kind) {
        case CountKind::kSynapticOperations: EXPECT_EQ(joules(profile, kind), expected.synaptic_operation); break;
        case CountKind::kNeuronUpdatesActive:
        case CountKind::kNeuronUpdatesInactive: EXPECT_EQ(joules(profile, kind), expected.neuron_update); break;
        default: EXPECT_EQ(joules(profile, kind), std::nullopt);
      }
    }
  }
}

TEST(EnergyProfileTest, PaperProfilePricesSpikesOnlyAtOnePointSevenNanojoules) {
  const EnergyProfile paper = shipped("paper");
  for (const auto kind : count_kinds()) {
    SCOPED_TRACE(count_name(kind));
    EXPECT_EQ(joules(paper, kind), kind == CountKind::kSpikes ? std::optional<double>(1.7e-9) : std::nullopt);
  }
  EXPECT_NE(paper.price(CountKind::kSpikes)->note.find("unit slip"), std::string::npos);
}

TEST(EnergyProfileTest, RejectsSyntaxErrorAtTheOffendingCharacter) {
  EXPECT_EQ(load_error(bad("syntax_error.json")),
            bad("syntax_error.json") +
                ":7:54: field 'prices.spikes': syntax error while parsing object key - unexpected '}'; expected "
                "string literal");
}

TEST(EnergyProfileTest, RejectsNumberOutsideDoubleRangeAtTheNumber) {
  EXPECT_EQ(load_error(bad("number_overflow_joules.json")),
            bad("number_overflow_joules.json") +
                ":7:27: field 'prices.spikes.joules': number overflow parsing '1e400'");
}

TEST(EnergyProfileTest, RejectsUnknownTopLevelKey) {
  EXPECT_EQ(load_error(bad("unknown_top_level_key.json")),
            bad("unknown_top_level_key.json") +
                ":6:3: field 'colour': unknown key 'colour'; expected one of: format_version, name, description, "
                "estimate, prices");
}

TEST(EnergyProfileTest, RejectsUnknownKeyInAPrice) {
  EXPECT_EQ(load_error(bad("unknown_price_key.json")),
            bad("unknown_price_key.json") +
                ":7:54: field 'prices.spikes.unit': unknown key 'unit'; expected one of: joules, source, note");
}

TEST(EnergyProfileTest, RejectsPriceWithoutJoulesAtThePriceObject) {
  EXPECT_EQ(load_error(bad("missing_joules.json")),
            bad("missing_joules.json") + ":8:28: field 'prices.synaptic_operations.joules': is required (a finite non-negative number)");
}

TEST(EnergyProfileTest, RejectsMissingRequiredTopLevelKey) {
  EXPECT_EQ(load_error(bad("missing_prices.json")),
            bad("missing_prices.json") + ":1:1: field 'prices': is required (an object of prices)");
}

TEST(EnergyProfileTest, RejectsNegativePrice) {
  EXPECT_EQ(load_error(bad("negative_joules.json")),
            bad("negative_joules.json") +
                ":7:40: field 'prices.synaptic_operations.joules': expected a finite non-negative number, found "
                "-2.36e-11");
}

TEST(EnergyProfileTest, RejectsNaNWrittenAsAString) {
  EXPECT_EQ(load_error(bad("nan_string_joules.json")),
            bad("nan_string_joules.json") +
                ":8:17: field 'prices.synaptic_operations.joules': expected a finite non-negative number, found "
                "string \"NaN\"");
}

TEST(EnergyProfileTest, RejectsPriceThatIsNotANumber) {
  EXPECT_EQ(load_error(bad("non_number_joules.json")),
            bad("non_number_joules.json") +
                ":7:45: field 'prices.spikes.joules': expected a finite non-negative number, found boolean true");
}

TEST(EnergyProfileTest, RejectsUnknownCountName) {
  EXPECT_EQ(load_error(bad("unknown_count_name.json")),
            bad("unknown_count_name.json") +
                ":8:5: field 'prices.sops': unknown count name; expected one of spikes, synaptic_operations, "
                "neuron_updates_active, neuron_updates_inactive, learning_updates, routed_messages, hops_east_west, "
                "hops_north_south, ticks");
}

TEST(EnergyProfileTest, RejectsOtherFormatVersionBeforeAnythingElse) {
  EXPECT_EQ(load_error(bad("wrong_format_version.json")),
            bad("wrong_format_version.json") +
                ":3:21: field 'format_version': unsupported version 2; this build reads version 1");
}

TEST(EnergyProfileTest, RejectsDuplicateKeyNamingBothPlaces) {
  EXPECT_EQ(load_error(bad("duplicate_key.json")),
            bad("duplicate_key.json") + ":8:5: field 'prices.spikes': duplicate key 'spikes' (first given at 7:5)");
}

TEST(EnergyProfileTest, RejectsDocumentThatIsNotAnObject) {
  EXPECT_EQ(load_error(bad("not_an_object.json")),
            bad("not_an_object.json") + ":1:1: field '(document)': expected an object, found array");
}

TEST(EnergyProfileTest, ColumnsCountCodePointsNotBytes) {
  // "Höppner, Größe" holds three two-byte characters before the unknown key at byte column 75.
  EXPECT_EQ(load_error(bad("utf8_columns.json")),
            bad("utf8_columns.json") +
                ":1:72: field 'colour': unknown key 'colour'; expected one of: format_version, name, description, "
                "estimate, prices");
}

TEST(EnergyProfileTest, MissingFileErrorNamesTheFileAndReason) {
  EXPECT_EQ(load_error(bad("does_not_exist.json")),
            bad("does_not_exist.json") + ": cannot read energy profile: No such file or directory");
}

TEST(EnergyProfileTest, FindLoadsAnythingThatLooksLikeAPath) {
  const EnergyProfile profile = find_energy_profile((kShippedDirectory / "paper.json").string());
  EXPECT_EQ(profile.name, "paper");
  EXPECT_EQ(profile.file, kShippedDirectory / "paper.json");
  try {
    find_energy_profile("no_such_profile.json");
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), "no_such_profile.json: cannot read energy profile: No such file or directory");
  }
}

TEST(EnergyProfileTest, FindTakesTheFirstDirectoryOnTheSearchPathThatHasTheName) {
  const std::array<std::filesystem::path, 2> shadowed = {kBadDirectory / "search", kShippedDirectory};
  EXPECT_EQ(find_energy_profile("loihi", shadowed).name, "loihi-shadow");
  EXPECT_EQ(find_energy_profile("paper", shadowed).name, "paper");
  const std::array<std::filesystem::path, 2> unshadowed = {kShippedDirectory, kBadDirectory / "search"};
  EXPECT_EQ(find_energy_profile("loihi", unshadowed).name, "loihi");
}

TEST(EnergyProfileTest, UnknownNameListsTheProfilesThatCanBeFound) {
  const std::array<std::filesystem::path, 2> search_path = {kShippedDirectory, "/nonexistent/ganglion/profiles"};
  try {
    find_energy_profile("lohi", search_path);
    ADD_FAILURE() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "energy profile 'lohi': field 'name': unknown profile; known profiles: loihi, paper, spinnaker, "
              "spinnaker2, truenorth (searched " +
                  kShippedDirectory.string() + ", /nonexistent/ganglion/profiles)");
  }
}

TEST(EnergyProfileTest, ProfileDirEnvironmentVariableComesFirstOnTheSearchPath) {
  const char* previous = std::getenv("GANGLION_PROFILE_DIR");
  const std::optional<std::string> saved = previous ? std::optional<std::string>(previous) : std::nullopt;
  ASSERT_EQ(setenv("GANGLION_PROFILE_DIR", (kBadDirectory / "search").c_str(), 1), 0);
  const auto search_path = energy_profile_search_path();
  const EnergyProfile shadow = find_energy_profile("loihi");
  if (saved) {
    setenv("GANGLION_PROFILE_DIR", saved->c_str(), 1);
  } else {
    unsetenv("GANGLION_PROFILE_DIR");
  }
  ASSERT_EQ(search_path.size(), 2u);
  EXPECT_EQ(search_path[0], kBadDirectory / "search");
  EXPECT_EQ(search_path[1], (std::filesystem::path(GANGLION_BINARY_DIR) / "share" / "ganglion" / "profiles").lexically_normal());
  EXPECT_EQ(shadow.name, "loihi-shadow");
  EXPECT_FALSE(shadow.estimate);
}

}  // namespace
}  // namespace ganglion::runtime
