// Checkpoints saved across ranks (runtime/simulator.h, "Ranks"): a manifest that is forged, or names parts
// that are missing, damaged or of another save, is a ConfigError naming the file and the field, on every
// rank of the job, and never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "local_ranks_support.h"
#include "runtime/atomic_file.h"
#include "runtime/bounded_file.h"
#include "runtime/checkpoint_format.h"
#include "runtime/simulator.h"

namespace ganglion {
namespace {

namespace fs = std::filesystem;
using testing::LocalJob;
using testing::make_static_network;

constexpr int kRanks = 2;  // 9 cores: rank 0 holds [0, 4), rank 1 [4, 9)

// A manifest's fields, read and written in its byte format (runtime/checkpoint_format.h, kCheckpointManifest).
struct Manifest {
  std::uint64_t structure = 0;
  runtime::RunIdentity identity;
  std::int64_t tick = 0;
  std::uint8_t pending = 0;
  std::uint64_t barriers = 0;
  std::vector<double> modulators;
  std::uint64_t generation = 0;
  struct Part {
    std::string file;
    std::uint64_t first = 0, end = 0, checksum = 0;
  };
  std::vector<Part> parts;
  std::int64_t ingress_tick = 0;
  std::vector<std::uint64_t> sequences;
  std::vector<std::byte> user;

  static Manifest read(const fs::path& path) {
    runtime::CheckpointReader in(runtime::read_bounded_bytes(path, runtime::kCheckpointFileBound), path.string(),
                                 runtime::kCheckpointManifest);
    Manifest m;
    m.structure = in.u64();
    m.identity.seed = in.u64();
    m.identity.config_digest = in.u64();
    m.identity.run_id = in.string();
    m.tick = in.i64();
    m.pending = in.u8();
    m.barriers = in.u64();
    in.vector_bounded(m.modulators, 16, "modulators");
    m.generation = in.u64();
    m.parts.resize(in.u64());
    for (Part& part : m.parts) {
      part.file = in.string();
      part.first = in.u64();
      part.end = in.u64();
      part.checksum = in.u64();
    }
    m.ingress_tick = in.i64();
    in.vector_bounded(m.sequences, 16, "sequences");
    m.user = in.bytes();
    in.finish();
    return m;
  }
  // `ranks` stands for the part count the manifest states (parts.size() unless forged).
  std::vector<std::byte> image(std::uint64_t ranks) const {
    runtime::CheckpointWriter out(runtime::kCheckpointManifest);
    out.u64(structure);
    out.u64(identity.seed);
    out.u64(identity.config_digest);
    out.string(identity.run_id);
    out.i64(tick);
    out.u8(pending);
    out.u64(barriers);
    out.vector(modulators);
    out.u64(generation);
    out.u64(ranks);
    for (const Part& part : parts) {
      out.string(part.file);
      out.u64(part.first);
      out.u64(part.end);
      out.u64(part.checksum);
    }
    out.i64(ingress_tick);
    out.vector(sequences);
    out.bytes(user);
    return out.finish();
  }
  void write(const fs::path& path) const { runtime::write_file_atomically(path, image(parts.size())); }
};

class RankCheckpointValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("ganglion_rank_ckpt_validation_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = dir_ / "state.ckpt";
    save(path_, 60);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `ticks` ticks on kRanks ranks and saves at `path`.
  static void save(const fs::path& path, Tick ticks) {
    on_ranks(kRanks, [&](runtime::Simulator& sim) {
      sim.run(ticks);
      sim.save_checkpoint(path, {}, {});
      return std::string();
    });
  }
  // Runs `body` with a fresh Simulator on every rank of a job of `ranks` (this process alone for 1).
  static std::vector<std::string> on_ranks(int ranks, const std::function<std::string(runtime::Simulator&)>& body) {
    std::vector<std::string> results(static_cast<std::size_t>(ranks));
    if (ranks == 1) {
      runtime::Network network = make_static_network();
      runtime::Simulator sim(network);
      results[0] = body(sim);
      return results;
    }
    LocalJob job(ranks);
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r) {
      threads.emplace_back([&, r] {
        runtime::Network network = make_static_network();
        runtime::Simulator sim(network, {.threads = 1, .ranks = &job.rank(r)});
        results[static_cast<std::size_t>(r)] = body(sim);
      });
    }
    for (auto& t : threads) t.join();
    return results;
  }
  // Each rank's refusal of the checkpoint at `path`, after a run of 30 ticks; then `after` on each rank.
  static std::vector<std::string> refusals(const fs::path& path, int ranks = kRanks,
                                           const std::function<void(runtime::Simulator&)>& after = {}) {
    return on_ranks(ranks, [&](runtime::Simulator& sim) {
      sim.run(30);
      std::string result = "loaded";
      try {
        sim.load_checkpoint(path);
      } catch (const ConfigError& e) {
        result = e.what();
      }
      if (after) after(sim);
      return result;
    });
  }
  fs::path part(int r) const { return dir_ / ("state.ckpt.g1.t60.part" + std::to_string(r)); }
  fs::path dir_, path_;
};

TEST_F(RankCheckpointValidation, TheForgingHelperWritesTheManifestsBytes) {
  EXPECT_EQ(Manifest::read(path_).image(kRanks), runtime::read_bounded_bytes(path_, runtime::kCheckpointFileBound));
  for (const std::string& result : refusals(path_)) EXPECT_EQ(result, "loaded");
  for (const std::string& result : refusals(path_, 1)) EXPECT_EQ(result, "loaded");
}

TEST_F(RankCheckpointValidation, AMissingPartIsRefusedByTheRankThatReadsItAndTheOthersWithIt) {
  fs::remove(part(1));
  const std::vector<std::string> results = refusals(path_);
  EXPECT_EQ(results[0], "checkpoint " + path_.string() +
                            ": field 'ranks': rank 1 refused it (its error names the field), so every rank does");
  EXPECT_EQ(results[1].rfind("checkpoint " + path_.string() + ": field 'parts[1].file': part '" + part(1).string() +
                                 "' cannot be read: ",
                             0),
            0u)
      << results[1];
  // Rank 1 refused before it overwrote anything, but rank 0 took its part: neither may run on.
  GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE);
  EXPECT_DEATH(refusals(path_, kRanks, [](runtime::Simulator& sim) {
                 if (sim.first_local_core() > 0) sim.run(1);
               }),
               "after a refused checkpoint");
  // One process reads every part.
  EXPECT_EQ(refusals(path_, 1)[0].rfind("checkpoint " + path_.string() + ": field 'parts[1].file'", 0), 0u);
}

