// The located configuration tree (runtime/config_tree.h): YAML and JSON with FILE:LINE:COL on every node,
// repeated and unknown keys refused, the nesting and node-count bounds, and typed reads with ranges. The
// file bounds of read_yaml_file and read_json_file are tested with the bounded reader (bounded_file_test.cc).
#include "runtime/config_tree.h"

#include <gtest/gtest.h>

#include <string>

#include "runtime/types.h"

namespace ganglion::runtime {
namespace {

std::string error_of(const auto& action) {
  try {
    action();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string at(const ConfigNode& node) { return node.location.to_string(); }

TEST(ConfigTree, YamlNodesAndKeysKnowTheirLineAndColumnInFileOrder) {
  const ConfigNode root = parse_yaml("b: 1\na:\n  - x\n  - {y: 'two'}\n", "c.yaml");
  ASSERT_EQ(root.kind, ConfigNode::Kind::kMap);
  ASSERT_EQ(root.entries.size(), 2u);
  EXPECT_EQ(root.entries[0].first, "b");
  EXPECT_EQ(root.entries[1].first, "a");
  EXPECT_EQ(root.key_locations[1].to_string(), "c.yaml:2:1");
  EXPECT_EQ(at(root.entries[0].second), "c.yaml:1:4");
  const ConfigNode& list = root.entries[1].second;
  ASSERT_EQ(list.kind, ConfigNode::Kind::kSequence);
  EXPECT_EQ(at(list.items[0]), "c.yaml:3:5");
  EXPECT_EQ(at(list.items[1]), "c.yaml:4:5");
  const ConfigNode& two = list.items[1].entries[0].second;
  EXPECT_EQ(two.scalar, "two");
  EXPECT_TRUE(two.quoted);
  EXPECT_FALSE(root.entries[0].second.quoted);
}

TEST(ConfigTree, JsonNodesAndKeysKnowTheirLineAndColumn) {
  const ConfigNode root = parse_json("{\"n\": 12,\n \"s\": \"a\\\"b\",\n \"l\": [true, null, -1.5e3]}", "p.json");
  ASSERT_EQ(root.kind, ConfigNode::Kind::kMap);
  EXPECT_EQ(at(root), "p.json:1:1");
  EXPECT_EQ(root.key_locations[0].to_string(), "p.json:1:2");
  EXPECT_EQ(at(root.entries[0].second), "p.json:1:7");
  EXPECT_EQ(root.entries[0].second.scalar, "12");
  EXPECT_FALSE(root.entries[0].second.quoted);
  EXPECT_EQ(root.key_locations[1].to_string(), "p.json:2:2");
  EXPECT_EQ(at(root.entries[1].second), "p.json:2:7");
  EXPECT_EQ(root.entries[1].second.scalar, "a\"b");
  EXPECT_TRUE(root.entries[1].second.quoted);
  const ConfigNode& list = root.entries[2].second;
  EXPECT_EQ(at(list), "p.json:3:7");
  EXPECT_EQ(at(list.items[0]), "p.json:3:8");
  EXPECT_EQ(list.items[0].scalar, "true");
  EXPECT_EQ(at(list.items[1]), "p.json:3:14");
  EXPECT_EQ(list.items[1].kind, ConfigNode::Kind::kNull);
  EXPECT_EQ(at(list.items[2]), "p.json:3:20");
  EXPECT_EQ(list.items[2].scalar, "-1.5e3");
}

TEST(ConfigTree, JsonColumnsCountCodePointsAndSkipTheByteOrderMark) {
  const ConfigNode root = parse_json("\xEF\xBB\xBF{\"\xC3\xB6\xC3\xB6\": 1}", "u.json");
  EXPECT_EQ(at(root), "u.json:1:1");
  EXPECT_EQ(at(root.entries[0].second), "u.json:1:8");
}

TEST(ConfigTree, JsonSyntaxErrorNamesTheCharacterAndTheFieldBeingRead) {
  EXPECT_EQ(error_of([] { parse_json("{\"a\": {\"b\": 1,}}", "s.json"); }),
            "s.json:1:15: field 'a': syntax error while parsing object key - unexpected '}'; expected string literal");
  EXPECT_EQ(error_of([] { parse_json("{\"a\": [1, 2e999]}", "s.json"); }),
            "s.json:1:11: field 'a[1]': number overflow parsing '2e999'");
}

TEST(ConfigTree, YamlSyntaxErrorNamesTheCharacter) {
  EXPECT_EQ(error_of([] { parse_yaml("a: [1,\n", "s.yaml"); }).rfind("s.yaml:2:1: field '(document)': YAML syntax error: ", 0),
            0u);
}

TEST(ConfigTree, RepeatedKeyIsRefusedAtTheSecondNamingTheFirst) {
  EXPECT_EQ(error_of([] { parse_yaml("a:\n  x: 1\n  x: 2\n", "d.yaml"); }),
            "d.yaml:3:3: field 'a.x': duplicate key 'x' (first given at 2:3)");
  EXPECT_EQ(error_of([] { parse_json("{\"x\": 1, \"x\": 2}", "d.json"); }),
            "d.json:1:10: field 'x': duplicate key 'x' (first given at 1:2)");
}

TEST(ConfigTree, NestingDeeperThanTheLimitIsRefusedAtTheNode) {
  const ConfigLimits limits{1000, 2};
  EXPECT_EQ(error_of([&] { parse_json("[[[1]]]", "n.json", limits); }), "n.json:1:4: field '[0][0][0]': nested deeper than 2 levels");
  EXPECT_EQ(error_of([&] { parse_yaml("a: {b: {c: 1}}", "n.yaml", limits); }),
            "n.yaml:1:12: field 'a.b.c': nested deeper than 2 levels");
  EXPECT_EQ(parse_json("[[1]]", "n.json", limits).items[0].items[0].scalar, "1");
}

TEST(ConfigTree, NodeCountIncludesAliasExpansionAndCarriesAcrossFiles) {
  const ConfigLimits limits{6, 64};
  // 1 map + 1 list of 2 + the aliased list again (1 + 2): 7 nodes. An alias's nodes are where the anchor's are.
  EXPECT_EQ(error_of([&] { parse_yaml("a: &l [1, 2]\nb: *l\n", "a.yaml", limits); }),
            "a.yaml:1:11: field 'b[1]': the document has more than 6 YAML nodes (aliases count once per use)");
  std::uint64_t nodes = 0;
  parse_json("[1, 2]", "one.json", limits, &nodes);
  EXPECT_EQ(nodes, 3u);
  EXPECT_EQ(error_of([&] { parse_json("[1, 2, 3]", "two.json", limits, &nodes); }),
            "two.json:1:8: field '[2]': the document has more than 6 JSON nodes");
}

TEST(ConfigTree, ScalarReadsRefuseOtherKindsAndOutOfRangeAtTheNode) {
  const ConfigNode root = parse_yaml("l: [1, 2]\ni: 12\n", "r.yaml");
  EXPECT_EQ(error_of([&] { scalar_number(root.entries[0].second, "l"); }),
            "r.yaml:1:4: field 'l': expected a finite number, found a list");
  EXPECT_EQ(error_of([&] { scalar_integer(root.entries[1].second, "i", 0, 9); }),
            "r.yaml:2:4: field 'i': expected an integer in [0, 9], got '12'");
  EXPECT_EQ(scalar_integer(root.entries[0].second.items[1], "l[1]", 0, 9), 2);
}

TEST(ConfigMapTest, ReadsTypedFieldsAndDefaults) {
  const ConfigNode root = parse_yaml("n: 2.5\ni: 7\nb: true\ns: hello\nz: ~\n", "m.yaml");
  ConfigMap map(root, "top", "a test map");
  EXPECT_EQ(map.number("n"), 2.5);
  EXPECT_EQ(map.integer("i", 0, 10), 7);
  EXPECT_TRUE(map.boolean("b", false));
  EXPECT_EQ(map.text("s"), "hello");
  EXPECT_EQ(map.integer("z", 4, 0, 10), 4);
  EXPECT_EQ(map.number("absent", 1.5), 1.5);
  EXPECT_EQ(map.field("i"), "top.i");
  map.reject_unknown();
}

TEST(ConfigMapTest, OutOfRangeAndWrongTypeAreRefusedAtTheValue) {
  const ConfigNode root = parse_yaml("i: 11\nn: fast\nm: {}\n", "m.yaml");
  ConfigMap map(root, "", "a test map");
  EXPECT_EQ(error_of([&] { map.integer("i", 0, 10); }), "m.yaml:1:4: field 'i': expected an integer in [0, 10], got '11'");
  EXPECT_EQ(error_of([&] { map.number("n"); }), "m.yaml:2:4: field 'n': expected a finite number, got 'fast'");
  EXPECT_EQ(error_of([&] { map.text("m"); }), "m.yaml:3:4: field 'm': expected a string, found a map");
  EXPECT_EQ(error_of([&] { map.require("r", "a name"); }), "m.yaml:1:1: field 'r': is required (a name)");
}

TEST(ConfigMapTest, UnknownKeyIsRefusedAtTheKeyListingTheKnownOnes) {
  const ConfigNode root = parse_json("{\"size\": 1,\n \"colour\": 2}", "k.json");
  ConfigMap map(root, "", "a test map");
  map.integer("size", 0, 9);
  map.get("name");
  EXPECT_EQ(error_of([&] { map.reject_unknown(); }),
            "k.json:2:2: field 'colour': unknown key 'colour'; expected one of: size, name");
}

TEST(ConfigMapTest, NodeThatIsNotAMapIsRefusedNamingWhatWasExpected) {
  const ConfigNode root = parse_yaml("- 1\n", "l.yaml");
  EXPECT_EQ(error_of([&] { ConfigMap(root, "", "a test map"); }),
            "l.yaml:1:1: field '(document)': expected a test map (a map), found a list");
}

}  // namespace
}  // namespace ganglion::runtime
