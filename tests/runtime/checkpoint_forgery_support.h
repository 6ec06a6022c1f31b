// Forging checkpoints for tests: what a forger can do to a checkpoint file while keeping its checksum valid.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <span>
#include <vector>

#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/checkpoint_format.h"

namespace ganglion::testing {

inline std::vector<std::byte> read_checkpoint_image(const std::filesystem::path& file) {
  return runtime::read_bounded_bytes(file, runtime::kCheckpointFileBound);
}

// `bytes` (a checkpoint without its checksum) with the right checksum appended.
inline std::vector<std::byte> with_checksum(std::vector<std::byte> bytes) {
  const std::uint64_t sum = runtime::fnv1a(bytes);
  const auto* p = reinterpret_cast<const std::byte*>(&sum);
  bytes.insert(bytes.end(), p, p + sizeof sum);
  return bytes;
}

// Overwrites the checkpoint's bytes at `offset` with `value` and rewrites its checksum.
template <class T>
void forge_checkpoint(const std::filesystem::path& file, std::size_t offset, T value) {
  std::vector<std::byte> bytes = read_checkpoint_image(file);
  ASSERT_LE(offset + sizeof value + 8, bytes.size());
  std::memcpy(bytes.data() + offset, &value, sizeof value);
  bytes.resize(bytes.size() - 8);
  runtime::write_file_atomically(file, with_checksum(std::move(bytes)));
}

// The offset of the first occurrence of `needle` in the checkpoint file.
inline std::size_t find_in_checkpoint(const std::filesystem::path& file, std::span<const std::byte> needle) {
  const std::vector<std::byte> bytes = read_checkpoint_image(file);
  const auto it = std::search(bytes.begin(), bytes.end(), needle.begin(), needle.end());
  EXPECT_NE(it, bytes.end());
  return static_cast<std::size_t>(it - bytes.begin());
}

}  // namespace ganglion::testing
