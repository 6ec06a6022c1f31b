#include "runtime/run_folder.h"

#include <cstdio>
#include <span>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/config_tree.h"

namespace ganglion::runtime {
namespace {

std::string describe(const RunFolderOwner& owner) {
  return owner.program + "'s" + (owner.command.empty() ? std::string() : " (" + owner.command + ")");
}

}  // namespace

std::optional<RunFolderOwner> run_folder_owner(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kOwnerFile;
  std::error_code error;
  if (!std::filesystem::exists(std::filesystem::symlink_status(file, error))) return std::nullopt;
  const ConfigNode tree = read_json_file(file, kRunConfigFileBound);
  ConfigMap map(tree, "", "a run folder's owner {format, program, command}");
  const ConfigNode& format = map.scalar_node("format", std::string("'") + kOwnerFormat + "'");
  if (format.scalar != kOwnerFormat) {
    config_fail(format.location, "format", "is '" + format.scalar + "', not '" + kOwnerFormat + "'");
  }
  return RunFolderOwner{map.text("program"), map.text("command", "")};
}

void check_run_folder_owner(const std::filesystem::path& dir, const std::string& program) {
  const auto owner = run_folder_owner(dir);
  if (owner && owner->program != program) {
    throw RunFolderInUse(dir.string() + ": the folder is " + describe(*owner) + ", not a " + program + " run folder");
  }
}

void open_run_folder(const std::filesystem::path& dir, ExistingFolder existing, bool resumable,
                     const RunFolderOwner& owner) {
  namespace fs = std::filesystem;
  const std::string where = "--out " + dir.string();
  std::error_code error;
  const auto status = fs::status(dir, error);
  if (fs::exists(status) && !fs::is_directory(status)) throw RunFolderInUse(where + ": exists and is not a folder");
  if (fs::is_directory(status) && !fs::is_empty(dir)) {
    std::optional<RunFolderOwner> found;
    try {
      found = run_folder_owner(dir);
    } catch (const ConfigError& e) {
      throw RunFolderInUse(where + ": " + e.what());
    }
    if (found && found->program != owner.program) {
      throw RunFolderInUse(where + ": the folder is " + describe(*found) + "; " + owner.program +
                           " does not write into another program's run folder: choose another --out, or remove "
                           "it yourself");
    }
    if (existing == ExistingFolder::kRefuse) {
      throw RunFolderInUse(where + ": the folder exists and is not empty; give --force to start afresh (removes "
                           "what is in it)" + (resumable ? " or --resume " + dir.string() + " to go on" : std::string()));
    }
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir);
  const nlohmann::json marker = {{"format", kOwnerFormat}, {"program", owner.program}, {"command", owner.command}};
  write_file_atomically(dir / kOwnerFile, marker.dump(2) + "\n");
}

std::string new_run_id(std::string_view text) {
  char id[17];
  std::snprintf(id, sizeof id, "%016llx",
                static_cast<unsigned long long>(fnv1a(std::as_bytes(std::span(text.data(), text.size())))));
  return id;
}

RunIdentity run_identity(nlohmann::json identifying, const std::filesystem::path& file, std::string_view program) {
  if (!identifying.contains("run_id") || !identifying["run_id"].is_string()) {
    throw ConfigError(file.string(), "run_id",
                      "missing: the folder was made by an older " + std::string(program) + "; start a new run");
  }
  RunIdentity identity;
  identity.run_id = identifying["run_id"].get<std::string>();
  identifying.erase("run_id");
  identity.seed = identifying.at("seed").get<std::uint64_t>();
  const std::string text = identifying.dump();
  identity.config_digest = fnv1a(std::as_bytes(std::span(text.data(), text.size())));
  return identity;
}

}  // namespace ganglion::runtime
