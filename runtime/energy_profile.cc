#include "runtime/energy_profile.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>
#include <utility>

#include "runtime/bounded_file.h"
#include "runtime/check.h"
#include "runtime/data_directory.h"
#include "runtime/types.h"


namespace ganglion::runtime {
namespace {

using nlohmann::json;

constexpr std::array<CountKind, kCountKindCount> kAllCountKinds = {
#define GANGLION_COUNT_KIND(field, kind) CountKind::kind,
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_KIND)
#undef GANGLION_COUNT_KIND
};

constexpr std::array<std::string_view, kCountKindCount> kCountNames = {
#define GANGLION_COUNT_NAME(field, kind) #field,
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_NAME)
#undef GANGLION_COUNT_NAME
};

std::string join(std::span<const std::string_view> items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::vector<std::string_view> views(items.begin(), items.end());
  return join(views);
}

// 1-based line and column of a byte offset; the column counts UTF-8 code points, and a leading
// byte-order mark takes no column.
struct LineColumn {
  std::size_t line = 1;
  std::size_t column = 1;
};

LineColumn line_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  LineColumn at;
  std::size_t begin = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF" && offset >= 3) begin = 3;
  for (std::size_t i = begin; i < offset; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte == '\n') {
      ++at.line;
      at.column = 1;
    } else if ((byte & 0xC0) != 0x80) {
      ++at.column;
    }
  }
  return at;
}

std::string join_path(const std::vector<std::string>& path) {
  std::string out;
  for (const auto& part : path) {
    if (!out.empty() && part.front() != '[') out += '.';
    out += part;
  }
  return out.empty() ? "(top level)" : out;
}

// Finds the first syntax error, and the field being read when it happened. nlohmann's SAX events
// carry no positions, but the error does: the offset just past the last character read.
class SyntaxChecker final : public json::json_sax_t {
 public:
  struct Error {
    std::size_t offset = 0;
    std::string field;
    std::string what;
  };

  const std::optional<Error>& error() const { return error_; }

  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t) override { return scalar(); }
  bool number_unsigned(number_unsigned_t) override { return scalar(); }
  bool number_float(number_float_t, const string_t&) override { return scalar(); }
  bool string(string_t&) override { return scalar(); }
  bool binary(binary_t&) override { return scalar(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    frames_.back().component = key;
    frames_.back().in_value = true;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& exception) override {
    Error error;
    // A number overflow is reported after the number has been read; point at its first character.
    if (exception.id == 406) {
      error.offset = position >= last_token.size() ? position - last_token.size() : 0;
    } else {
      error.offset = position > 0 ? position - 1 : 0;
    }
    error.field = current_field();
    error.what = describe(exception.what());
    error_ = std::move(error);
    return false;
  }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t elements = 0;  // completed elements of an array
    std::string component;     // key (object) or "[i]" (array) of the value being read
    bool in_value = false;     // a value of this frame is being read
  };

  // Strips nlohmann's "[json.exception.x.n] " tag and its "parse error at line L, column C: " prefix,
  // whose column is byte-based; ours replaces it.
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

  void begin_value() {
    if (frames_.empty()) return;
    auto& top = frames_.back();
    if (top.is_array) {
      top.component = "[" + std::to_string(top.elements) + "]";
      top.in_value = true;
    }
  }
  void end_value() {
    if (frames_.empty()) return;
    auto& top = frames_.back();
    top.in_value = false;
    if (top.is_array) ++top.elements;
  }
  bool scalar() {
    begin_value();
    end_value();
    return true;
  }
  bool open(bool is_array) {
    begin_value();
    frames_.push_back(Frame{is_array, 0, {}, false});
    return true;
  }
  bool close() {
    frames_.pop_back();
    end_value();
    return true;
  }
  std::string current_field() const {
    std::vector<std::string> path;
    for (const auto& frame : frames_) {
      if (frame.in_value) path.push_back(frame.component);
    }
    return join_path(path);
  }

  std::vector<Frame> frames_;
  std::optional<Error> error_;
};

// Where each object and member sits in the text of a document that nlohmann has accepted.
class JsonPositions {
 public:
  struct Member {
    std::string key;
    std::size_t key_offset = 0;    // the key's opening quote
    std::size_t value_offset = 0;  // the value's first character
  };
  struct Object {
    std::size_t offset = 0;  // its '{'
    std::vector<Member> members;  // in text order, duplicates included
  };
  struct Duplicate {
    std::vector<std::string> path;
    std::size_t offset = 0;        // the repeated key
    std::size_t first_offset = 0;  // its first occurrence
  };

