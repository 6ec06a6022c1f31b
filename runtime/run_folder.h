// ganglion/runtime/run_folder.h — opening the folder a run writes into (--out), so that it never mixes two runs.
//
// Contract
//   open_run_folder(dir, existing, resumable) creates `dir` (and its parents) when missing. When it exists and holds
//   anything:
//     ExistingFolder::kRefuse   throws RunFolderInUse: "--out DIR: the folder exists and is not empty; give
//                               --force to start afresh (removes what is in it)", with " or --resume DIR to
//                               go on" when the program can resume (programs exit 2 on it);
//     ExistingFolder::kReplace  (--force) removes everything in it, then starts with an empty folder.
//   `dir` naming a file that is not a folder throws RunFolderInUse too. An empty folder is used as it is.
#pragma once

#include <filesystem>

#include "runtime/types.h"

namespace ganglion::runtime {

enum class ExistingFolder { kRefuse, kReplace };

class RunFolderInUse : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

void open_run_folder(const std::filesystem::path& dir, ExistingFolder existing, bool resumable);

}  // namespace ganglion::runtime
