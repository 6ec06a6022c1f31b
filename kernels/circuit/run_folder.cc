#include "kernels/circuit/run_folder.h"

#include <algorithm>
#include <filesystem>

namespace ganglion::circuit {
namespace {

std::string folded(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c); });
  return name;
}

}  // namespace

std::optional<std::string> normal_run_file(std::string_view name) {
  const std::filesystem::path given{std::string(name)};
  if (name.empty() || given.is_absolute() || given.has_root_name() || name.back() == '/') return std::nullopt;
  for (const auto& part : given) {
    if (part == "..") return std::nullopt;
  }
  const std::filesystem::path normal = given.lexically_normal();
  if (normal.empty() || normal == "." || !normal.has_filename() || normal.filename() == ".") return std::nullopt;
  return normal.string();
}

std::string file_name_part(std::string_view text) {
  std::string out(text);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(out[i]);
    const bool safe = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                      c == '-' || c == '+' || (c == '.' && i > 0);
    if (!safe) out[i] = '_';
  }
  return out.empty() ? "_" : out;
}

std::optional<std::string> RunFolderNames::claim_one(const std::string& name, const std::string& owner, bool folder) {
  const auto [it, added] = claims_.try_emplace(folded(name), Claim{owner + " '" + name + "'", folder});
  if (added || (folder && it->second.folder)) return std::nullopt;
  return it->second.owner;
}

std::optional<std::string> RunFolderNames::claim(const std::string& file, const std::string& owner, bool sidecar) {
  for (std::filesystem::path folder = std::filesystem::path(file).parent_path(); !folder.empty();
       folder = folder.parent_path()) {
    if (auto earlier = claim_one(folder.string(), owner + "'s folder", true)) return earlier;
  }
  if (auto earlier = claim_one(file, owner, false)) return earlier;
  if (sidecar) return claim_one(file + ".json", owner + "'s sidecar", false);
  return std::nullopt;
}

}  // namespace ganglion::circuit
