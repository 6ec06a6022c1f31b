#include "runtime/data_directory.h"

#include <cstdlib>
#include <system_error>

#include "runtime/types.h"

namespace ganglion::runtime {

std::filesystem::path installed_data_directory() {
  std::error_code error;
  const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error || executable.empty()) return {};
  return (executable.parent_path() / ".." / "share" / "ganglion").lexically_normal();
}

std::vector<std::filesystem::path> data_directories(const std::filesystem::path& flag) {
  std::vector<std::filesystem::path> directories;
  if (!flag.empty()) directories.push_back(flag);
  if (const char* variable = std::getenv(kDataDirectoryVariable); variable != nullptr && *variable != '\0') {
    directories.emplace_back(variable);
  }
  if (auto installed = installed_data_directory(); !installed.empty()) directories.push_back(std::move(installed));
  return directories;
}

std::filesystem::path find_data_file(std::string_view relative, const std::filesystem::path& flag) {
  const auto directories = data_directories(flag);
  std::string searched;
  for (const auto& directory : directories) {
    const auto candidate = directory / relative;
    std::error_code error;
    if (std::filesystem::exists(candidate, error)) return candidate;
    searched += (searched.empty() ? "" : ", ") + directory.string();
  }
  throw ConfigError("shipped data '" + std::string(relative) + "'", "path",
                    "not found (searched " + (searched.empty() ? std::string("nothing") : searched) +
                        "; set --data-dir or " + kDataDirectoryVariable + ")");
}

}  // namespace ganglion::runtime
