#include "runtime/run_folder.h"

#include <string>
#include <system_error>

namespace ganglion::runtime {

void open_run_folder(const std::filesystem::path& dir, ExistingFolder existing, bool resumable) {
  namespace fs = std::filesystem;
  const std::string where = "--out " + dir.string();
  std::error_code error;
  const auto status = fs::status(dir, error);
  if (fs::exists(status) && !fs::is_directory(status)) throw RunFolderInUse(where + ": exists and is not a folder");
  if (fs::is_directory(status) && !fs::is_empty(dir)) {
    if (existing == ExistingFolder::kRefuse) {
      throw RunFolderInUse(where + ": the folder exists and is not empty; give --force to start afresh (removes "
                           "what is in it)" + (resumable ? " or --resume " + dir.string() + " to go on" : std::string()));
    }
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir);
}

}  // namespace ganglion::runtime
