#include "nir_test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <mutex>

namespace ganglion::nir::testing {

const std::filesystem::path& test_files() {
  static const std::filesystem::path folder = std::filesystem::path(GANGLION_BINARY_DIR) / "tests" / "nir_files";
  static std::once_flag once;
  static bool made = false;
  std::call_once(once, [] {
    const std::string command = std::string(GANGLION_PYTHON3) + " " + GANGLION_SOURCE_DIR +
                                "/tests/nir/make_test_files.py " + folder.string();
    made = std::system(command.c_str()) == 0;
  });
  if (!made) {
    ADD_FAILURE() << "tests/nir/make_test_files.py failed: these tests write their NIR files with h5py; "
                     "install python3-h5py and python3-numpy (./run.sh installs them)";
  }
  return folder;
}

}  // namespace ganglion::nir::testing
