// The bounded reader (runtime/bounded_file.h): regular files only, a size cap per kind, a JSON depth cap;
// the located readers (runtime/config_tree.h) that read through it.
#include "runtime/bounded_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runtime/config_tree.h"
#include "runtime/energy_profile.h"
#include "runtime/types.h"

namespace ganglion {
namespace {

namespace fs = std::filesystem;

class BoundedFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ganglion_bounded_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  static std::string error_of(const auto& action) {
    try {
      action();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  fs::path dir_;
};

constexpr runtime::FileBound kTiny{"test file", 10};

TEST_F(BoundedFile, ReadsARegularFileWithinItsCap) {
  EXPECT_EQ(runtime::read_bounded_file(write("a.txt", "0123456789"), kTiny), "0123456789");
  EXPECT_EQ(runtime::read_bounded_file(write("empty.txt", ""), kTiny), "");
}

TEST_F(BoundedFile, RefusesAFileOverItsCapNamingTheLimit) {
  const fs::path big = write("big.txt", "01234567890");
  EXPECT_EQ(error_of([&] { runtime::read_bounded_file(big, kTiny); }),
            big.string() + ": cannot read test file: 11 bytes, over the limit of 10 bytes");
}

TEST_F(BoundedFile, RefusesDevicesFifosAndDirectoriesWithoutBlocking) {
  EXPECT_EQ(error_of([&] { runtime::read_bounded_file("/dev/zero", kTiny); }),
            "/dev/zero: cannot read test file: is a character device, not a regular file");
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { runtime::read_bounded_file(fifo, kTiny); }),
            fifo.string() + ": cannot read test file: is a FIFO, not a regular file");
  EXPECT_EQ(error_of([&] { runtime::read_bounded_file(dir_, kTiny); }),
            dir_.string() + ": cannot read test file: is a directory, not a regular file");
  EXPECT_EQ(error_of([&] { runtime::read_bounded_file(dir_ / "missing", kTiny); }),
            (dir_ / "missing").string() + ": cannot read test file: No such file or directory");
}

TEST_F(BoundedFile, RefusesJsonNestedPastTheCapBeforeBuildingIt) {
  EXPECT_EQ(runtime::parse_bounded_json("[[[1]]]", "doc", 3), nlohmann::json::parse("[[[1]]]"));
  EXPECT_EQ(error_of([] { runtime::parse_bounded_json("[[[[1]]]]", "doc", 3); }), "doc: JSON nested deeper than 3 levels");
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  EXPECT_EQ(error_of([&] { runtime::parse_bounded_json(deep, "deep.json"); }), "deep.json: JSON nested deeper than 64 levels");
  EXPECT_EQ(error_of([] { runtime::parse_bounded_json("{\"a\": }", "bad.json"); }),
            "bad.json: parse error at line 1, column 7: syntax error while parsing value - unexpected '}'; expected "
            "'[', '{', or a literal");
}

TEST_F(BoundedFile, EnergyProfileLoaderRefusesDevicesAndDeepNesting) {
  EXPECT_EQ(error_of([] { runtime::load_energy_profile("/dev/zero"); }),
            "/dev/zero: cannot read energy profile: is a character device, not a regular file");
  const fs::path deep = write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  std::string field;
  for (int i = 0; i < 65; ++i) field += "[0]";
  EXPECT_EQ(error_of([&] { runtime::load_energy_profile(deep); }),
            deep.string() + ":1:66: field '" + field + "': nested deeper than 64 levels");
}

TEST_F(BoundedFile, LocatedReadersRefuseOversizedFilesAndFifos) {
  const fs::path big = write("big.yaml", "a: 0123456789\n");
  EXPECT_EQ(error_of([&] { runtime::read_yaml_file(big, kTiny); }),
            big.string() + ": cannot read test file: 14 bytes, over the limit of 10 bytes");
  const fs::path small = write("small.json", "{\"a\": 1}");
  EXPECT_EQ(runtime::read_json_file(small, kTiny).entries[0].second.location.to_string(), small.string() + ":1:7");
  const fs::path fifo = dir_ / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { runtime::read_yaml_file(fifo, kTiny); }),
            fifo.string() + ": cannot read test file: is a FIFO, not a regular file");
}

}  // namespace
}  // namespace ganglion
