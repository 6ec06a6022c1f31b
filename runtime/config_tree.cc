#include "runtime/config_tree.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <nlohmann/json.hpp>
#include <unordered_map>
#include <utility>

#include "runtime/types.h"

namespace ganglion::runtime {

std::string SourceLocation::to_string() const {
  if (file.empty() && line == 0) return "<unknown>";
  if (line == 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

const ConfigNode* ConfigNode::find(std::string_view key) const {
  for (const auto& [k, v] : entries) {
    if (k == key) return &v;
  }
  return nullptr;
}

const char* ConfigNode::kind_name(Kind kind) {
  switch (kind) {
    case Kind::kNull: return "nothing";
    case Kind::kScalar: return "a scalar";
    case Kind::kSequence: return "a list";
    case Kind::kMap: return "a map";
  }
  return "?";
}

void config_fail(const SourceLocation& at, const std::string& field, const std::string& what) {
  throw ConfigError(at.to_string(), field.empty() ? "(document)" : field, what);
}

std::string config_field(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::optional<double> parse_number(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::string_view t = text;
  if (t.front() == '+') t.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::string_view t = text;
  if (t.front() == '+') t.remove_prefix(1);
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec == std::errc() && end == t.data() + t.size()) return value;
  // Accept integral numbers written as floats ("1e3", "4.0"), exactly representable ones only.
  const auto number = parse_number(text);
  if (number && std::trunc(*number) == *number && std::fabs(*number) < 9.007199254740992e15) {
    return static_cast<std::int64_t>(*number);
  }
  return std::nullopt;
}

std::optional<bool> parse_boolean(std::string_view text) {
  if (text == "true") return true;
  if (text == "false") return false;
  return std::nullopt;
}

double scalar_number(const ConfigNode& node, const std::string& field) {
  if (node.kind != ConfigNode::Kind::kScalar) {
    config_fail(node.location, field, std::string("expected a finite number, found ") + ConfigNode::kind_name(node.kind));
  }
  const auto v = parse_number(node.scalar);
  if (!v) config_fail(node.location, field, "expected a finite number, got '" + node.scalar + "'");
  return *v;
}

std::int64_t scalar_integer(const ConfigNode& node, const std::string& field, std::int64_t min, std::int64_t max) {
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (node.kind != ConfigNode::Kind::kScalar) {
    config_fail(node.location, field, "expected " + range + ", found " + ConfigNode::kind_name(node.kind));
  }
  const auto v = parse_integer(node.scalar);
  if (!v || *v < min || *v > max) config_fail(node.location, field, "expected " + range + ", got '" + node.scalar + "'");
  return *v;
}

namespace {

std::string item_field(const std::string& path, std::size_t index) { return path + "[" + std::to_string(index) + "]"; }

// Counts nodes and depth against the limits, and refuses a repeated key.
class TreeBudget {
 public:
  TreeBudget(const ConfigLimits& limits, std::uint64_t* nodes, const char* format)
      : limits_(limits), nodes_(nodes != nullptr ? *nodes : own_nodes_), format_(format) {}

  void add_node(const SourceLocation& at, const std::string& path, std::uint32_t depth) {
    if (++nodes_ > limits_.max_nodes) {
      config_fail(at, path, "the document has more than " + std::to_string(limits_.max_nodes) + " " + format_ +
                                " nodes" + (std::string_view(format_) == "YAML" ? " (aliases count once per use)" : ""));
    }
    if (depth > limits_.max_nesting) {
      config_fail(at, path, "nested deeper than " + std::to_string(limits_.max_nesting) + " levels");
    }
  }

 private:
  const ConfigLimits& limits_;
  std::uint64_t own_nodes_ = 0;
  std::uint64_t& nodes_;
  const char* format_;
};

// Adds an entry to a map node, refusing a key given before.
void add_entry(ConfigNode& map, std::unordered_map<std::string, std::size_t>& index, std::string key,
               const SourceLocation& key_at, ConfigNode value, const std::string& path) {
  const auto [it, inserted] = index.emplace(key, map.entries.size());
  if (!inserted) {
    const SourceLocation& first = map.key_locations[it->second];
    config_fail(key_at, config_field(path, key), "duplicate key '" + key + "' (first given at " +
                                                     std::to_string(first.line) + ":" + std::to_string(first.column) + ")");
  }
  map.entries.push_back({std::move(key), std::move(value)});
  map.key_locations.push_back(key_at);
}

// ---- YAML ------------------------------------------------------------------------------------------------

class YamlConverter {
 public:
  YamlConverter(std::string file, TreeBudget& budget) : file_(std::move(file)), budget_(budget) {}

  ConfigNode convert(const YAML::Node& in, const std::string& path, std::uint32_t depth) {
    ConfigNode out;
    out.location = at(in.Mark());
    budget_.add_node(out.location, path, depth);
    switch (in.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        out.kind = ConfigNode::Kind::kNull;
        break;
      case YAML::NodeType::Scalar:
        out.kind = ConfigNode::Kind::kScalar;
        out.scalar = in.Scalar();
        out.quoted = in.Tag() == "!";  // yaml-cpp tags a quoted scalar "!", a plain one "?"
        break;
      case YAML::NodeType::Sequence: {
        out.kind = ConfigNode::Kind::kSequence;
        for (const auto& item : in) {
          out.items.push_back(convert(item, item_field(path, out.items.size()), depth + 1));
        }
        break;
      }
      case YAML::NodeType::Map: {
        out.kind = ConfigNode::Kind::kMap;
        std::unordered_map<std::string, std::size_t> index;
        for (const auto& kv : in) {
          const SourceLocation key_at = at(kv.first.Mark());
          if (!kv.first.IsScalar()) config_fail(key_at, path, "map keys must be plain names");
          std::string key = kv.first.Scalar();
          const std::string child = config_field(path, key);
          add_entry(out, index, std::move(key), key_at, convert(kv.second, child, depth + 1), path);
        }
        break;
      }
    }
    return out;
  }

 private:
  SourceLocation at(const YAML::Mark& mark) const {
    if (mark.is_null() || mark.line < 0) return {file_, 0, 0};
    return {file_, static_cast<std::uint32_t>(mark.line + 1), static_cast<std::uint32_t>(mark.column + 1)};
  }
  std::string file_;
  TreeBudget& budget_;
};

// ---- JSON ------------------------------------------------------------------------------------------------

// 1-based line and column of byte offsets, asked for mostly in increasing order; the column counts UTF-8
// code points, and a leading byte-order mark takes no column.
class LineCounter {
 public:
  LineCounter(std::string_view text, std::string file) : text_(text), file_(std::move(file)) { rewind(); }

  SourceLocation at(std::size_t offset) {
    offset = std::min(offset, text_.size());
    if (offset < offset_) rewind();
    for (; offset_ < offset; ++offset_) {
      const auto byte = static_cast<unsigned char>(text_[offset_]);
      if (byte == '\n') {
        ++line_;
        column_ = 1;
      } else if ((byte & 0xC0) != 0x80) {
        ++column_;
      }
    }
    return {file_, line_, column_};
  }

 private:
  void rewind() {
    offset_ = text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    line_ = 1;
    column_ = 1;
  }
  std::string_view text_;
  std::string file_;
  std::size_t offset_ = 0;
  std::uint32_t line_ = 1;
  std::uint32_t column_ = 1;
};

// A character iterator that counts how many characters nlohmann's lexer has taken, which places each SAX
// event in the text: the lexer reads a token to its end (a number one character past it) before the
// parser reports it.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* at, std::size_t* taken) : at_(at), taken_(taken) {}
  reference operator*() const { return *at_; }
  CountingIterator& operator++() {
    ++at_;
    ++*taken_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const CountingIterator& other) const { return at_ == other.at_; }
  bool operator!=(const CountingIterator& other) const { return at_ != other.at_; }

 private:
  const char* at_;
  std::size_t* taken_;
};

using nlohmann::json;

class JsonTreeBuilder final : public json::json_sax_t {
 public:
  JsonTreeBuilder(std::string_view text, const std::string& file, TreeBudget& budget)
      : text_(text), lines_(text, file), budget_(budget) {}

  std::size_t* taken() { return &taken_; }
  ConfigNode take_root() { return std::move(root_); }

  bool null() override { return scalar(ConfigNode::Kind::kNull, literal_start(4), false, {}); }
  bool boolean(bool value) override {
    return scalar(ConfigNode::Kind::kScalar, literal_start(value ? 4 : 5), false, value ? "true" : "false");
  }
  bool number_integer(number_integer_t) override { return number(); }
  bool number_unsigned(number_unsigned_t) override { return number(); }
  bool number_float(number_float_t, const string_t&) override { return number(); }
  bool string(string_t& value) override {
    return scalar(ConfigNode::Kind::kScalar, string_start(), true, std::move(value));
  }
  bool binary(binary_t&) override { return true; }  // JSON text has no binary values
  bool start_object(std::size_t) override { return open(ConfigNode::Kind::kMap); }
  bool start_array(std::size_t) override { return open(ConfigNode::Kind::kSequence); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    Frame& top = frames_.back();
    top.key = std::move(key);
    top.key_location = lines_.at(string_start());
    top.in_value = true;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& exception) override {
    // A number overflow is reported after the number has been read; point at its first character.
    std::size_t offset = position > 0 ? position - 1 : 0;
    if (exception.id == 406) offset = position >= last_token.size() ? position - last_token.size() : 0;
    config_fail(lines_.at(offset), current_field(), describe(exception.what()));
  }

 private:
  struct Frame {
    ConfigNode node;
    std::string path;
    std::unordered_map<std::string, std::size_t> index;  // kMap: key to entry
    std::string key;                                    // kMap: the key of the value being read
    SourceLocation key_location;
    bool in_value = false;                              // kMap: between a key and the end of its value
  };

  // Strips nlohmann's "[json.exception.x.n] " tag and its "parse error at line L, column C: " prefix,
  // whose column counts bytes; the location given with the error replaces it.
  static std::string describe(std::string_view what) {
    if (!what.empty() && what.front() == '[') {
      const auto end = what.find("] ");
      if (end != std::string_view::npos) what.remove_prefix(end + 2);
    }
    if (what.starts_with("parse error")) {
      const auto colon = what.find(": ");
      if (colon != std::string_view::npos) what.remove_prefix(colon + 2);
    }
    return std::string(what);
  }

  static bool is_number_character(char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
  }
  std::size_t literal_start(std::size_t length) const { return taken_ >= length ? taken_ - length : 0; }
  // The opening quote of the string that ends just before taken_: the first quote before the closing one
  // that is not escaped, i.e. not preceded by an odd number of backslashes.
  std::size_t string_start() const {
    std::size_t i = taken_ >= 2 ? taken_ - 2 : 0;
    while (i > 0) {
      if (text_[i] == '"') {
        std::size_t backslashes = 0;
        while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
        if (backslashes % 2 == 0) return i;
      }
      --i;
    }
    return 0;
  }
  bool number() {
    std::size_t end = std::min(taken_, text_.size());
    if (end > 0 && !is_number_character(text_[end - 1])) --end;
    std::size_t start = end;
    while (start > 0 && is_number_character(text_[start - 1])) --start;
    return scalar(ConfigNode::Kind::kScalar, start, false, std::string(text_.substr(start, end - start)));
  }

  std::string value_path() const {
    if (frames_.empty()) return "";
    const Frame& top = frames_.back();
    if (top.node.kind == ConfigNode::Kind::kSequence) return item_field(top.path, top.node.items.size());
    return config_field(top.path, top.key);
  }
  // The field being read when the parser stopped: a list's next element, or the value of a map's last key.
  std::string current_field() const {
    if (frames_.empty()) return "";
    const Frame& top = frames_.back();
    if (top.node.kind == ConfigNode::Kind::kSequence) return item_field(top.path, top.node.items.size());
    return top.in_value ? config_field(top.path, top.key) : top.path;
  }

  ConfigNode start_node(ConfigNode::Kind kind, std::size_t offset, const std::string& path) {
    ConfigNode node;
    node.kind = kind;
    node.location = lines_.at(offset);
    budget_.add_node(node.location, path, static_cast<std::uint32_t>(frames_.size()));
    return node;
  }
  bool scalar(ConfigNode::Kind kind, std::size_t offset, bool quoted, std::string text) {
    ConfigNode node = start_node(kind, offset, value_path());
    node.scalar = std::move(text);
    node.quoted = quoted;
    add(std::move(node));
    return true;
  }
  bool open(ConfigNode::Kind kind) {
    std::string path = value_path();
    ConfigNode node = start_node(kind, taken_ - 1, path);
    frames_.push_back(Frame{std::move(node), std::move(path), {}, {}, {}, false});
    return true;
  }
  bool close() {
    ConfigNode node = std::move(frames_.back().node);
    frames_.pop_back();
    add(std::move(node));
    return true;
  }
  void add(ConfigNode node) {
    if (frames_.empty()) {
      root_ = std::move(node);
      return;
    }
    Frame& top = frames_.back();
    if (top.node.kind == ConfigNode::Kind::kSequence) {
      top.node.items.push_back(std::move(node));
      return;
    }
    add_entry(top.node, top.index, std::move(top.key), top.key_location, std::move(node), top.path);
    top.key.clear();
    top.in_value = false;
  }

  std::string_view text_;
  LineCounter lines_;
  TreeBudget& budget_;
  std::size_t taken_ = 0;
  std::vector<Frame> frames_;
  ConfigNode root_;
};

}  // namespace

ConfigNode parse_yaml(std::string_view text, const std::string& file, const ConfigLimits& limits, std::uint64_t* nodes) {
  YAML::Node yaml;
  try {
    yaml = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    const SourceLocation at = e.mark.is_null() ? SourceLocation{file, 0, 0}
                                               : SourceLocation{file, static_cast<std::uint32_t>(e.mark.line + 1),
                                                                static_cast<std::uint32_t>(e.mark.column + 1)};
    config_fail(at, "", "YAML syntax error: " + e.msg);
  }
  TreeBudget budget(limits, nodes, "YAML");
  return YamlConverter(file, budget).convert(yaml, "", 0);
}

ConfigNode parse_json(std::string_view text, const std::string& file, const ConfigLimits& limits, std::uint64_t* nodes) {
  TreeBudget budget(limits, nodes, "JSON");
  JsonTreeBuilder builder(text, file, budget);
  const CountingIterator first(text.data(), builder.taken());
  const CountingIterator last(text.data() + text.size(), builder.taken());
  json::sax_parse(first, last, &builder);
  return builder.take_root();
}

ConfigNode read_yaml_file(const std::filesystem::path& path, const FileBound& bound, const ConfigLimits& limits) {
  return parse_yaml(read_bounded_file(path, bound), path.string(), limits);
}

ConfigNode read_json_file(const std::filesystem::path& path, const FileBound& bound, const ConfigLimits& limits) {
  return parse_json(read_bounded_file(path, bound), path.string(), limits);
}

// ---- ConfigMap -------------------------------------------------------------------------------------------

ConfigMap::ConfigMap(const ConfigNode& node, std::string path, std::string_view what)
    : node_(node), path_(std::move(path)) {
  if (node.kind != ConfigNode::Kind::kMap) {
    config_fail(node.location, path_,
                "expected " + std::string(what) + " (a map), found " + ConfigNode::kind_name(node.kind));
  }
  used_.assign(node.entries.size(), 0);
}

const ConfigNode* ConfigMap::get(std::string_view key) {
  if (std::find(known_.begin(), known_.end(), key) == known_.end()) known_.emplace_back(key);
  for (std::size_t i = 0; i < node_.entries.size(); ++i) {
    if (node_.entries[i].first == key) {
      used_[i] = 1;
      return &node_.entries[i].second;
    }
  }
  return nullptr;
}

bool ConfigMap::has_value(std::string_view key) {
  const ConfigNode* n = get(key);
  return n != nullptr && n->kind != ConfigNode::Kind::kNull;
}

const ConfigNode& ConfigMap::require(std::string_view key, const std::string& expected) {
  const ConfigNode* n = get(key);
  if (n == nullptr) config_fail(node_.location, field(key), "is required (" + expected + ")");
  return *n;
}

const ConfigNode& ConfigMap::scalar_node(std::string_view key, const std::string& expected) {
  const ConfigNode& n = require(key, expected);
  if (n.kind != ConfigNode::Kind::kScalar) {
    config_fail(n.location, field(key), "expected " + expected + ", found " + ConfigNode::kind_name(n.kind));
  }
  return n;
}

std::string ConfigMap::text(std::string_view key) { return scalar_node(key, "a string").scalar; }

std::string ConfigMap::text(std::string_view key, std::string fallback) {
  return has_value(key) ? text(key) : fallback;
}

std::int64_t ConfigMap::integer(std::string_view key, std::int64_t min, std::int64_t max) {
  const std::string range = "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return scalar_integer(require(key, range), field(key), min, max);
}

std::int64_t ConfigMap::integer(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max) {
  return has_value(key) ? integer(key, min, max) : fallback;
}

double ConfigMap::number(std::string_view key) { return scalar_number(require(key, "a finite number"), field(key)); }

double ConfigMap::number(std::string_view key, double fallback) { return has_value(key) ? number(key) : fallback; }

bool ConfigMap::boolean(std::string_view key, bool fallback) {
  if (!has_value(key)) return fallback;
  const ConfigNode& n = scalar_node(key, "true or false");
  const auto v = parse_boolean(n.scalar);
  if (!v) config_fail(n.location, field(key), "expected true or false, got '" + n.scalar + "'");
  return *v;
}

void ConfigMap::reject_unknown() const {
  for (std::size_t i = 0; i < node_.entries.size(); ++i) {
    if (used_[i]) continue;
    std::string known;
    for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
    config_fail(node_.key_locations[i], field(node_.entries[i].first),
                "unknown key '" + node_.entries[i].first + "'; expected one of: " + known);
  }
}

}  // namespace ganglion::runtime
