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
//   unpack_run_folder(input, dir)  writes the parts of `input` split at each separator, as the files in
//                 that order; missing parts leave their files out, and bytes after the last file are ignored.
//                 A checkpoint part that starts with the checkpoint magic gets its right checksum appended,
//                 so the fuzzer reaches every field behind it, as a forger would; any other part is written
//                 as it is. dir is created, and must be empty.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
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

inline void unpack_run_folder(std::string_view input, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const char* name : kRunFolderFuzzFiles) {
    const std::size_t end = input.find(kRunFolderFuzzSeparator);
    if (end == std::string_view::npos) return;
    std::string bytes(input.substr(0, end));
    input.remove_prefix(end + kRunFolderFuzzSeparator.size());
    if (name == kCheckpointFile && bytes.size() >= sizeof runtime::kCheckpointMagic &&
        std::memcmp(bytes.data(), runtime::kCheckpointMagic, sizeof runtime::kCheckpointMagic) == 0) {
      const std::uint64_t sum = runtime::fnv1a(std::as_bytes(std::span(bytes.data(), bytes.size())));
      char tail[kChecksumBytes];
      std::memcpy(tail, &sum, sizeof sum);
      bytes.append(tail, sizeof tail);
    }
    std::ofstream(dir / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
}

}  // namespace ganglion::fuzz
