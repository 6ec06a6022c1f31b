// Opening a run folder (runtime/run_folder.h): the folder records the program that made it, and no other
// program writes into it or resumes it.
#include "runtime/run_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ganglion::runtime {
namespace {

namespace fs = std::filesystem;

class RunFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ganglion-owner-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string slurp(const fs::path& file) {
    std::ostringstream text;
    text << std::ifstream(file).rdbuf();
    return text.str();
  }
  std::string open_error(ExistingFolder existing, const RunFolderOwner& owner) {
    try {
      open_run_folder(dir_, existing, false, owner);
    } catch (const RunFolderInUse& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(RunFolder, AFreshFolderRecordsTheProgramThatMadeIt) {
  open_run_folder(dir_ / "run", ExistingFolder::kRefuse, false, {"ganglion-run", "circuit"});
  EXPECT_EQ(slurp(dir_ / "run" / kOwnerFile),
            "{\n  \"command\": \"circuit\",\n  \"format\": \"ganglion-run-folder/1\",\n  \"program\": \"ganglion-run\"\n}\n");
  const auto owner = run_folder_owner(dir_ / "run");
  ASSERT_TRUE(owner.has_value());
  EXPECT_EQ(owner->program, "ganglion-run");
  EXPECT_EQ(owner->command, "circuit");
}

TEST_F(RunFolder, AnotherProgramsFolderIsRefusedEvenWithForceAndLeftAlone) {
  open_run_folder(dir_, ExistingFolder::kRefuse, true, {"ganglion-hexapod", "learn"});
  std::ofstream(dir_ / "config.json") << "{\"rule\": \"improved\"}\n";
  const std::string expected = "--out " + dir_.string() +
                               ": the folder is ganglion-hexapod's (learn); ganglion-run does not write into another "
                               "program's run folder: choose another --out, or remove it yourself";
  EXPECT_EQ(open_error(ExistingFolder::kReplace, {"ganglion-run", "circuit"}), expected);
  EXPECT_EQ(open_error(ExistingFolder::kRefuse, {"ganglion-run", "circuit"}), expected);
  EXPECT_EQ(slurp(dir_ / "config.json"), "{\"rule\": \"improved\"}\n");
  EXPECT_EQ(run_folder_owner(dir_)->program, "ganglion-hexapod");
}

TEST_F(RunFolder, TheSameProgramReplacesItsOwnFolderWithForceOnly) {
  open_run_folder(dir_, ExistingFolder::kRefuse, false, {"ganglion-run", "circuit"});
  std::ofstream(dir_ / "old.csv") << "old";
  EXPECT_EQ(open_error(ExistingFolder::kRefuse, {"ganglion-run", "nir"}),
            "--out " + dir_.string() +
                ": the folder exists and is not empty; give --force to start afresh (removes what is in it)");
  EXPECT_EQ(open_error(ExistingFolder::kReplace, {"ganglion-run", "nir"}), "");
  EXPECT_FALSE(fs::exists(dir_ / "old.csv"));
  EXPECT_EQ(run_folder_owner(dir_)->command, "nir");
}

TEST_F(RunFolder, AFolderWithoutAnOwnerFileIsThePrograms) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "notes.txt") << "mine";
  EXPECT_NO_THROW(check_run_folder_owner(dir_, "ganglion-hexapod"));
  EXPECT_FALSE(run_folder_owner(dir_).has_value());
  EXPECT_EQ(open_error(ExistingFolder::kReplace, {"ganglion-hexapod", "walk"}), "");
  EXPECT_FALSE(fs::exists(dir_ / "notes.txt"));
}

TEST_F(RunFolder, AResumeOfAnotherProgramsFolderIsRefusedNamingTheOwner) {
  open_run_folder(dir_, ExistingFolder::kRefuse, false, {"ganglion-run", "nir"});
  try {
    check_run_folder_owner(dir_, "ganglion-hexapod");
    FAIL() << "a ganglion-run folder was accepted";
  } catch (const RunFolderInUse& e) {
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": the folder is ganglion-run's (nir), not a ganglion-hexapod run folder");
  }
  EXPECT_NO_THROW(check_run_folder_owner(dir_, "ganglion-run"));
}

TEST_F(RunFolder, AMalformedOwnerFileIsNamedAndNothingIsRemoved) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / kOwnerFile) << "{\"format\": \"ganglion-run-folder/1\"}";
  std::ofstream(dir_ / "ticks.csv") << "tick\n";
  EXPECT_EQ(open_error(ExistingFolder::kReplace, {"ganglion-hexapod", "learn"}),
            "--out " + dir_.string() + ": " + (dir_ / kOwnerFile).string() +
                ":1:1: field 'program': is required (a string)");
  EXPECT_TRUE(fs::exists(dir_ / "ticks.csv"));
  std::ofstream(dir_ / kOwnerFile) << "{\"format\": \"something-else/2\", \"program\": \"x\"}";
  try {
    check_run_folder_owner(dir_, "ganglion-hexapod");
    FAIL() << "a foreign format was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir_ / kOwnerFile).string() + ":1:12: field 'format': is 'something-else/2', not 'ganglion-run-folder/1'");
  }
}

TEST_F(RunFolder, AMistypedOrCutShortOwnerFileIsNamedWithItsLineAndField) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / kOwnerFile) << "{\n  \"format\": \"ganglion-run-folder/1\",\n  \"program\": [\"ganglion-run\"]\n}\n";
  try {
    check_run_folder_owner(dir_, "ganglion-run");
    FAIL() << "a list as the program was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / kOwnerFile).string() + ":3:14: field 'program': expected a string, found a list");
  }
  std::ofstream(dir_ / kOwnerFile) << "{\n  \"format\": \"ganglion-run-folder/1\",\n  \"program\": \"ganglion-run\"\n";
  try {
    check_run_folder_owner(dir_, "ganglion-run");
    FAIL() << "a file cut short was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / kOwnerFile).string() +
                                         ":4:1: field '(document)': syntax error while parsing object - unexpected "
                                         "end of input; expected '}'");
  }
}

}  // namespace
}  // namespace ganglion::runtime
