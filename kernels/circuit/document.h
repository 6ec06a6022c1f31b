// ganglion/kernels/circuit/document.h — a circuit file as a located tree, with includes and ${} resolved.
//
// Contract
//   load_document(path, options) reads a YAML file into a located tree (runtime/config_tree.h), follows `include:` (paths relative to the including file), merges the included
//   files, and substitutes ${name} references from the merged `params:` block and the overrides.
//   Merging (included files first, in order, then the including file):
//     groups, inputs, connections, modulators, recorders, bindings.actuators, bindings.sensors,
//     energy.profiles          lists, concatenated
//     params, network, cores   maps, merged key by key; the including file wins
//     name, description        the including file wins
//   Overrides (--set name=value) win over every params block; an override naming no parameter is an error.
//   Bounds, all checked before the memory is used: file size (max_file_bytes, checked on the open file
//   before reading), include depth, total node count over all included files (aliases are expanded and counted, so "billion laughs"
//   stops early), nesting depth. A cyclic include is an error naming the chain a -> b -> a.
//   Errors are ConfigError(where = "FILE:LINE:COL", field = path, what).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "runtime/registry.h"

namespace ganglion::circuit {

using runtime::SourceLocation;

using Node = runtime::ConfigNode;  // a located tree (runtime/config_tree.h)

struct DocumentLimits {
  std::uint64_t max_file_bytes = 4u << 20;
  std::uint32_t max_include_depth = 16;
  std::uint64_t max_nodes = 1'000'000;
  std::uint32_t max_nesting = 64;
};

struct DocumentOptions {
  DocumentLimits limits{};
  std::vector<std::pair<std::string, std::string>> overrides;  // --set name=value, in order
};

struct Document {
  Node root;                                    // merged, substituted
  std::map<std::string, std::string> params;    // the final parameter values
  std::vector<std::filesystem::path> files;     // every file read, in order
};

Document load_document(const std::filesystem::path& path, const DocumentOptions& options = {});
// The same from text in memory (`name` stands in for the file name; includes resolve against the
// current directory). Used by the fuzzer and tests.
Document parse_document(const std::string& text, const std::string& name, const DocumentOptions& options = {});

inline constexpr const char* kFormat = "ganglion-circuit/1";

}  // namespace ganglion::circuit
