// ganglion/runtime/atomic_file.h — files that are either wholly old or wholly new.
//
// write_file_atomically writes to "<path>.tmp-<pid>" in the same folder, fsyncs it, renames it over
// `path` and fsyncs the folder, so a crash or kill at any point leaves the previous file intact.
// Errors throw std::runtime_error naming the path and the failed call (with errno's text).
// remove_stale_temporaries(dir) deletes the "<name>.tmp-<pid>" files in `dir` (not below it) whose process
// is gone, as a killed writer leaves them, and returns their paths in name order; a missing folder has none.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

namespace ganglion::runtime {

void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);
std::vector<std::filesystem::path> remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace ganglion::runtime