TEST_F(RankCheckpointValidation, APartWhoseBytesDifferFromTheManifestsChecksumIsRefused) {
  std::vector<std::byte> bytes = runtime::read_bounded_bytes(part(0), runtime::kCheckpointFileBound);
  bytes[bytes.size() / 2] ^= std::byte{1};
  runtime::write_file_atomically(part(0), bytes);
  const std::vector<std::string> results = refusals(path_);
  EXPECT_NE(results[0].find("checkpoint " + path_.string() + ": field 'parts[0].checksum': part '" + part(0).string() +
                            "' has checksum "),
            std::string::npos)
      << results[0];
  EXPECT_NE(results[0].find("(the part is damaged or belongs to another save)"), std::string::npos);
  EXPECT_EQ(results[1], "checkpoint " + path_.string() +
                            ": field 'ranks': rank 0 refused it (its error names the field), so every rank does");
}

TEST_F(RankCheckpointValidation, APartOfAnotherSaveIsRefusedEvenWithItsOwnChecksum) {
  // The next save at the same path (generation 2) removes this one's parts; one is kept aside and put back, and
  // a forged manifest of the new save names it, with its own checksum.
  const Manifest first = Manifest::read(path_);
  const fs::path aside = dir_ / "aside";
  fs::copy_file(part(1), aside);
  save(path_, 60);
  ASSERT_FALSE(fs::exists(part(1)));
  fs::rename(aside, part(1));
  Manifest forged = Manifest::read(path_);
  ASSERT_EQ(forged.generation, 2u);
  forged.parts[1] = first.parts[1];
  forged.write(path_);
  const std::vector<std::string> results = refusals(path_);
  EXPECT_EQ(results[0], "checkpoint " + path_.string() +
                            ": field 'ranks': rank 1 refused it (its error names the field), so every rank does");
  EXPECT_EQ(results[1], "checkpoint " + part(1).string() + ": field 'generation': 1, but manifest '" + path_.string() +
                            "' names 2 for it (a part of another save)");
}

