// The inputs of the run-folder resume fuzz target (tests/fuzz/run_folder_resume_fuzz.cc): a hexapod run
// folder packed into one byte string, shared with the apps test that makes the seed corpus from real runs
// (resume_corpus/, ResumeFuzzSeeds in tests/apps).
//
// Contract
//   kRunFolderFuzzFiles  the files a resume reads, in the order they are packed.
//   pack_run_folder(dir)  each file's bytes followed by kRunFolderFuzzSeparator; checkpoint.bin without its
//                 8-byte checksum, which unpack_run_folder puts back. A file missing from dir ends the
//                 input there. Throws std::runtime_error when a file holds the separator (it could not be
//                 unpacked).
//   unpack_run_folder(input, dir, identity_of)  writes the parts of `input` split at each separator, as the
//                 files in that order; missing parts leave their files out, and bytes after the last file are
//                 ignored. A checkpoint part that starts with the checkpoint magic is made to pass the checks a
//                 forger can pass: when identity_of(config.json's bytes) gives the identity that config belongs
//                 to, that identity is stamped into the checkpoint (restamp_identity), so an edited config
//                 reaches the checks behind the run-identity check; then the right checksum is appended, so
//                 every field behind it is reached. Any other part is written as it is. dir is created, and
//                 must be empty.
//   restamp_identity(checkpoint, identity)  replaces the run identity a checkpoint image (without its checksum)
//                 holds after its structure hash; false, and nothing changed, when the image is too short to
//                 hold one.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/checkpoint_format.h"

namespace ganglion::fuzz {

inline constexpr std::array<const char*, 6> kRunFolderFuzzFiles = {"config.json", "status.json", "made_by.json",
                                                                   "checkpoint.bin", "ticks.csv", "spikes.csv"};
inline constexpr std::string_view kRunFolderFuzzSeparator = "\n--ganglion-run-folder-file--\n";
inline constexpr std::string_view kCheckpointFile = "checkpoint.bin";
inline constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);

inline std::string pack_run_folder(const std::filesystem::path& dir) {
  std::string packed;
  for (const char* name : kRunFolderFuzzFiles) {
    std::ifstream in(dir / name, std::ios::binary);
    if (!in) break;
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (name == kCheckpointFile) bytes.resize(bytes.size() >= kChecksumBytes ? bytes.size() - kChecksumBytes : 0);
    if (bytes.find(kRunFolderFuzzSeparator) != std::string::npos) {
      throw std::runtime_error((dir / name).string() + " holds the separator of the packed run folder");
    }
    packed += bytes;
    packed += kRunFolderFuzzSeparator;
  }
  return packed;
}

inline bool restamp_identity(std::string& checkpoint, const runtime::RunIdentity& identity) {
  // magic, u32 version, u64 structure hash; then u64 seed, u64 config digest, u64 length and the run id's bytes
  constexpr std::size_t kIdentityAt = sizeof runtime::kCheckpointMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  constexpr std::size_t kRunIdAt = kIdentityAt + 3 * sizeof(std::uint64_t);
  if (checkpoint.size() < kRunIdAt) return false;
  std::uint64_t run_id_bytes = 0;
  std::memcpy(&run_id_bytes, checkpoint.data() + kRunIdAt - sizeof run_id_bytes, sizeof run_id_bytes);
  if (run_id_bytes > checkpoint.size() - kRunIdAt) return false;
  std::string stamped(checkpoint, 0, kIdentityAt);
  for (const std::uint64_t field : {identity.seed, identity.config_digest, std::uint64_t{identity.run_id.size()}}) {
    stamped.append(reinterpret_cast<const char*>(&field), sizeof field);
  }
  stamped += identity.run_id;
  stamped.append(checkpoint, kRunIdAt + run_id_bytes);
  checkpoint = std::move(stamped);
  return true;
}

inline void unpack_run_folder(
    std::string_view input, const std::filesystem::path& dir,
    const std::function<std::optional<runtime::RunIdentity>(std::string_view config)>& identity_of = {}) {
  std::filesystem::create_directories(dir);
  std::string_view config;
  for (const char* name : kRunFolderFuzzFiles) {
    const std::size_t end = input.find(kRunFolderFuzzSeparator);
    if (end == std::string_view::npos) return;
    std::string bytes(input.substr(0, end));
    if (name == kRunFolderFuzzFiles.front()) config = input.substr(0, end);
    input.remove_prefix(end + kRunFolderFuzzSeparator.size());
    if (name == kCheckpointFile && bytes.size() >= sizeof runtime::kCheckpointMagic &&
        std::memcmp(bytes.data(), runtime::kCheckpointMagic, sizeof runtime::kCheckpointMagic) == 0) {
      if (identity_of) {
        if (const auto identity = identity_of(config)) restamp_identity(bytes, *identity);
      }
      const std::uint64_t sum = runtime::fnv1a(std::as_bytes(std::span(bytes.data(), bytes.size())));
      char tail[kChecksumBytes];
      std::memcpy(tail, &sum, sizeof sum);
      bytes.append(tail, sizeof tail);
    }
    std::ofstream(dir / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
}

}  // namespace ganglion::fuzz
