// ganglion/runtime/bounded_file.h — reading a file that someone else may have made (docs/reliability.md).
//
// Contract
//   read_bounded_file(path, bound) returns the whole content of `path` when it is a regular file of at most
//   bound.max_bytes bytes. The file is opened with O_NONBLOCK and checked with fstat on the open descriptor,
//   so a FIFO, a device (/dev/zero), a socket or a directory is refused at once, never read or waited on,
//   and a file that grows while it is read is refused at the cap. Each refusal is a ConfigError whose
//   message starts with the path and names the kind of file and the limit:
//     "<path>: cannot read checkpoint: is a FIFO, not a regular file"
//     "<path>: cannot read energy profile: 5242880 bytes, over the limit of 1048576 bytes"
//   parse_bounded_json(text, name, max_depth) parses JSON with nlohmann's parser callback, refusing a
//   document nested deeper than max_depth before it is built ("<name>: JSON nested deeper than 64 levels").
//   A syntax error is a ConfigError "<name>: <parser message>".
// The bounds of each kind are below; docs/reliability.md lists them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ganglion::runtime {

struct FileBound {
  std::string_view kind;    // what the file is, for messages ("checkpoint")
  std::uint64_t max_bytes;  // largest accepted size
};

inline constexpr FileBound kCheckpointFileBound{"checkpoint", std::uint64_t{1} << 30};
inline constexpr FileBound kEnergyProfileFileBound{"energy profile", std::uint64_t{1} << 20};
inline constexpr FileBound kWeightsFileBound{"weights file", std::uint64_t{1} << 20};
inline constexpr FileBound kRunConfigFileBound{"run configuration", std::uint64_t{16} << 20};
inline constexpr FileBound kRunDataFileBound{"run folder file", std::uint64_t{1} << 30};
inline constexpr std::uint32_t kMaxJsonDepth = 64;

std::string read_bounded_file(const std::filesystem::path& path, const FileBound& bound);
std::vector<std::byte> read_bounded_bytes(const std::filesystem::path& path, const FileBound& bound);

nlohmann::json parse_bounded_json(std::string_view text, const std::string& name,
                                  std::uint32_t max_depth = kMaxJsonDepth);
// nlohmann::json's message without its "[json.exception.out_of_range.403] " prefix, for messages people
// read: "key 'state' not found", "type must be string, but is number".
std::string json_error_text(const nlohmann::json::exception& error);
// read_bounded_file, then parse_bounded_json with the path as the name.
nlohmann::json read_bounded_json(const std::filesystem::path& path, const FileBound& bound,
                                 std::uint32_t max_depth = kMaxJsonDepth);

}  // namespace ganglion::runtime
