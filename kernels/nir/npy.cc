#include "kernels/nir/npy.h"

#include <bit>
#include <cstring>
#include <fstream>

#include "runtime/recording.h"
#include "runtime/types.h"

namespace ganglion::nir {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy reader assumes a little-endian host");

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(name_ + ": .npy header at byte " + std::to_string(position_) + ": " + what);
  }
  void skip_space() {
    while (position_ < text_.size() && (text_[position_] == ' ' || text_[position_] == '\n')) ++position_;
  }
  bool take(char c) {
    skip_space();
    if (position_ < text_.size() && text_[position_] == c) {
      ++position_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!take(c)) fail(std::string("expected '") + c + "'");
  }
  std::string quoted() {
    skip_space();
    if (position_ >= text_.size() || (text_[position_] != '\'' && text_[position_] != '"')) fail("expected a quoted string");
    const char quote = text_[position_++];
    const std::size_t end = text_.find(quote, position_);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string s(text_.substr(position_, end - position_));
    position_ = end + 1;
    return s;
  }
  std::string word() {
    skip_space();
    const std::size_t begin = position_;
    while (position_ < text_.size() && std::isalnum(static_cast<unsigned char>(text_[position_]))) ++position_;
    return std::string(text_.substr(begin, position_ - begin));
  }
  std::uint64_t integer() {
    const std::string w = word();
    if (w.empty() || w.size() > 18 || w.find_first_not_of("0123456789") != std::string::npos) {
      fail("expected a non-negative integer, got '" + w + "'");
    }
    return std::stoull(w);
  }
  bool at_end() {
    skip_space();
    return position_ == text_.size();
  }

 private:
  std::string_view text_;
  const std::string& name_;
  std::size_t position_ = 0;
};

}  // namespace

NpyArray parse_npy(std::span<const std::byte> bytes, const std::string& name, const NpyLimits& limits) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 10 || std::memcmp(data, "\x93NUMPY", 6) != 0) throw ConfigError(name + ": not a .npy file (no \\x93NUMPY magic)");
  const unsigned major = data[6];
  std::size_t header_length = 0, preamble = 0;
  if (major == 1) {
    header_length = data[8] | (std::size_t{data[9]} << 8);
    preamble = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw ConfigError(name + ": truncated .npy preamble");
    header_length = data[8] | (std::size_t{data[9]} << 8) | (std::size_t{data[10]} << 16) | (std::size_t{data[11]} << 24);
    preamble = 12;
  } else {
    throw ConfigError(name + ": .npy format version " + std::to_string(major) + " is not 1, 2 or 3");
  }
  if (header_length > limits.max_header_bytes) throw ConfigError(name + ": .npy header longer than " + std::to_string(limits.max_header_bytes) + " bytes");
  if (bytes.size() < preamble + header_length) throw ConfigError(name + ": truncated .npy header");
  std::string_view header(reinterpret_cast<const char*>(data + preamble), header_length);
  while (!header.empty() && (header.back() == '\n' || header.back() == ' ' || header.back() == '\0')) header.remove_suffix(1);
  HeaderParser p(header, name);
  std::string descr;
  bool have_descr = false, have_order = false, have_shape = false;
  NpyArray array;
  p.expect('{');
  while (!p.take('}')) {
    const std::string key = p.quoted();
    p.expect(':');
    if (key == "descr") {
      descr = p.quoted();
      have_descr = true;
    } else if (key == "fortran_order") {
      const std::string value = p.word();
      if (value == "True") p.fail("fortran_order is True; only C-order arrays are read");
      if (value != "False") p.fail("fortran_order must be True or False, got '" + value + "'");
      have_order = true;
    } else if (key == "shape") {
      p.expect('(');
      while (!p.take(')')) {
        array.shape.push_back(p.integer());
        if (array.shape.size() > limits.max_rank) p.fail("more than " + std::to_string(limits.max_rank) + " dimensions");
        if (!p.take(',')) {
          p.expect(')');
          break;
        }
      }
      have_shape = true;
    } else {
      p.fail("unknown key '" + key + "'");
    }
    if (!p.take(',')) {
      p.expect('}');
      break;
    }
  }
  if (!p.at_end()) p.fail("text after the header dict");
  if (!have_descr || !have_order || !have_shape) p.fail("the header needs 'descr', 'fortran_order' and 'shape'");
  std::size_t item = 0;
  if (descr == "<f4" || descr == "=f4") {
    item = 4;
  } else if (descr == "<f8" || descr == "=f8") {
    item = 8;
  } else {
    throw ConfigError(name + ": dtype '" + descr + "'; expected little-endian float32 ('<f4') or float64 ('<f8')");
  }
  std::uint64_t count = 1;
  for (auto e : array.shape) {
    if (e != 0 && count > limits.max_elements / e) throw ConfigError(name + ": more than " + std::to_string(limits.max_elements) + " elements");
    count *= e;
  }
  if (count > limits.max_elements) throw ConfigError(name + ": more than " + std::to_string(limits.max_elements) + " elements");
  const std::size_t offset = preamble + header_length;
  const std::uint64_t expected = count * item;
  if (bytes.size() - offset != expected) {
    throw ConfigError(name + ": " + std::to_string(bytes.size() - offset) + " data bytes; the header's shape and dtype need " +
                      std::to_string(expected) + (bytes.size() - offset < expected ? " (truncated file)" : ""));
  }
  array.values.resize(count);
  const unsigned char* values = data + offset;
  for (std::size_t k = 0; k < count; ++k) {
    if (item == 4) {
      float f;
      std::memcpy(&f, values + 4 * k, 4);
      array.values[k] = f;
    } else {
      std::memcpy(&array.values[k], values + 8 * k, 8);
    }
  }
  return array;
}

NpyArray read_npy(const std::filesystem::path& path, const NpyLimits& limits) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(name + ": cannot open");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(in.tellg());
  if (size > limits.max_elements * 8 + limits.max_header_bytes + 12) throw ConfigError(name + ": larger than any array within the limits");
  in.seekg(0);
  std::vector<std::byte> bytes(size);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (!in) throw ConfigError(name + ": cannot read");
  return parse_npy(bytes, name, limits);
}

void write_npy(const std::filesystem::path& path, std::span<const std::uint64_t> shape, std::span<const double> values) {
  runtime::write_npy(path, values, shape);
}

}  // namespace ganglion::nir
