// The run folder as a contract (kernels/circuit/run_folder.h, docs/reliability.md): every file a circuit's
// recorders write resolves inside the folder, whatever the group names say, and collisions are refused
// when the circuit loads, before anything runs.
#include "kernels/circuit/run_folder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "kernels/builtin_registry.h"
#include "kernels/circuit/circuit.h"
#include "runtime/run_folder.h"
#include "circuit_test_support.h"

namespace ganglion {
namespace {

namespace fs = std::filesystem;

TEST(RunFolderNames, NormalFormResolvesDotsAndRefusesWhatLeavesTheFolder) {
  EXPECT_EQ(circuit::normal_run_file("./a.csv"), "a.csv");
  EXPECT_EQ(circuit::normal_run_file("sub/./c.csv"), "sub/c.csv");
  for (const char* bad : {"", ".", "./", "sub/", "/abs.csv", "../x.csv", "a/../../x.csv", "a/..", "sub/b/../c.csv"}) {
    EXPECT_EQ(circuit::normal_run_file(bad), std::nullopt) << bad;
  }
}

TEST(RunFolderNames, GroupNamesBecomeOneSafeFileNameComponent) {
  EXPECT_EQ(circuit::file_name_part("../../escape"), "_._.._escape");
  EXPECT_EQ(circuit::file_name_part("/any/path"), "_any_path");
  EXPECT_EQ(circuit::file_name_part("exc-1.b+c"), "exc-1.b+c");
  EXPECT_EQ(circuit::file_name_part(".hidden"), "_hidden");
  EXPECT_EQ(circuit::file_name_part(""), "_");
}

TEST(RunFolderNames, CollisionsAreFoundAcrossCaseSidecarsAndFolders) {
  circuit::RunFolderNames names;
  EXPECT_EQ(names.claim("config.json", "ganglion-run", false), std::nullopt);
  EXPECT_EQ(names.claim("a.csv", "recorders[0].file", true), std::nullopt);
  EXPECT_EQ(names.claim("A.CSV", "recorders[1].file", true), "recorders[0].file 'a.csv'");
  EXPECT_EQ(names.claim("a.csv.json", "recorders[2].file", true), "recorders[0].file's sidecar 'a.csv.json'");
  EXPECT_EQ(names.claim("Config.json", "recorders[3].file", true), "ganglion-run 'config.json'");
  EXPECT_EQ(names.claim("sub/x.csv", "recorders[4].file", true), std::nullopt);
  EXPECT_EQ(names.claim("sub/y.csv", "recorders[5].file", true), std::nullopt);
  EXPECT_EQ(names.claim("sub", "recorders[6].file", true), "recorders[4].file's folder 'sub'");
  EXPECT_EQ(names.claim("a.csv/z.csv", "recorders[7].file", true), "recorders[0].file 'a.csv'");
}

std::string load_error(const std::string& recorders, std::vector<std::string> reserved = {}) {
  return testing::circuit_error(
      "format: ganglion-circuit/1\ngroups:\n  - {name: a, model: paper_lif, size: 2}\nrecorders:\n" + recorders,
      std::move(reserved));
}

const std::string kSameFile = " (names in the run folder are compared after resolving './' and without case)";

TEST(RunFolderContract, DotSlashCaseAndSidecarCollisionsAreRefusedWhenTheCircuitLoads) {
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: a.csv}\n  - {kind: spikes, group: a, file: ./a.csv}\n"),
            "c.yaml:6:36: field 'recorders[1].file': 'a.csv' or its sidecar 'a.csv.json' is the same file as "
            "recorders[0].file 'a.csv'" + kSameFile);
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: a.csv}\n  - {kind: spikes, group: a, file: A.csv}\n"),
            "c.yaml:6:36: field 'recorders[1].file': 'A.csv' or its sidecar 'A.csv.json' is the same file as "
            "recorders[0].file 'a.csv'" + kSameFile);
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: a.csv}\n  - {kind: spikes, group: a, file: a.csv.json}\n"),
            "c.yaml:6:36: field 'recorders[1].file': 'a.csv.json' or its sidecar 'a.csv.json.json' is the same file "
            "as recorders[0].file's sidecar 'a.csv.json'" + kSameFile);
}

