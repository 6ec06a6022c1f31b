// ganglion/runtime/config_tree.h — a configuration file as a located tree, and a typed reader on top.
//
// Contract
//   parse_yaml(text, file, limits, nodes) reads YAML (yaml-cpp), parse_json(text, file, limits, nodes) reads
//   JSON (nlohmann's SAX parser), each into a ConfigNode tree: every node knows its FILE:LINE:COL (1-based),
//   map entries keep their order in the file and the location of their key. A repeated key is an error at
//   the second key: "duplicate key 'seed' (first given at 2:11)". JSON strings are quoted scalars and
//   numbers, true and false plain ones (the text as written); JSON null is a kNull node.
//   Columns: YAML columns are yaml-cpp's; JSON columns count UTF-8 code points, and a leading byte-order
//   mark takes none.
//   Bounds, checked while the tree is built: at most limits.max_nodes nodes (`nodes`, when given, carries
//   the count over several files, and YAML aliases count once per use, so "billion laughs" stops early),
//   and no node deeper than limits.max_nesting below the root. read_yaml_file / read_json_file read the
//   file first with read_bounded_file (runtime/bounded_file.h), so the size bound and the refusal of
//   FIFOs, devices and directories apply.
//   Every error is ConfigError(where = "FILE:LINE:COL", field = the dotted path ("prices.spikes.joules",
//   "groups[2].size"; "(document)" for the whole file), what). A syntax error points at the offending
//   character and, for JSON, names the field being read.
//
//   ConfigMap reads one map node: typed getters for required and optional fields, with ranges, whose
//   errors point at the value; reject_unknown() then refuses the first key no getter asked for, at the
//   key, listing the keys that were asked for: "unknown key 'adresses'; expected one of: addresses,
//   frequency_hz". Scalars are parsed strictly by parse_number, parse_integer and parse_boolean.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/bounded_file.h"

namespace ganglion::runtime {

struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;    // 1-based; 0 when unknown
  std::uint32_t column = 0;  // 1-based
  std::string to_string() const;  // "file:line:col" (or "file" / "<unknown>")
};

struct ConfigNode {
  enum class Kind { kNull, kScalar, kSequence, kMap };
  struct Entry;  // a map entry: key (first) and value (second)
  Kind kind = Kind::kNull;
  std::string scalar;                          // kScalar: the text, after unescaping
  bool quoted = false;                         // kScalar: written as a string ('...' or "..."), not plain
  std::vector<ConfigNode> items;               // kSequence
  std::vector<Entry> entries;                  // kMap, in file order
  std::vector<SourceLocation> key_locations;   // kMap, one per entry
  SourceLocation location;

  const ConfigNode* find(std::string_view key) const;
  static const char* kind_name(Kind kind);  // "nothing", "a scalar", "a list", "a map"
};

struct ConfigNode::Entry {
  std::string first;
  ConfigNode second;
};

struct ConfigLimits {
  std::uint64_t max_nodes = 1'000'000;
  std::uint32_t max_nesting = 64;
};

ConfigNode parse_yaml(std::string_view text, const std::string& file, const ConfigLimits& limits = {},
                      std::uint64_t* nodes = nullptr);
ConfigNode parse_json(std::string_view text, const std::string& file, const ConfigLimits& limits = {},
                      std::uint64_t* nodes = nullptr);
ConfigNode read_yaml_file(const std::filesystem::path& path, const FileBound& bound, const ConfigLimits& limits = {});
ConfigNode read_json_file(const std::filesystem::path& path, const FileBound& bound, const ConfigLimits& limits = {});

// Throws ConfigError(at, field, what); an empty field is "(document)".
[[noreturn]] void config_fail(const SourceLocation& at, const std::string& field, const std::string& what);
// "path.key", or "key" at the top.
std::string config_field(const std::string& path, std::string_view key);

// Strict scalar parsing; nullopt when `text` is not one. Numbers are finite; integers may be written as
// exactly integral floats ("1e3", "4.0").
std::optional<double> parse_number(std::string_view text);
std::optional<std::int64_t> parse_integer(std::string_view text);
std::optional<bool> parse_boolean(std::string_view text);

// A node read as a finite number or an integer in [min, max]; errors at the node, naming `field`:
// "expected an integer in [0, 9], got '12'", "expected a finite number, found a list".
double scalar_number(const ConfigNode& node, const std::string& field);
std::int64_t scalar_integer(const ConfigNode& node, const std::string& field, std::int64_t min, std::int64_t max);

class ConfigMap {
 public:
  // `what` names the map in the error when the node is not one: "expected a connection (a map), found a list".
  ConfigMap(const ConfigNode& node, std::string path, std::string_view what);

  const std::string& path() const { return path_; }
  std::string field(std::string_view key) const { return config_field(path_, key); }
  const SourceLocation& location() const { return node_.location; }

  // The value of `key` (nullptr when absent); every call marks the key known, and a present key used.
  const ConfigNode* get(std::string_view key);
  // Present and not null.
  bool has_value(std::string_view key);
  // Required: "is required (<expected>)" at the map when absent.
  const ConfigNode& require(std::string_view key, const std::string& expected);
  // Required and a scalar: "expected <expected>, found a map" otherwise.
  const ConfigNode& scalar_node(std::string_view key, const std::string& expected);

  std::string text(std::string_view key);
  std::string text(std::string_view key, std::string fallback);
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max);
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  double number(std::string_view key);
  double number(std::string_view key, double fallback);
  bool boolean(std::string_view key, bool fallback);

  void reject_unknown() const;

 private:
  const ConfigNode& node_;
  std::string path_;
  std::vector<unsigned char> used_;  // per entry: a getter asked for it
  std::vector<std::string> known_;
};

}  // namespace ganglion::runtime
