// The seed corpus of the run-folder resume fuzz target (tests/fuzz/resume_corpus/) is real run folders,
// packed (tests/fuzz/run_folder_fuzz_input.h): this test makes them again with the program and checks that
// the committed seeds are exactly those, and that each one, unpacked, resumes to the end of its run.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app_test_support.h"
#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_run_folder.h"
#include "tests/fuzz/run_folder_fuzz_input.h"
#include "tests/pending_signal_support.h"

namespace ganglion::apps::hexapod {
namespace {
namespace fs = std::filesystem;
using test_support::slurp;

struct Seed {
  std::string name;  // the file in resume_corpus/
  std::string args;  // the learn run that makes its folder
  int signal;        // pending when it starts (it stops after tick 1), or 0: it runs to its end
};

const std::vector<Seed>& seeds() {
  static const std::vector<Seed> list = {
      {"paper_stopped_at_tick_1", "--body paper --rule paper --seed 4 --ticks 12 --checkpoint-every 4", SIGTERM},
      {"quasistatic_stopped_at_tick_1", "--body quasistatic --rule improved --seed 7 --ticks 10 --checkpoint-every 5",
       SIGINT},
      {"paper_finished", "--body paper --rule literal --seed 2 --ticks 6 --checkpoint-every 3", 0},
  };
  return list;
}

TEST(ResumeFuzzSeeds, CommittedSeedsAreThePackedFoldersOfRealRunsAndResume) {
  const fs::path committed = fs::path(GANGLION_SOURCE_DIR) / "tests" / "fuzz" / "resume_corpus";
  for (const Seed& seed : seeds()) {
    SCOPED_TRACE(seed.name);
    const fs::path dir = test_support::fresh_dir("resume-fuzz-seeds", seed.name);
    const std::string learn = "learn " + seed.args + " --quiet --out " + dir.string();
    if (seed.signal == 0) {
      ASSERT_EQ(test_support::run_binary(learn), 0);
    } else {
      const std::string command = std::string(GANGLION_HEXAPOD_BINARY) + " " + learn + " > /dev/null 2>&1";
      ASSERT_EQ(ganglion::test_support::run_with_pending_signal(command, seed.signal), 128 + seed.signal);
    }
    const std::string packed = fuzz::pack_run_folder(dir);
    const fs::path fresh = dir.parent_path() / (seed.name + ".packed");
    std::ofstream(fresh, std::ios::binary) << packed;
    if (!fs::exists(committed / seed.name)) {
      ADD_FAILURE() << "copy " << fresh << " to " << committed;
      continue;
    }
    const std::string seed_bytes = slurp(committed / seed.name);
#if defined(__x86_64__)
    // The seeds hold x86-64's floating-point state; an aarch64 build differs in the last bits of the traces,
    // so there only the resume below is checked.
    EXPECT_EQ(seed_bytes, packed) << "the run folder changed: copy " << fresh << " to " << committed;
#endif
    // As the fuzz target takes it: unpacked into a folder of its own, then resumed.
    const fs::path resumed = dir.parent_path() / (seed.name + "-resumed");
    fuzz::unpack_run_folder(seed_bytes, resumed);
    std::ostringstream out, err;
    ASSERT_EQ(hexapod_main({"learn", "--resume", resumed.string(), "--quiet"}, out, err), 0) << err.str();
    EXPECT_EQ(nlohmann::json::parse(slurp(resumed / "status.json")).at("state"), "finished");
  }
}

// The fuzz target stamps an edited config's identity into the checkpoint, as a forger would: without that, an
// edited config stops at the run-identity check, and the fuzzer would never reach the checks behind it.
TEST(ResumeFuzzSeeds, AnEditedConfigStopsAtTheIdentityCheckUnlessItsIdentityIsStampedIntoTheCheckpoint) {
  const fs::path committed = fs::path(GANGLION_SOURCE_DIR) / "tests" / "fuzz" / "resume_corpus";
  const std::string seed_bytes = slurp(committed / "paper_stopped_at_tick_1");
  const std::size_t config_end = seed_bytes.find(fuzz::kRunFolderFuzzSeparator);
  ASSERT_NE(config_end, std::string::npos);
  nlohmann::json config = nlohmann::json::parse(seed_bytes.substr(0, config_end));
  ASSERT_EQ(config.at("ticks"), 12);
  config["ticks"] = 14;
  const std::string edited = config.dump(2) + seed_bytes.substr(config_end);
  const auto identity_of = [](std::string_view text) -> std::optional<runtime::RunIdentity> {
    return run_identity(nlohmann::json::parse(text), "config.json");
  };
  const fs::path dir = test_support::fresh_dir("resume-fuzz-seeds", "edited-config");

  fuzz::unpack_run_folder(edited, dir / "as-edited");
  std::ostringstream out, err;
  EXPECT_EQ(hexapod_main({"learn", "--resume", (dir / "as-edited").string(), "--quiet"}, out, err), 1);
  EXPECT_NE(err.str().find("field 'config_digest': it belongs to another run"), std::string::npos) << err.str();

  fuzz::unpack_run_folder(edited, dir / "restamped", identity_of);
  std::ostringstream out2, err2;
  ASSERT_EQ(hexapod_main({"learn", "--resume", (dir / "restamped").string(), "--quiet"}, out2, err2), 0) << err2.str();
  const nlohmann::json status = nlohmann::json::parse(slurp(dir / "restamped" / "status.json"));
  EXPECT_EQ(status.at("state"), "finished");
  EXPECT_EQ(status.at("tick"), 14);
}

TEST(ResumeFuzzSeeds, RestampingReplacesOnlyTheIdentityAndRefusesAnImageTooShortToHoldOne) {
  std::string image(runtime::kCheckpointMagic, sizeof runtime::kCheckpointMagic);
  image += std::string(4 + 8, 'v');  // version and structure hash
  const std::uint64_t old_fields[] = {7, 99, 3};
  image.append(reinterpret_cast<const char*>(old_fields), sizeof old_fields);
  image += "abc";
  image += "TAIL";
  std::string stamped = image;
  ASSERT_TRUE(fuzz::restamp_identity(stamped, runtime::RunIdentity{5, 42, "run-x"}));
  std::string expected(image, 0, 20);
  const std::uint64_t new_fields[] = {5, 42, 5};
  expected.append(reinterpret_cast<const char*>(new_fields), sizeof new_fields);
  expected += "run-xTAIL";
  EXPECT_EQ(stamped, expected);

  std::string short_image = image.substr(0, 40);
  EXPECT_FALSE(fuzz::restamp_identity(short_image, runtime::RunIdentity{5, 42, "run-x"}));
  EXPECT_EQ(short_image, image.substr(0, 40));
  std::string lying = image.substr(0, 44);  // says the run id has 3 bytes, and holds none
  EXPECT_FALSE(fuzz::restamp_identity(lying, runtime::RunIdentity{5, 42, "run-x"}));
}

}  // namespace
}  // namespace ganglion::apps::hexapod