TEST(RunFolderContract, RecordersMayNotWriteTheRunnersOwnFilesOrTheFolderItself) {
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: config.json}\n", {"config.json", "energy.json"}),
            "c.yaml:5:36: field 'recorders[0].file': 'config.json' or its sidecar 'config.json.json' is the same "
            "file as the runner's own file 'config.json'" + kSameFile);
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: energy}\n", {"config.json", "energy.json"}),
            "c.yaml:5:36: field 'recorders[0].file': 'energy' or its sidecar 'energy.json' is the same file as the "
            "runner's own file 'energy.json'" + kSameFile);
  EXPECT_EQ(load_error("  - {kind: spikes, group: a, file: .}\n"),
            "c.yaml:5:36: field 'recorders[0].file': expected a relative file name inside the run folder, got '.'");
  EXPECT_EQ(load_error("  - {kind: spikes, group: a}\n  - {kind: spikes, group: a}\n"),
            "c.yaml:6:5: field 'recorders[1].file': 'a_spikes.csv' or its sidecar 'a_spikes.csv.json' is the same "
            "file as recorders[0].file 'a_spikes.csv'" + kSameFile);
}

#ifdef GANGLION_RUN_BINARY
// Every file under `dir`, relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), dir).string());
  }
  return files;
}

TEST(RunFolderContract, GroupsNamedLikePathsWriteOnlyInsideTheRunFolder) {
  const fs::path root = fs::temp_directory_path() / ("ganglion-run-folder-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path out = root / "a" / "b" / "run";
  fs::create_directories(root / "a" / "b");
  {
    std::ofstream(root / "hostile.yaml") << "format: ganglion-circuit/1\n"
                                            "groups:\n"
                                            "  - {name: ../../escape, model: poisson_source, size: 2, params: {probability: 0.5}}\n"
                                            "  - {name: /tmp/abs, model: paper_lif, size: 2}\n"
                                            "recorders:\n"
                                            "  - {kind: spikes, group: ../../escape}\n"
                                            "  - {kind: state, group: /tmp/abs, field: v, neurons: [0]}\n";
  }
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + (root / "hostile.yaml").string() +
                              " --ticks 5 --quiet --out " + out.string() + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(files_under(out), (std::set<std::string>{"_._.._escape_spikes.csv", "_._.._escape_spikes.csv.json",
                                                     "_tmp_abs_v.csv", "_tmp_abs_v.csv.json", "config.json",
                                                     "energy.json", "made_by.json"}));
  EXPECT_EQ(files_under(root), (std::set<std::string>{"hostile.yaml", "a/b/run/_._.._escape_spikes.csv",
                                                      "a/b/run/_._.._escape_spikes.csv.json", "a/b/run/_tmp_abs_v.csv",
                                                      "a/b/run/_tmp_abs_v.csv.json", "a/b/run/config.json",
                                                      "a/b/run/energy.json", "a/b/run/made_by.json"}));
  fs::remove_all(root);
}

TEST(RunFolderContract, ARecorderCollisionFailsBeforeTheRunWritesAnything) {
  const fs::path root = fs::temp_directory_path() / ("ganglion-run-collision-" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  std::ofstream(root / "c.yaml") << "format: ganglion-circuit/1\n"
                                    "groups:\n  - {name: a, model: paper_lif, size: 2}\n"
                                    "recorders:\n  - {kind: spikes, group: a, file: energy.json}\n";
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + (root / "c.yaml").string() +
                              " --ticks 1000000 --quiet --out " + (root / "run").string() + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_FALSE(fs::exists(root / "run"));
  fs::remove_all(root);
}

TEST(RunFolderContract, AHexapodRunFolderIsNotReplacedByGanglionRunEvenWithForce) {
  const fs::path root = fs::temp_directory_path() / ("ganglion-run-owner-" + std::to_string(::getpid()));
  fs::remove_all(root);
  runtime::open_run_folder(root / "learn", runtime::ExistingFolder::kRefuse, true, {"ganglion-hexapod", "learn"});
  std::ofstream(root / "learn" / "config.json") << "{\"rule\": \"improved\"}\n";
  std::ofstream(root / "c.yaml") << "format: ganglion-circuit/1\ngroups:\n  - {name: a, model: paper_lif, size: 2}\n";
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + (root / "c.yaml").string() +
                              " --ticks 5 --quiet --force --out " + (root / "learn").string() + " 2> " +
                              (root / "err.txt").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ostringstream err;
  err << std::ifstream(root / "err.txt").rdbuf();
  EXPECT_EQ(err.str(), "ganglion-run: --out " + (root / "learn").string() +
                           ": the folder is ganglion-hexapod's (learn); ganglion-run does not write into another "
                           "program's run folder: choose another --out, or remove it yourself\n");
  std::ostringstream config;
  config << std::ifstream(root / "learn" / "config.json").rdbuf();
  EXPECT_EQ(config.str(), "{\"rule\": \"improved\"}\n");
  fs::remove_all(root);
}
#endif

}  // namespace
}  // namespace ganglion