  explicit JsonPositions(std::string_view text) : text_(text) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") at_ = 3;
    skip_whitespace();
    root_offset_ = at_;
    value({});
  }

  std::size_t root_offset() const { return root_offset_; }
  const Object& object(const std::vector<std::string>& path) const { return objects_.at(path); }
  const std::optional<Duplicate>& first_duplicate() const { return first_duplicate_; }

 private:
  void skip_whitespace() {
    while (at_ < text_.size() &&
           (text_[at_] == ' ' || text_[at_] == '\t' || text_[at_] == '\n' || text_[at_] == '\r')) {
      ++at_;
    }
  }

  void value(const std::vector<std::string>& path) {
    if (at_ >= text_.size()) return;
    switch (text_[at_]) {
      case '{':
        object_value(path);
        return;
      case '[':
        array_value(path);
        return;
      case '"':
        string_value();
        return;
      default:
        while (at_ < text_.size() && std::strchr(",]} \t\r\n", text_[at_]) == nullptr) ++at_;
        return;
    }
  }

  void object_value(const std::vector<std::string>& path) {
    Object object;
    object.offset = at_;
    ++at_;
    skip_whitespace();
    std::map<std::string, std::size_t> seen;
    while (at_ < text_.size() && text_[at_] != '}') {
      Member member;
      member.key_offset = at_;
      member.key = string_value();
      skip_whitespace();
      ++at_;  // ':'
      skip_whitespace();
      member.value_offset = at_;
      auto child = path;
      child.push_back(member.key);
      const auto [first, inserted] = seen.emplace(member.key, member.key_offset);
      if (!inserted && !first_duplicate_) {
        first_duplicate_ = Duplicate{child, member.key_offset, first->second};
      }
      value(child);
      object.members.push_back(std::move(member));
      skip_whitespace();
      if (at_ < text_.size() && text_[at_] == ',') {
        ++at_;
        skip_whitespace();
      }
    }
    ++at_;  // '}'
    objects_.insert_or_assign(path, std::move(object));
  }

  void array_value(const std::vector<std::string>& path) {
    ++at_;
    skip_whitespace();
    std::size_t index = 0;
    while (at_ < text_.size() && text_[at_] != ']') {
      auto child = path;
      child.push_back("[" + std::to_string(index++) + "]");
      value(child);
      skip_whitespace();
      if (at_ < text_.size() && text_[at_] == ',') {
        ++at_;
        skip_whitespace();
      }
    }
    ++at_;  // ']'
  }

  static void append_utf8(std::string& out, std::uint32_t code_point) {
    if (code_point < 0x80) {
      out += static_cast<char>(code_point);
    } else if (code_point < 0x800) {
      out += static_cast<char>(0xC0 | (code_point >> 6));
      out += static_cast<char>(0x80 | (code_point & 0x3F));
    } else if (code_point < 0x10000) {
      out += static_cast<char>(0xE0 | (code_point >> 12));
      out += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code_point & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code_point >> 18));
      out += static_cast<char>(0x80 | ((code_point >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code_point >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code_point & 0x3F));
    }
  }

  std::uint32_t hex4() {
    const auto digits = std::string(text_.substr(at_, 4));
    at_ += 4;
    return static_cast<std::uint32_t>(std::strtoul(digits.c_str(), nullptr, 16));
  }

  // Decodes a string the way nlohmann does, so keys compare equal to the parsed document's.
  std::string string_value() {
    std::string out;
    ++at_;  // opening quote
    while (at_ < text_.size() && text_[at_] != '"') {
      if (text_[at_] != '\\') {
        out += text_[at_++];
        continue;
      }
      ++at_;
      const char escaped = text_[at_++];
      switch (escaped) {
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          std::uint32_t code_point = hex4();
          if (code_point >= 0xD800 && code_point < 0xDC00 && text_.substr(at_, 2) == "\\u") {
            at_ += 2;
            const std::uint32_t low = hex4();
            code_point = 0x10000 + ((code_point - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, code_point);
          break;
        }
        default: out += escaped; break;  // '"', '\\', '/'
      }
    }
    ++at_;  // closing quote
    return out;
  }

  std::string_view text_;
  std::size_t at_ = 0;
  std::size_t root_offset_ = 0;
  std::map<std::vector<std::string>, Object> objects_;
  std::optional<Duplicate> first_duplicate_;
};

std::string describe_found(const json& value) {
  if (value.is_string()) return "string " + value.dump();
  if (value.is_number()) return value.dump();
  return std::string(value.type_name()) + (value.is_primitive() ? " " + value.dump() : "");
}

