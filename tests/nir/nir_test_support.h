// Test support for the NIR suite: the files tests/nir/make_test_files.py writes with h5py, made once
// per test binary in the build folder. Fails the test clearly when python3, h5py or numpy is missing.
#pragma once

#include <filesystem>
#include <string>

namespace ganglion::nir::testing {

// The folder holding the generated files; makes them on first use.
const std::filesystem::path& test_files();
inline std::filesystem::path test_file(const std::string& name) { return test_files() / name; }

}  // namespace ganglion::nir::testing
