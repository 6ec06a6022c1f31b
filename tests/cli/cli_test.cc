// The command-line layer: one strict reader for every integer and number flag, help per command, and one form
// for every refusal (apps/common/cli.h).
#include "apps/common/cli.h"

#include <cstdint>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

namespace ganglion::cli {
namespace {

struct Parsed {
  std::optional<int> exit;
  std::string out, err;
};

Parsed parse(CLI::App& app, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const auto exit = parse_command_line(app, args, out, err);
  return {exit, out.str(), err.str()};
}

TEST(CliIntegerFlag, AValueThatDoesNotFitTheTypeIsRefusedNotWrapped) {
  CLI::App app("test", "prog");
  std::int32_t refractory = 1;
  add_integer(app, "--refractory", refractory, 0, std::numeric_limits<std::int32_t>::max(), "ticks");
  const Parsed p = parse(app, {"--refractory", "4294967297"});
  ASSERT_EQ(p.exit, kExitUsage);
  EXPECT_EQ(p.err, "prog: --refractory: expected an integer in [0, 2147483647], got '4294967297' (see prog --help)\n");
  EXPECT_EQ(refractory, 1);
}

TEST(CliIntegerFlag, OctalHexSignedAndExponentSpellingsAreRefusedAndLeadingZerosReadAsDecimal) {
  for (const char* text : {"0x10", "1e3", "+5", "-1", "", "12abc", " 7"}) {
    CLI::App app("test", "prog");
    std::uint64_t seeds = 9;
    add_integer<std::uint64_t>(app, "--seeds", seeds, 0, 100, "n");
    EXPECT_EQ(parse(app, {"--seeds", text}).exit, kExitUsage) << text;
    EXPECT_EQ(seeds, 9u) << text;
  }
  CLI::App app("test", "prog");
  std::uint64_t seeds = 9;
  add_integer<std::uint64_t>(app, "--seeds", seeds, 0, 100, "n");
  EXPECT_EQ(parse(app, {"--seeds", "010"}).exit, std::nullopt);  // CLI11 alone would read octal 8
  EXPECT_EQ(seeds, 10u);
}

TEST(CliIntegerFlag, TheBoundsAreInclusive) {
  CLI::App app("test", "prog");
  std::int64_t ticks = 0;
  add_integer<std::int64_t>(app, "--ticks", ticks, 1, 1000, "n");
  EXPECT_EQ(parse(app, {"--ticks", "1000"}).exit, std::nullopt);
  EXPECT_EQ(ticks, 1000);
  CLI::App again("test", "prog");
  add_integer<std::int64_t>(again, "--ticks", ticks, 1, 1000, "n");
  const Parsed p = parse(again, {"--ticks", "0"});
  EXPECT_EQ(p.exit, kExitUsage);
  EXPECT_NE(p.err.find("--ticks: expected an integer in [1, 1000], got '0'"), std::string::npos) << p.err;
}

TEST(CliNumberFlag, NonFiniteAndMalformedNumbersAreRefusedAndNegativeValuesAreValues) {
  for (const char* text : {"nan", "inf", "-inf", "1e999", "x", "1.5.2", ""}) {
    CLI::App app("test", "prog");
    double alpha = 1.1;
    add_number(app, "--alpha", alpha, "a");
    const Parsed p = parse(app, {"--alpha", text});
    EXPECT_EQ(p.exit, kExitUsage) << text;
    EXPECT_EQ(alpha, 1.1) << text;
  }
  CLI::App app("test", "prog");
  double reward = 0;
  add_number(app, "--unfired-tripod", reward, "r");
  EXPECT_EQ(parse(app, {"--unfired-tripod", "-2.5"}).exit, std::nullopt);
  EXPECT_EQ(reward, -2.5);
}

TEST(CliNumberFlag, ARangeRefusalNamesTheRangeAndAnOpenLowerBound) {
  CLI::App app("test", "prog");
  double seconds = 10;
  add_number(app, "--seconds", seconds, 0, 86400, true, "s");
  const Parsed p = parse(app, {"--seconds", "0"});
  EXPECT_EQ(p.exit, kExitUsage);
  EXPECT_EQ(p.err, "prog: --seconds: expected a number in (0, 86400], got '0' (see prog --help)\n");
  CLI::App large("test", "prog");
  add_number(large, "--seconds", seconds, 0, 1e8, true, "s");
  EXPECT_EQ(parse(large, {"--seconds", "-1"}).err,
            "prog: --seconds: expected a number in (0, 100000000], got '-1' (see prog --help)\n");  // not 1e+08
  CLI::App ok("test", "prog");
  add_number(ok, "--seconds", seconds, 0, 86400, true, "s");
  EXPECT_EQ(parse(ok, {"--seconds", "86400"}).exit, std::nullopt);
  EXPECT_EQ(seconds, 86400);
}

TEST(CliNumberFlag, TheCheckedValueReachesTheTargetBitForBit) {
  CLI::App app("test", "prog");
  double lr = 0;
  add_number(app, "--lr", lr, "r");
  EXPECT_EQ(parse(app, {"--lr", "0.1000000000000000055511151231257827"}).exit, std::nullopt);
  EXPECT_EQ(lr, 0.1);
}

TEST(CliThreadsFlag, AutoReadsAsZeroAndACountPastTheBoundIsRefused) {
  CLI::App app("test", "prog");
  unsigned threads = 7;
  add_threads(app, threads, "worker threads");
  EXPECT_EQ(parse(app, {"--threads", "auto"}).exit, std::nullopt);
  EXPECT_EQ(threads, 0u);
  CLI::App two("test", "prog");
  add_threads(two, threads, "worker threads");
  EXPECT_EQ(parse(two, {"--threads", "256"}).exit, std::nullopt);
  EXPECT_EQ(threads, 256u);
  for (const char* text : {"100000", "0", "4294967297", "Auto", "2.0"}) {
    CLI::App bad("test", "prog");
    threads = 7;
    add_threads(bad, threads, "worker threads");
    const Parsed p = parse(bad, {"--threads", text});
    EXPECT_EQ(p.exit, kExitUsage) << text;
    EXPECT_EQ(p.err, "prog: --threads: expected auto or an integer in [1, 256], got '" + std::string(text) +
                         "' (see prog --help)\n");
    EXPECT_EQ(threads, 7u) << text;
  }
}

TEST(CliTextFlag, AFlagInAValuesPlaceIsRefusedNotTakenAsTheValue) {
  CLI::App app("test", "prog");
  std::string out;
  bool quiet = false;
  app.add_option("--out", out, "folder")->check(not_a_flag());
  app.add_flag("--quiet", quiet, "quiet");
  const Parsed p = parse(app, {"--out", "--quiet"});
  EXPECT_EQ(p.exit, kExitUsage);
  EXPECT_EQ(p.err, "prog: --out: expected a value, got the flag '--quiet' (see prog --help)\n");
  EXPECT_EQ(out, "");
  CLI::App ok("test", "prog");
  ok.add_option("--out", out, "folder")->check(not_a_flag());
  EXPECT_EQ(parse(ok, {"--out", "-dash-folder"}).exit, std::nullopt);  // one dash is a name, not a flag
  EXPECT_EQ(out, "-dash-folder");
}

TEST(CliHelp, EachCommandHasItsOwnHelpOnStdoutWithExitZero) {
  CLI::App app("the program", "prog");
  app.require_subcommand(1);
  std::int64_t ticks = 0;
  CLI::App* learn = app.add_subcommand("learn", "learn a gait");
  add_integer<std::int64_t>(*learn, "--ticks", ticks, 1, 10, "ticks to run");
  app.add_subcommand("replay", "replay a run");
  const Parsed p = parse(app, {"learn", "--help"});
  ASSERT_EQ(p.exit, 0);
  EXPECT_NE(p.out.find("learn a gait"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("--ticks"), std::string::npos) << p.out;
  EXPECT_EQ(p.out.find("replay a run"), std::string::npos) << p.out;
  EXPECT_EQ(p.err, "");
}

TEST(CliErrors, AnUnknownFlagAndAMissingValueAreUsageErrorsNamingTheCommand) {
  CLI::App app("the program", "prog");
  std::int64_t ticks = 0;
  CLI::App* learn = app.add_subcommand("learn", "learn a gait");
  add_integer<std::int64_t>(*learn, "--ticks", ticks, 1, 10, "ticks to run");
  Parsed p = parse(app, {"learn", "--tick", "3"});
  EXPECT_EQ(p.exit, kExitUsage);
  EXPECT_EQ(p.err, "prog: unexpected arguments '--tick' '3' (see prog learn --help)\n");
  CLI::App again("the program", "prog");
  CLI::App* learn2 = again.add_subcommand("learn", "learn a gait");
  add_integer<std::int64_t>(*learn2, "--ticks", ticks, 1, 10, "ticks to run");
  p = parse(again, {"learn", "--ticks"});
  EXPECT_EQ(p.exit, kExitUsage);
  EXPECT_NE(p.err.find("--ticks"), std::string::npos) << p.err;
}

TEST(CliErrors, AUsageErrorFoundAfterParsingIsPrintedInTheSameForm) {
  CLI::App app("the program", "prog");
  std::ostringstream err;
  EXPECT_EQ(report_usage_error(app, "--force: give --force or --resume, not both", err), kExitUsage);
  EXPECT_EQ(err.str(), "prog: --force: give --force or --resume, not both (see prog --help)\n");
}

}  // namespace
}  // namespace ganglion::cli
