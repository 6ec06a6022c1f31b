#include "kernels/circuit/document.h"

#include <set>
#include <system_error>

#include "runtime/bounded_file.h"
#include "runtime/config_tree.h"

namespace ganglion::circuit {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const SourceLocation& at, const std::string& field, const std::string& what) {
  runtime::config_fail(at, field, what);
}

Node parse_text(const std::string& text, const std::string& name, const DocumentLimits& limits, std::uint64_t& nodes) {
  Node root = runtime::parse_yaml(text, name, runtime::ConfigLimits{limits.max_nodes, limits.max_nesting}, &nodes);
  if (root.kind != Node::Kind::kMap) {
    fail(root.location.line == 0 ? SourceLocation{name, 1, 1} : root.location, "",
         std::string("expected a map with 'format: ") + kFormat + "' at the top, found " + Node::kind_name(root.kind));
  }
  return root;
}

std::string read_bounded(const fs::path& path, const DocumentLimits& limits, const SourceLocation& from,
                         const std::string& field) {
  try {
    return runtime::read_bounded_file(path, runtime::FileBound{"circuit file", limits.max_file_bytes});
  } catch (const ConfigError& e) {
    fail(from, field, e.what());
  }
}

const std::set<std::string, std::less<>> kListSections = {"groups", "inputs", "connections", "modulators", "recorders", "plugins"};
const std::set<std::string, std::less<>> kMapSections = {"params", "network", "cores"};

// Merges `from` (an included file's root, already merged with its own includes) into `into`, where
// `into` holds what came before; the including file is merged last, so its map keys win.
void merge(Node& into, const Node& from, const std::string& path) {
  for (std::size_t i = 0; i < from.entries.size(); ++i) {
    const auto& [key, value] = from.entries[i];
    if (key == "include" || key == "format") continue;
    Node* existing = nullptr;
    for (auto& [k, v] : into.entries) {
      if (k == key) existing = &v;
    }
    if (existing == nullptr) {
      into.entries.push_back({key, value});
      into.key_locations.push_back(from.key_locations[i]);
      continue;
    }
    const std::string child = path.empty() ? key : path + "." + key;
    const bool list_section = kListSections.count(key) != 0 || (path == "bindings") || (path == "energy" && key == "profiles");
    const bool map_section = kMapSections.count(key) != 0 || key == "bindings" || key == "energy" ||
                             (path == "network" && key == "limits");
    if (list_section && existing->kind == Node::Kind::kSequence && value.kind == Node::Kind::kSequence) {
      existing->items.insert(existing->items.end(), value.items.begin(), value.items.end());
    } else if (map_section && existing->kind == Node::Kind::kMap && value.kind == Node::Kind::kMap) {
      merge(*existing, value, child);
    } else if (list_section || map_section) {
      fail(value.location, child, std::string("expected ") + Node::kind_name(existing->kind) + " (as in " +
                                      existing->location.to_string() + "), found " + Node::kind_name(value.kind));
    } else {
      *existing = value;  // scalars (name, description): the later file wins
    }
  }
}

struct Loader {
  const DocumentOptions& options;
  std::uint64_t nodes = 0;
  std::vector<fs::path> chain;
  std::vector<fs::path> files;

  Node load(const std::string& text, const std::string& name, const fs::path& base_dir) {
    Node root = parse_text(text, name, options.limits, nodes);
    const Node* format = root.find("format");
    if (format == nullptr) {
      fail(root.location, "format", std::string("is required: expected 'format: ") + kFormat + "'");
    }
    if (format->kind != Node::Kind::kScalar || format->scalar != kFormat) {
      fail(format->location, "format",
           std::string("expected '") + kFormat + "', found '" + (format->kind == Node::Kind::kScalar ? format->scalar : "") + "'");
    }
    Node merged;
    merged.kind = Node::Kind::kMap;
    merged.location = root.location;
    if (const Node* include = root.find("include")) {
      std::vector<const Node*> names;
      if (include->kind == Node::Kind::kScalar) {
        names.push_back(include);
      } else if (include->kind == Node::Kind::kSequence) {
        for (const auto& item : include->items) names.push_back(&item);
      } else {
        fail(include->location, "include", "expected a file name or a list of file names");
      }
      for (std::size_t i = 0; i < names.size(); ++i) {
        const Node& item = *names[i];
        std::string field = "include";
        if (include->kind == Node::Kind::kSequence) {  // appended piece by piece: GCC 12 -O3 warns falsely
          field += '[';                                  // (-Wrestrict) on a chain of + here
          field += std::to_string(i);
          field += ']';
        }
        if (item.kind != Node::Kind::kScalar || item.scalar.empty()) fail(item.location, field, "expected a file name");
        const fs::path target = (base_dir / item.scalar).lexically_normal();
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(target, ec);
        const fs::path key = ec ? target : canonical;
        for (const auto& open : chain) {
          if (open == key) {
            std::string cycle;
            for (const auto& c : chain) cycle += c.string() + " -> ";
            fail(item.location, field, "cyclic include: " + cycle + key.string());
          }
        }
        if (chain.size() >= options.limits.max_include_depth) {
          fail(item.location, field, "includes nest deeper than " + std::to_string(options.limits.max_include_depth));
        }
        const std::string child_text = read_bounded(target, options.limits, item.location, field);
        chain.push_back(key);
        files.push_back(target);
        Node child = load(child_text, target.string(), target.parent_path());
        chain.pop_back();
        merge(merged, child, "");
      }
    }
    merge(merged, root, "");
    return merged;
  }
};

