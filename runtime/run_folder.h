// ganglion/runtime/run_folder.h — opening the folder a run writes into (--out), so that it never mixes two runs
// or two programs.
//
// Contract
//   open_run_folder(dir, existing, resumable, owner) creates `dir` (and its parents) when missing, and records
//   which program made it in `dir/made_by.json` (kOwnerFile):
//     {"format": "ganglion-run-folder/1", "program": "ganglion-run", "command": "circuit"}
//   When `dir` exists and holds anything:
//     made by another program   throws RunFolderInUse, also with --force: "--out DIR: the folder is
//                               ganglion-hexapod's (learn); ganglion-run does not write into another
//                               program's run folder: choose another --out, or remove it yourself";
//     ExistingFolder::kRefuse   throws RunFolderInUse: "--out DIR: the folder exists and is not empty; give
//                               --force to start afresh (removes what is in it)", with " or --resume DIR to
//                               go on" when the program can resume (programs exit 2 on it);
//     ExistingFolder::kReplace  (--force) removes everything in it, then starts with an empty folder.
//   A folder without made_by.json (a plain folder) is treated as the program's own. `dir` naming a file that
//   is not a folder throws RunFolderInUse too. An empty folder is used as it is.
//   check_run_folder_owner(dir, program) is for a resume: it throws RunFolderInUse "DIR: the folder is
//   ganglion-run's (circuit), not a ganglion-hexapod run folder" when made_by.json names another program, or
//   when made_by.json is unreadable or malformed: a ConfigError at FILE:LINE:COL naming the field
//   ("made_by.json:3:14: field 'program': expected a string, found a list"). The file is read with
//   read_json_file (runtime/config_tree.h) within kRunConfigFileBound.
//   new_run_id(text) is a run folder's run_id: the 16 hex digits of fnv1a(text), where `text` is what the run
//   is (its configuration), with no time and no path, so the same command gives the same id.
//   run_identity(identifying, file, program) is what the folder's checkpoints must carry
//   (runtime/checkpoint_format.h): `identifying` is the run's configuration as a JSON object with its "seed"
//   and "run_id"; the identity is that seed, the fnv1a of the object's compact dump without run_id, and the
//   run_id. An object without a string run_id is a ConfigError naming `file` and the field: "missing: the
//   folder was made by an older PROGRAM; start a new run".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "runtime/checkpoint_format.h"
#include "runtime/types.h"

namespace ganglion::runtime {

enum class ExistingFolder { kRefuse, kReplace };

class RunFolderInUse : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

struct RunFolderOwner {
  std::string program;  // "ganglion-run", "ganglion-hexapod"
  std::string command;  // what the program was asked to do: "circuit", "nir", "learn", "walk", "sweep"
};

inline constexpr const char* kOwnerFile = "made_by.json";
inline constexpr const char* kOwnerFormat = "ganglion-run-folder/1";

void open_run_folder(const std::filesystem::path& dir, ExistingFolder existing, bool resumable,
                     const RunFolderOwner& owner);
// The folder's recorded owner; nullopt when it has no made_by.json.
std::optional<RunFolderOwner> run_folder_owner(const std::filesystem::path& dir);
void check_run_folder_owner(const std::filesystem::path& dir, const std::string& program);

std::string new_run_id(std::string_view text);
RunIdentity run_identity(nlohmann::json identifying, const std::filesystem::path& file, std::string_view program);

}  // namespace ganglion::runtime