// Validates one parsed profile; every error names the file, line:col and field.
class ProfileReader {
 public:
  ProfileReader(std::filesystem::path file, std::string text)
      : file_(std::move(file)), text_(std::move(text)) {}

  EnergyProfile read() {
    SyntaxChecker checker;
    json::sax_parse(text_, &checker);
    if (checker.error()) fail(checker.error()->offset, checker.error()->field, checker.error()->what);

    // The depth cap comes before JsonPositions, whose cost grows with the nesting.
    const json document = parse_bounded_json(text_, file_.string());
    const JsonPositions positions(text_);
    if (const auto& duplicate = positions.first_duplicate()) {
      const auto first = line_column(text_, duplicate->first_offset);
      fail(duplicate->offset, join_path(duplicate->path),
           "duplicate key (first given at " + std::to_string(first.line) + ":" +
               std::to_string(first.column) + ")");
    }
    if (!document.is_object()) {
      fail(positions.root_offset(), "(top level)", "expected an object, found " + describe_found(document));
    }
    return read_profile(document, positions);
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& field, const std::string& what) const {
    const auto at = line_column(text_, offset);
    throw ConfigError(file_.string() + ":" + std::to_string(at.line) + ":" + std::to_string(at.column), field, what);
  }

  static const JsonPositions::Member* find_member(const JsonPositions::Object& object, std::string_view key) {
    for (const auto& member : object.members) {
      if (member.key == key) return &member;
    }
    return nullptr;
  }

  std::string read_string(const json& value, const JsonPositions::Member& member, const std::string& field,
                          bool allow_empty) const {
    if (!value.is_string()) fail(member.value_offset, field, "expected a string, found " + describe_found(value));
    auto text = value.get<std::string>();
    if (!allow_empty && text.empty()) fail(member.value_offset, field, "expected a non-empty string");
    return text;
  }

  EnergyProfile read_profile(const json& document, const JsonPositions& positions) const {
    static constexpr std::array<std::string_view, 5> kKeys = {"format_version", "name", "description", "estimate",
                                                              "prices"};
    const auto& root = positions.object({});
    EnergyProfile profile;
    profile.file = file_;

    // The version comes first: a file of another version may legitimately have other keys.
    const auto* version = find_member(root, "format_version");
    if (version == nullptr) fail(root.offset, "format_version", "missing required key");
    const json& version_value = document.at("format_version");
    if (!version_value.is_number_integer()) {
      fail(version->value_offset, "format_version", "expected an integer, found " + describe_found(version_value));
    }
    if (version_value.get<std::int64_t>() != kEnergyProfileFormatVersion) {
      fail(version->value_offset, "format_version",
           "unsupported version " + version_value.dump() + "; this build reads version " +
               std::to_string(kEnergyProfileFormatVersion));
    }

    for (const auto& member : root.members) {
      const json& value = document.at(member.key);
      if (member.key == "format_version") {
        continue;
      } else if (member.key == "name") {
        profile.name = read_string(value, member, member.key, false);
      } else if (member.key == "description") {
        profile.description = read_string(value, member, member.key, true);
      } else if (member.key == "estimate") {
        if (!value.is_boolean()) {
          fail(member.value_offset, member.key, "expected true or false, found " + describe_found(value));
        }
        profile.estimate = value.get<bool>();
      } else if (member.key == "prices") {
        read_prices(value, member, positions, profile);
      } else {
        fail(member.key_offset, member.key, "unknown key; expected one of " + join(kKeys));
      }
    }
    for (const auto key : kKeys) {
      if (find_member(root, key) == nullptr) fail(root.offset, std::string(key), "missing required key");
    }
    return profile;
  }

  void read_prices(const json& prices, const JsonPositions::Member& prices_member, const JsonPositions& positions,
                   EnergyProfile& profile) const {
    if (!prices.is_object()) {
      fail(prices_member.value_offset, "prices", "expected an object, found " + describe_found(prices));
    }
    const auto& object = positions.object({"prices"});
    if (object.members.empty()) fail(object.offset, "prices", "expected at least one priced count");
    for (const auto& member : object.members) {
      const std::string field = "prices." + member.key;
      const auto kind = count_kind_from_name(member.key);
      if (!kind) fail(member.key_offset, field, "unknown count name; expected one of " + join(count_names()));
      profile.prices[static_cast<std::size_t>(*kind)] = read_price(prices.at(member.key), member, positions, field);
    }
  }

