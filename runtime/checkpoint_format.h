// ganglion/runtime/checkpoint_format.h — the byte format of checkpoints.
//
// Layout: "GNGLCKPT" magic, u32 format version, then the fields the writer was given (little-endian
// fixed-width integers, IEEE floats as their bits, length-prefixed vectors and strings), then a u64
// FNV-1a checksum of everything before it. The reader checks magic, version, checksum and every
// length before it allocates, so a truncated, corrupt or foreign file is a clear error, never a crash.
// The checksum only catches damage; the Simulator checks what every field means (docs/reliability.md).
// Version 2 added the run identity (RunIdentity) after the structure hash.
// A checkpoint saved across ranks is a manifest ("GNGLMNFT") naming one part per rank ("GNGLPART"), both
// in this framing with magics and versions of their own (CheckpointKind; runtime/simulator.h, "Ranks").
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "runtime/energy_ledger.h"
#include "runtime/types.h"

namespace ganglion::runtime {

inline constexpr char kCheckpointMagic[8] = {'G', 'N', 'G', 'L', 'C', 'K', 'P', 'T'};
inline constexpr std::uint32_t kCheckpointVersion = 2;

// The largest tick a checkpoint may hold (2^40 ticks: 35 years at 1 kHz); flags that set a run's length
// are bounded by it too.
// Which file of a checkpoint an image is: its magic, format version and name in errors.
struct CheckpointKind {
  char magic[8];
  std::uint32_t version;
  const char* noun;
};
inline constexpr CheckpointKind kCheckpointImage{{'G', 'N', 'G', 'L', 'C', 'K', 'P', 'T'}, kCheckpointVersion, "checkpoint"};
inline constexpr CheckpointKind kCheckpointManifest{{'G', 'N', 'G', 'L', 'M', 'N', 'F', 'T'}, 1, "checkpoint manifest"};
inline constexpr CheckpointKind kCheckpointPart{{'G', 'N', 'G', 'L', 'P', 'A', 'R', 'T'}, 1, "checkpoint part"};
// Whether `image` starts with `kind`'s magic.
bool has_magic(std::span<const std::byte> image, const CheckpointKind& kind);

inline constexpr Tick kMaxCheckpointTick = Tick{1} << 40;

// Which run a checkpoint belongs to. A resume refuses a checkpoint whose identity differs, naming the
// first field that does, so a checkpoint copied from another run of the same network is not taken.
struct RunIdentity {
  std::uint64_t seed = 0;
  std::uint64_t config_digest = 0;  // fnv1a of the run's configuration as the app writes it
  std::string run_id;               // the run folder's own id (its config.json "run_id")
  bool operator==(const RunIdentity&) const = default;
};

// What Simulator::load_checkpoint checks a checkpoint against, beyond its network.
struct CheckpointExpectation {
  RunIdentity identity;
  Tick max_tick = kMaxCheckpointTick;  // the run's length: a checkpoint past it is refused
};

std::uint64_t fnv1a(std::span<const std::byte> bytes);

class CheckpointWriter {
 public:
  explicit CheckpointWriter(const CheckpointKind& kind = kCheckpointImage);
  void u8(std::uint8_t v) { raw(&v, 1); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void string(std::string_view s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
  template <class T>
  void vector(const std::vector<T>& v) {
    values(std::span<const T>(v));
  }
  // The same bytes as vector() of a vector holding these values.
  template <class T>
  void values(std::span<const T> v) {
    static_assert(std::is_trivially_copyable_v<T>);
    u64(v.size());
    raw(v.data(), v.size() * sizeof(T));
  }
  void bytes(std::span<const std::byte> b) {
    u64(b.size());
    raw(b.data(), b.size());
  }
  void counts(const Counts& c);
  // Appends the checksum and returns the whole image.
  const std::vector<std::byte>& finish();

 private:
  void raw(const void* data, std::size_t n);
  std::vector<std::byte> out_;
};

class CheckpointReader {
 public:
  // Validates magic, version and checksum; `name` is used in error messages.
  CheckpointReader(std::vector<std::byte> image, std::string name, const CheckpointKind& kind = kCheckpointImage);

  std::uint8_t u8() { return scalar<std::uint8_t>(); }
  std::uint64_t u64() { return scalar<std::uint64_t>(); }
  std::int64_t i64() { return scalar<std::int64_t>(); }
  std::string string();
  // Reads a vector whose length must equal v.size() (the live structure's).
  template <class T>
  void vector_exact(std::vector<T>& v, const std::string& what) {
    const std::uint64_t n = u64();
    if (n != v.size()) {
      fail(what + ": " + std::to_string(n) + " elements stored, " + std::to_string(v.size()) + " expected");
    }
    raw(v.data(), n * sizeof(T));
  }
  // Reads a vector of at most `bound` elements.
  template <class T>
  void vector_bounded(std::vector<T>& v, std::size_t bound, const std::string& what) {
    const std::uint64_t n = u64();
    if (n > bound) fail(what + ": " + std::to_string(n) + " elements stored, at most " + std::to_string(bound) + " allowed");
    v.resize(n);
    raw(v.data(), n * sizeof(T));
  }
  std::vector<std::byte> bytes();
  Counts counts();
  // Fails unless every byte before the checksum was read.
  void finish();
  [[noreturn]] void fail(const std::string& what) const;
  // The same naming the field: "checkpoint <name>: field '<field>': <what>".
  [[noreturn]] void fail(const std::string& field, const std::string& what) const;

 private:
  template <class T>
  T scalar() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  void raw(void* data, std::size_t n);

  std::vector<std::byte> image_;
  std::string name_;
  std::size_t position_ = 0;
  std::size_t end_ = 0;  // start of the checksum
};

}  // namespace ganglion::runtime
