#include "runtime/data_directory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "runtime/types.h"

namespace ganglion::runtime {
namespace {

namespace fs = std::filesystem;

// The build tree mirrors the install layout: test programs sit in <build>/tests, the data in
// <build>/share/ganglion (cmake/GanglionData.cmake).
const fs::path kBuildData = (fs::path(GANGLION_BINARY_DIR) / "share" / "ganglion").lexically_normal();

// Sets GANGLION_DATA_DIR for one test and puts back what was there.
class DataDirectoryVariable {
 public:
  explicit DataDirectoryVariable(const char* value) {
    if (const char* old = std::getenv(kDataDirectoryVariable)) saved_ = old;
    if (value != nullptr) {
      setenv(kDataDirectoryVariable, value, 1);
    } else {
      unsetenv(kDataDirectoryVariable);
    }
  }
  ~DataDirectoryVariable() {
    if (saved_) {
      setenv(kDataDirectoryVariable, saved_->c_str(), 1);
    } else {
      unsetenv(kDataDirectoryVariable);
    }
  }
  DataDirectoryVariable(const DataDirectoryVariable&) = delete;
  DataDirectoryVariable& operator=(const DataDirectoryVariable&) = delete;

 private:
  std::optional<std::string> saved_;
};

TEST(DataDirectoryTest, InstalledDataDirectoryIsShareGanglionBesideTheExecutablesFolder) {
  EXPECT_EQ(installed_data_directory(), kBuildData);
}

TEST(DataDirectoryTest, FlagComesBeforeTheEnvironmentWhichComesBeforeTheInstallRelativeFolder) {
  DataDirectoryVariable variable("/from/environment");
  const auto directories = data_directories("/from/flag");
  ASSERT_EQ(directories.size(), 3u);
  EXPECT_EQ(directories[0], fs::path("/from/flag"));
  EXPECT_EQ(directories[1], fs::path("/from/environment"));
  EXPECT_EQ(directories[2], kBuildData);
}

TEST(DataDirectoryTest, EmptyFlagAndEmptyVariableAreSkipped) {
  DataDirectoryVariable variable("");
  const auto directories = data_directories();
  ASSERT_EQ(directories.size(), 1u);
  EXPECT_EQ(directories[0], kBuildData);
}

TEST(DataDirectoryTest, FindsEveryShippedFileInTheBuildTree) {
  DataDirectoryVariable variable(nullptr);
  EXPECT_EQ(find_data_file("profiles/paper.json"), kBuildData / "profiles/paper.json");
  EXPECT_EQ(find_data_file("plots.py"), kBuildData / "plots.py");
  EXPECT_EQ(find_data_file("plot_energy.py"), kBuildData / "plot_energy.py");
  EXPECT_TRUE(fs::is_regular_file(find_data_file("plots.py")));
}

TEST(DataDirectoryTest, EarlierFolderShadowsLaterOnes) {
  const fs::path shadow = fs::path(GANGLION_TEST_DATA_DIR) / "data_directory";
  DataDirectoryVariable variable(nullptr);
  EXPECT_EQ(find_data_file("plots.py", shadow), shadow / "plots.py");
}

TEST(DataDirectoryTest, MissingFileNamesEveryFolderSearched) {
  DataDirectoryVariable variable("/from/environment");
  try {
    find_data_file("no_such_file.txt", "/from/flag");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "shipped data 'no_such_file.txt': field 'path': not found (searched /from/flag, /from/environment, " +
                  kBuildData.string() + "; set --data-dir or GANGLION_DATA_DIR)");
  }
}

}  // namespace
}  // namespace ganglion::runtime
