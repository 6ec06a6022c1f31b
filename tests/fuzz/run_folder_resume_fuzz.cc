// libFuzzer target for the hexapod run-folder resume (`ganglion-hexapod learn --resume DIR`, in process through
// hexapod_main): each input is unpacked into a scratch run folder (tests/fuzz/run_folder_fuzz_input.h:
// config.json, status.json, made_by.json, checkpoint.bin with its checksum put back, ticks.csv, spikes.csv),
// which is then resumed. Whatever the files say, the resume must go on or be refused with a clear error:
// no crash, leak, hang or unbounded allocation (ASan, libFuzzer's -rss_limit_mb and -timeout), and no
// refusal that shows a raw library exception (nlohmann's "[json.exception...]", std::bad_alloc, a standard
// container's or conversion's message, unless the input holds that text, since errors may quote it); such a
// refusal aborts, so libFuzzer keeps it.
// A SIGTERM is recorded before the first input (runtime/stop_signals.h), so an accepted resume runs one tick
// and stops there as a signalled run does: it saves its checkpoint, weights and status.json, and the run
// length in config.json cannot make an input slow.
// An edited config.json has its identity stamped into the checkpoint, as a forger would, so the fuzzer gets past
// the run-identity check to the checks behind it.
// Seeds (resume_corpus/): real run folders, packed by ganglion_apps_tests (ResumeFuzzSeeds).
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/hexapod/hexapod_cli.h"
#include "apps/hexapod/hexapod_run_folder.h"
#include "runtime/stop_signals.h"
#include "tests/fuzz/run_folder_fuzz_input.h"

namespace {

// Texts that only a library exception's what() carries: a refusal must say what is wrong in words.
constexpr std::array<std::string_view, 9> kRawExceptionTexts = {
    "[json.exception", "bad_alloc", "out of memory", "basic_string", "vector::", "stoi", "stod", "stoll", "bad_optional"};

const std::filesystem::path& scratch() {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ganglion-resume-fuzz-" + std::to_string(::getpid()));
  return dir;
}

// The identity a resume expects of the run folder whose config.json is `config`, where it has one.
std::optional<ganglion::runtime::RunIdentity> identity_of(std::string_view config) {
  const auto parsed = nlohmann::json::parse(config, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_object()) return std::nullopt;
  try {
    return ganglion::apps::hexapod::run_identity(parsed, "config.json");
  } catch (const std::exception&) {  // no run_id, or a seed that is not an integer: the resume refuses it anyway
    return std::nullopt;
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ganglion::runtime::install_stop_signals();
  ::raise(SIGTERM);  // recorded, not acted on: every accepted resume stops after one tick
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const fs::path run = scratch() / "run";
  fs::remove_all(scratch());
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  ganglion::fuzz::unpack_run_folder(input, run, identity_of);
  std::ostringstream out, err;
  const int code = ganglion::apps::hexapod::hexapod_main(
      {"learn", "--resume", run.string(), "--quiet", "--data-dir", GANGLION_FUZZ_DATA_DIR}, out, err);
  const std::string said = err.str();
  bool raw = false;
  for (const std::string_view text : kRawExceptionTexts) {
    // An error may quote the input (a JSON parse error does), so only a text the input lacks counts.
    raw = raw || (said.find(text) != std::string::npos && input.find(text) == std::string_view::npos);
  }
  const bool known_code = code == 0 || code == 1 || code == 2 || code == 3 ||
                          code == ganglion::runtime::signal_exit_code(SIGTERM);
  if (raw || !known_code) {
    std::fprintf(stderr, "resume exited %d with an unclear error:\n%s\n", code, said.c_str());
    std::abort();
  }
  fs::remove_all(scratch());
  return 0;
}