TEST_F(RankCheckpointValidation, CoreRangesThatOverlapOrMissCoresAreRefusedNamingTheField) {
  const Manifest saved = Manifest::read(path_);
  ASSERT_EQ(saved.parts.size(), 2u);
  ASSERT_EQ(saved.parts[0].end, 4u);
  const auto refusal_of = [&](const Manifest& forged, std::uint64_t ranks) {
    runtime::write_file_atomically(path_, forged.image(ranks));
    return refusals(path_, 1)[0];
  };
  const std::string where = "checkpoint " + path_.string() + ": field ";
  Manifest overlap = saved;
  overlap.parts[1].first = 3;
  EXPECT_EQ(refusal_of(overlap, 2), where + "'parts[1].first_core': 3, but the parts before it end at core 4: the parts' "
                                            "core ranges must cover the cores in order, without gap or overlap");
  Manifest short_of_cores = saved;
  short_of_cores.parts[1].end = 8;
  EXPECT_EQ(refusal_of(short_of_cores, 2),
            where + "'parts[1].end_core': 8, but the network has 9 cores: the parts miss cores");
  Manifest past_the_cores = saved;
  past_the_cores.parts[1].end = 10;
  EXPECT_EQ(refusal_of(past_the_cores, 2), where + "'parts[1].end_core': 10 is outside cores [4, 9]");
  Manifest backwards = saved;
  backwards.parts[0].end = 5;
  backwards.parts[1].first = 5;
  backwards.parts[1].end = 4;
  EXPECT_EQ(refusal_of(backwards, 2), where + "'parts[1].end_core': 4 is outside cores [5, 9]");
  Manifest none = saved;
  none.parts.clear();
  EXPECT_EQ(refusal_of(none, 0), where + "'ranks': 0 parts (1 to 65536)");
  Manifest outside = saved;
  outside.parts[1].file = "../state.ckpt.g1.t60.part1";
  EXPECT_EQ(refusal_of(outside, 2),
            where + "'parts[1].file': '../state.ckpt.g1.t60.part1' is not the name of a file beside the manifest");
  // A forged manifest names the right file only if it says how many parts there are.
  EXPECT_EQ(refusal_of(saved, 3).rfind("checkpoint " + path_.string() + ": field 'contents': truncated", 0), 0u);
}

TEST_F(RankCheckpointValidation, APartLoadedAsACheckpointOrAManifestOfAnotherRunIsRefused) {
  runtime::Network network = make_static_network();
  runtime::Simulator sim(network);
  try {
    sim.load_checkpoint(part(0));
    FAIL() << "a part loaded as a checkpoint";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), ("checkpoint " + part(0).string() + ": field 'contents': not a ganglion checkpoint").c_str());
  }
  try {
    sim.load_checkpoint(path_, {{5, 0, ""}, runtime::kMaxCheckpointTick});
    FAIL() << "a manifest of another run loaded";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), ("checkpoint " + path_.string() +
                            ": field 'seed': it belongs to another run: 0 stored, this run's is 5")
                               .c_str());
  }
  try {
    sim.load_checkpoint(path_, {{}, 59});
    FAIL() << "a manifest past the run's length loaded";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), ("checkpoint " + path_.string() + ": field 'tick': 60 is outside the run's ticks [0, 59]").c_str());
  }
  sim.load_checkpoint(path_);
  EXPECT_EQ(sim.tick(), 60);
}

}  // namespace
}  // namespace ganglion