// Replaces ${name} in every scalar of the tree.
void substitute(Node& node, const std::map<std::string, std::string>& params, const std::string& path) {
  switch (node.kind) {
    case Node::Kind::kScalar: {
      std::string& s = node.scalar;
      if (s.find("${") == std::string::npos) return;
      std::string out;
      for (std::size_t i = 0; i < s.size();) {
        if (s.compare(i, 2, "${") != 0) {
          out += s[i++];
          continue;
        }
        const std::size_t close = s.find('}', i + 2);
        if (close == std::string::npos) fail(node.location, path, "unterminated '${' in '" + s + "'");
        const std::string name = s.substr(i + 2, close - i - 2);
        const auto it = params.find(name);
        if (it == params.end()) {
          std::string known;
          for (const auto& [k, v] : params) known += (known.empty() ? "" : ", ") + k;
          fail(node.location, path, "no parameter named '" + name + "'" +
                                        (known.empty() ? " (there is no params block)" : "; params are: " + known));
        }
        out += it->second;
        i = close + 1;
      }
      s = std::move(out);
      return;
    }
    case Node::Kind::kSequence:
      for (std::size_t i = 0; i < node.items.size(); ++i) {
        substitute(node.items[i], params, path + "[" + std::to_string(i) + "]");
      }
      return;
    case Node::Kind::kMap:
      for (auto& [key, value] : node.entries) {
        if (path.empty() && key == "params") continue;
        substitute(value, params, path.empty() ? key : path + "." + key);
      }
      return;
    case Node::Kind::kNull:
      return;
  }
}

Document finish(Node root, std::vector<fs::path> files, const DocumentOptions& options) {
  Document doc;
  doc.files = std::move(files);
  if (const Node* params = root.find("params")) {
    if (params->kind != Node::Kind::kMap) fail(params->location, "params", "expected a map of name: value");
    for (const auto& [name, value] : params->entries) {
      if (value.kind != Node::Kind::kScalar) fail(value.location, "params." + name, "expected a scalar value");
      if (value.scalar.find("${") != std::string::npos) {
        fail(value.location, "params." + name, "parameter values cannot refer to other parameters");
      }
      doc.params[name] = value.scalar;
    }
  }
  for (const auto& [name, value] : options.overrides) {
    if (doc.params.count(name) == 0) {
      const std::string file = doc.files.empty() ? std::string() : doc.files.front().string() + ": ";
      throw ConfigError(file + "--set " + name + "=" + value, "params." + name,
                        "the circuit declares no parameter named '" + name + "'");
    }
    doc.params[name] = value;
  }
  // Keep the params block in the resolved tree in step with the overrides.
  for (auto& [key, value] : root.entries) {
    if (key != "params") continue;
    for (auto& [name, v] : value.entries) v.scalar = doc.params[name];
  }
  substitute(root, doc.params, "");
  doc.root = std::move(root);
  return doc;
}

}  // namespace

Document load_document(const fs::path& path, const DocumentOptions& options) {
  Loader loader{options, 0, {}, {}};
  const std::string text = read_bounded(path, options.limits, SourceLocation{path.string(), 0, 0}, "");
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  loader.chain.push_back(ec ? path : canonical);
  loader.files.push_back(path);
  Node root = loader.load(text, path.string(), path.parent_path());
  return finish(std::move(root), std::move(loader.files), options);
}

Document parse_document(const std::string& text, const std::string& name, const DocumentOptions& options) {
  if (text.size() > options.limits.max_file_bytes) {
    fail(SourceLocation{name, 0, 0}, "", "circuit text is over the limit of " + std::to_string(options.limits.max_file_bytes) + " bytes");
  }
  Loader loader{options, 0, {fs::path(name)}, {}};
  Node root = loader.load(text, name, fs::path("."));
  return finish(std::move(root), std::move(loader.files), options);
}

}  // namespace ganglion::circuit
