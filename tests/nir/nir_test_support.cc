#include "nir_test_support.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <mutex>

namespace ganglion::nir::testing {
namespace {

namespace fs = std::filesystem;

// What the files were made from: the scripts' modification times. Files made by other scripts are
// made again.
std::string script_stamp() {
  std::string stamp;
  for (const char* script : {"make_test_files.py", "nir_h5.py"}) {
    const fs::path path = fs::path(GANGLION_SOURCE_DIR) / "tests" / "nir" / script;
    stamp += std::to_string(fs::last_write_time(path).time_since_epoch().count()) + "\n";
  }
  return stamp;
}

// ctest runs every test case as its own process, two at a time: one makes the files, under a lock,
// and the others find them made.
bool make_files(const fs::path& folder) {
  fs::create_directories(folder.parent_path());
  const int lock = open((folder.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock < 0 || flock(lock, LOCK_EX) != 0) return false;
  const std::string stamp = script_stamp();
  std::ifstream in(folder / "stamp");
  std::string found, line;
  while (std::getline(in, line)) found += line + "\n";
  bool made = found == stamp;
  if (!made) {
    fs::remove_all(folder);
    const std::string command = std::string(GANGLION_PYTHON3) + " " + GANGLION_SOURCE_DIR +
                                "/tests/nir/make_test_files.py " + folder.string();
    made = std::system(command.c_str()) == 0;
    if (made) std::ofstream(folder / "stamp") << stamp;
  }
  flock(lock, LOCK_UN);
  close(lock);
  return made;
}

}  // namespace

const std::filesystem::path& test_files() {
  static const fs::path folder = fs::path(GANGLION_BINARY_DIR) / "tests" / "nir_files";
  static std::once_flag once;
  static bool made = false;
  std::call_once(once, [] { made = make_files(folder); });
  if (!made) {
    ADD_FAILURE() << "tests/nir/make_test_files.py failed: these tests write their NIR files with h5py; "
                     "install python3-h5py and python3-numpy (./run.sh installs them)";
  }
  return folder;
}

}  // namespace ganglion::nir::testing