  EnergyPrice read_price(const json& price, const JsonPositions::Member& price_member, const JsonPositions& positions,
                         const std::string& field) const {
    if (!price.is_object()) {
      fail(price_member.value_offset, field, "expected an object, found " + describe_found(price));
    }
    const auto& object = positions.object({"prices", price_member.key});
    EnergyPrice result;
    for (const auto& member : object.members) {
      const std::string member_field = field + "." + member.key;
      const json& value = price.at(member.key);
      if (member.key == "joules") {
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0.0) {
          fail(member.value_offset, member_field,
               "expected a finite non-negative number, found " + describe_found(value));
        }
        result.joules = value.get<double>() + 0.0;  // + 0.0 turns -0 into 0
      } else if (member.key == "source") {
        result.source = read_string(value, member, member_field, false);
      } else if (member.key == "note") {
        result.note = read_string(value, member, member_field, true);
      } else {
        fail(member.key_offset, member_field, "unknown key; expected one of joules, source, note");
      }
    }
    for (const std::string_view key : {"joules", "source"}) {
      if (find_member(object, key) == nullptr) {
        fail(object.offset, field + "." + std::string(key), "missing required key");
      }
    }
    return result;
  }

  std::filesystem::path file_;
  std::string text_;
};

}  // namespace

std::span<const CountKind> count_kinds() { return kAllCountKinds; }

std::span<const std::string_view> count_names() { return kCountNames; }

std::string_view count_name(CountKind kind) { return kCountNames.at(static_cast<std::size_t>(kind)); }

std::optional<CountKind> count_kind_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kCountKindCount; ++i) {
    if (kCountNames[i] == name) return kAllCountKinds[i];
  }
  return std::nullopt;
}

std::uint64_t count_value(const Counts& counts, CountKind kind) {
  switch (kind) {
#define GANGLION_COUNT_CASE(field, kind) \
  case CountKind::kind: return counts.field;
    GANGLION_ENERGY_COUNTS(GANGLION_COUNT_CASE)
#undef GANGLION_COUNT_CASE
  }
  invariant_failure("count_value", "not a CountKind");
}

const EnergyPrice* EnergyProfile::price(CountKind kind) const {
  const auto& entry = prices.at(static_cast<std::size_t>(kind));
  return entry ? &*entry : nullptr;
}

EnergyProfile load_energy_profile(const std::filesystem::path& file) {
  return ProfileReader(file, read_bounded_file(file, kEnergyProfileFileBound)).read();
}

std::vector<std::filesystem::path> energy_profile_search_path(const std::filesystem::path& data_directory) {
  std::vector<std::filesystem::path> path;
  if (const char* directory = std::getenv("GANGLION_PROFILE_DIR"); directory != nullptr && *directory != '\0') {
    path.emplace_back(directory);
  }
  for (const auto& directory : data_directories(data_directory)) path.push_back(directory / "profiles");
  return path;
}

EnergyProfile find_energy_profile(std::string_view name_or_path) {
  const auto search_path = energy_profile_search_path();
  return find_energy_profile(name_or_path, search_path);
}

EnergyProfile find_energy_profile(std::string_view name_or_path, std::span<const std::filesystem::path> search_path) {
  if (name_or_path.find('/') != std::string_view::npos || name_or_path.ends_with(".json")) {
    return load_energy_profile(std::filesystem::path(name_or_path));
  }
  if (!name_or_path.empty()) {
    for (const auto& directory : search_path) {
      const auto candidate = directory / (std::string(name_or_path) + ".json");
      std::error_code error;
      if (std::filesystem::is_regular_file(candidate, error)) return load_energy_profile(candidate);
    }
  }
  std::vector<std::string> directories;
  for (const auto& directory : search_path) directories.push_back(directory.string());
  const auto names = energy_profile_names(search_path);
  throw ConfigError("energy profile '" + std::string(name_or_path) + "'", "name",
                    "unknown profile; known profiles: " + (names.empty() ? std::string("(none)") : join(names)) +
                        " (searched " + join(directories) + ")");
}

std::vector<std::string> energy_profile_names(std::span<const std::filesystem::path> search_path) {
  std::set<std::string> names;
  for (const auto& directory : search_path) {
    std::error_code error;
    std::filesystem::directory_iterator entries(directory, error);
    if (error) continue;
    for (const auto& entry : entries) {
      std::error_code entry_error;
      if (entry.path().extension() == ".json" && entry.is_regular_file(entry_error)) {
        names.insert(entry.path().stem().string());
      }
    }
  }
  return {names.begin(), names.end()};
}

std::vector<std::string> shipped_energy_profile_names(const std::filesystem::path& data_directory) {
  std::vector<std::filesystem::path> shipped;
  for (const auto& directory : data_directories(data_directory)) shipped.push_back(directory / "profiles");
  return energy_profile_names(shipped);
}

}  // namespace ganglion::runtime
