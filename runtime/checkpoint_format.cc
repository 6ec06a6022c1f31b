#include "runtime/checkpoint_format.h"

#include <bit>

namespace ganglion::runtime {

static_assert(std::endian::native == std::endian::little, "checkpoints are written little-endian");

std::uint64_t fnv1a(std::span<const std::byte> bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::byte b : bytes) {
    h ^= static_cast<std::uint8_t>(b);
    h *= 0x100000001b3ULL;
  }
  return h;
}

bool has_magic(std::span<const std::byte> image, const CheckpointKind& kind) {
  return image.size() >= sizeof kind.magic && std::memcmp(image.data(), kind.magic, sizeof kind.magic) == 0;
}

CheckpointWriter::CheckpointWriter(const CheckpointKind& kind) {
  raw(kind.magic, sizeof kind.magic);
  const std::uint32_t version = kind.version;
  raw(&version, sizeof version);
}

void CheckpointWriter::raw(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::byte*>(data);
  out_.insert(out_.end(), p, p + n);
}

void CheckpointWriter::counts(const Counts& c) {
#define GANGLION_COUNT_WRITE(field, kind) u64(c.field);
  GANGLION_ENERGY_COUNTS(GANGLION_COUNT_WRITE)
#undef GANGLION_COUNT_WRITE
}

const std::vector<std::byte>& CheckpointWriter::finish() {
  const std::uint64_t sum = fnv1a(out_);
  raw(&sum, sizeof sum);
  return out_;
}

CheckpointReader::CheckpointReader(std::vector<std::byte> image, std::string name, const CheckpointKind& kind)
    : image_(std::move(image)), name_(std::move(name)) {
  constexpr std::size_t header = sizeof kind.magic + sizeof(std::uint32_t);
  if (image_.size() < header + sizeof(std::uint64_t)) fail(std::string("too short to be a ") + kind.noun);
  if (!has_magic(image_, kind)) fail(std::string("not a ganglion ") + kind.noun);
  std::uint32_t version;
  std::memcpy(&version, image_.data() + sizeof kind.magic, sizeof version);
  if (version != kind.version) {
    fail("format version " + std::to_string(version) + ", this build reads " + std::to_string(kind.version));
  }
  end_ = image_.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, image_.data() + end_, sizeof stored);
  if (stored != fnv1a(std::span(image_.data(), end_))) fail("checksum mismatch (file is corrupt or truncated)");
  position_ = header;
}

void CheckpointReader::raw(void* data, std::size_t n) {
  if (n > end_ - position_) fail("truncated");
  if (n != 0) std::memcpy(data, image_.data() + position_, n);
  position_ += n;
}

std::string CheckpointReader::string() {
  const std::uint64_t n = u64();
  if (n > end_ - position_) fail("truncated string");
  std::string s(n, '\0');
  raw(s.data(), n);
  return s;
}

std::vector<std::byte> CheckpointReader::bytes() {
  const std::uint64_t n = u64();
  if (n > end_ - position_) fail("truncated user section");
  std::vector<std::byte> b(n);
  raw(b.data(), n);
  return b;
}

Counts CheckpointReader::counts() {
  Counts c;
#define GANGLION_COUNT_READ(field, kind) c.field = u64();
  GANGLION_ENERGY_COUNTS(GANGLION_COUNT_READ)
#undef GANGLION_COUNT_READ
  return c;
}

void CheckpointReader::finish() {
  if (position_ != end_) fail(std::to_string(end_ - position_) + " unread bytes at the end");
}

void CheckpointReader::fail(const std::string& what) const { fail("contents", what); }

void CheckpointReader::fail(const std::string& field, const std::string& what) const {
  throw ConfigError("checkpoint " + name_, field, what);
}

}  // namespace ganglion::runtime
