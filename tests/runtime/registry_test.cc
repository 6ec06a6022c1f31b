// The registry and its parameter maps (runtime/registry.h): strict typed reads that name the file
// location and field path, unknown-key rejection, and registration conflicts.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "kernels/paper_lif.h"
#include "runtime/network.h"
#include "runtime/registry.h"

namespace ganglion {
namespace {

using runtime::ParamMap;
using runtime::ParamValue;
using runtime::Registry;
using runtime::SourceLocation;

// A parameter map as the circuit loader builds it for `groups[0].params`, with one value per line.
ParamMap params(std::initializer_list<std::pair<std::string, std::string>> values) {
  ParamMap map("groups[0].params", {"net.yaml", 4, 5});
  std::uint32_t line = 5;
  for (const auto& [name, text] : values) {
    ParamValue value;
    value.text = text;
    value.location = {"net.yaml", line, 13};
    value.path = "groups[0].params." + name;
    value.key_location = {"net.yaml", line, 7};
    map.set(name, std::move(value));
    ++line;
  }
  return map;
}

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SourceLocation, PrintsFileLineColumnOrWhatIsKnown) {
  EXPECT_EQ((SourceLocation{"a.yaml", 3, 9}).to_string(), "a.yaml:3:9");
  EXPECT_EQ((SourceLocation{"a.yaml", 0, 0}).to_string(), "a.yaml");
  EXPECT_EQ((SourceLocation{}).to_string(), "<unknown>");
}

TEST(ParseScalars, AcceptOnlyWholeFiniteValues) {
  EXPECT_EQ(runtime::parse_number("+2.5"), 2.5);
  EXPECT_EQ(runtime::parse_number("2.5x"), std::nullopt);
  EXPECT_EQ(runtime::parse_number("inf"), std::nullopt);
  EXPECT_EQ(runtime::parse_number(""), std::nullopt);
  EXPECT_EQ(runtime::parse_integer("-7"), -7);
  EXPECT_EQ(runtime::parse_integer("1e3"), 1000);
  EXPECT_EQ(runtime::parse_integer("4.0"), 4);
  EXPECT_EQ(runtime::parse_integer("1.5"), std::nullopt);
  EXPECT_EQ(runtime::parse_boolean("true"), true);
  EXPECT_EQ(runtime::parse_boolean("True"), std::nullopt);
}

TEST(ParamMap, TypedReadsUseTheFallbackOnlyWhenTheKeyIsAbsent) {
  const ParamMap map = params({{"alpha", "1.5"}, {"refractory", "2"}, {"learn", "false"}, {"name", "x"}});
  EXPECT_EQ(map.number("alpha", 9.0), 1.5);
  EXPECT_EQ(map.number("threshold", 9.0), 9.0);
  EXPECT_EQ(map.integer("refractory", 0, 0, 10), 2);
  EXPECT_EQ(map.boolean("learn", true), false);
  EXPECT_EQ(map.text("name", "y"), "x");
  EXPECT_EQ(map.text("other", "y"), "y");
}

TEST(ParamMap, BadValuesAreErrorsAtTheValuesLocation) {
  const ParamMap map = params({{"alpha", "fast"}, {"refractory", "12"}, {"learn", "yes"}});
  EXPECT_EQ(error_of([&] { map.number("alpha"); }),
            "net.yaml:5:13: field 'groups[0].params.alpha': expected a finite number, got 'fast'");
  EXPECT_EQ(error_of([&] { map.integer("refractory", 0, 10); }),
            "net.yaml:6:13: field 'groups[0].params.refractory': expected an integer in [0, 10], got 12");
  EXPECT_EQ(error_of([&] { map.boolean("learn", true); }),
            "net.yaml:7:13: field 'groups[0].params.learn': expected true or false, got 'yes'");
}

TEST(ParamMap, AMissingRequiredKeyIsAnErrorAtTheMap) {
  const ParamMap map = params({});
  EXPECT_EQ(error_of([&] { map.number("alpha"); }),
            "net.yaml:4:5: field 'groups[0].params.alpha': is required (a finite number)");
}

TEST(ParamMap, UnknownKeysAreRejectedAtTheKeyListingTheKeysThatWereRead) {
  const ParamMap map = params({{"alpha", "1.5"}, {"alpah", "2"}});
  map.number("alpha", 1.1);
  map.number("threshold", 1.0);
  EXPECT_EQ(error_of([&] { map.reject_unknown(); }),
            "net.yaml:6:7: field 'groups[0].params.alpah': unknown parameter 'alpah'; expected one of: alpha, "
            "threshold");
}

TEST(ParamMap, DuplicateKeyIsAnErrorAtTheSecondValue) {
  ParamMap map = params({{"alpha", "1.5"}});
  ParamValue again;
  again.text = "2";
  again.location = {"net.yaml", 9, 13};
  again.path = "groups[0].params.alpha";
  EXPECT_EQ(error_of([&] { map.set("alpha", again); }),
            "net.yaml:9:13: field 'groups[0].params.alpha': duplicate key 'alpha'");
}

TEST(ParamMap, ModulatorsResolveByNameThroughTheLoadersResolver) {
  ParamMap map = params({{"reward", "dopamine"}, {"other", "serotonin"}});
  EXPECT_EQ(error_of([&] { map.modulator("reward"); }),
            "net.yaml:5:13: field 'groups[0].params.reward': modulators cannot be named here");
  map.set_modulator_resolver([](std::string_view name) -> std::optional<runtime::ModulatorId> {
    if (name == "dopamine") return 3;
    return std::nullopt;
  });
  EXPECT_EQ(map.modulator("reward"), 3u);
  EXPECT_EQ(error_of([&] { map.modulator("other"); }),
            "net.yaml:6:13: field 'groups[0].params.other': no modulator named 'serotonin' (declare it under "
            "'modulators')");
}

kernels::PaperLif::Params parse_paper_lif(const ParamMap& p) {
  kernels::PaperLif::Params out;
  out.alpha = p.number("alpha", out.alpha);
  out.threshold = p.number("threshold", out.threshold);
  return out;
}

// A registry that knows paper_lif, parsed by parse_paper_lif.
Registry paper_lif_registry() {
  Registry registry;
  registry.add_model<kernels::PaperLif>(parse_paper_lif, "test LIF");
  return registry;
}

TEST(Registry, AddModelBuildsTheGroupWithTheParsedParameters) {
  const Registry registry = paper_lif_registry();
  const runtime::ModelEntry* entry = registry.find_model("paper_lif");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->origin, "builtin");
  EXPECT_EQ(entry->receptors, 1u);
  runtime::NetworkBuilder builder;
  const GroupId id = entry->add(builder, "cpg", 6, params({{"alpha", "1.25"}}));
  auto net = std::move(builder).build();
  EXPECT_EQ(net.group(id).size(), 6u);
  EXPECT_EQ(net.typed_group<kernels::PaperLif>(id).params().alpha, 1.25);
  EXPECT_EQ(registry.find_model("izhikevich"), nullptr);
  EXPECT_EQ(registry.model_names(), std::vector<std::string>{"paper_lif"});
}

TEST(Registry, AModelsOwnValidationErrorPointsAtTheParameterInTheFile) {
  const Registry registry = paper_lif_registry();
  runtime::NetworkBuilder builder;
  EXPECT_EQ(error_of([&] { registry.find_model("paper_lif")->add(builder, "cpg", 6, params({{"alpha", "0.5"}})); }),
            "net.yaml:5:13: field 'groups[0].params.alpha': leak divisor must be finite and > 1, got 0.500000");
}

TEST(Registry, AnUnknownParameterOfAModelIsRejectedBeforeTheGroupIsAdded) {
  const Registry registry = paper_lif_registry();
  runtime::NetworkBuilder builder;
  EXPECT_EQ(error_of([&] { registry.find_model("paper_lif")->add(builder, "cpg", 6, params({{"tau", "3"}})); }),
            "net.yaml:5:7: field 'groups[0].params.tau': unknown parameter 'tau'; expected one of: alpha, threshold");
  EXPECT_EQ(builder.find_group("cpg"), std::nullopt);
}

TEST(Registry, RegisteringANameTwiceNamesBothOrigins) {
  Registry registry = paper_lif_registry();
  EXPECT_EQ(error_of([&] {
              registry.add_model<kernels::PaperLif>(parse_paper_lif, "again", "/opt/plugins/libmine.so");
            }),
            "registry: field 'model': 'paper_lif' from /opt/plugins/libmine.so is already registered by builtin");
  // Models and generators are separate tables: the same name may be a generator.
  registry.add_model<kernels::PaperLif>(parse_paper_lif, "as a generator", "builtin", "", Registry::Kind::kGenerator);
  EXPECT_NE(registry.find_generator("paper_lif"), nullptr);
}

}  // namespace
}  // namespace ganglion
