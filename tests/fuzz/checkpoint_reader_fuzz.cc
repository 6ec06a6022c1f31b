// libFuzzer target for the checkpoint reader (Simulator::load_checkpoint_image): any bytes must give a
// restored state that runs, or a ConfigError, never a crash, a leak, a hang or an unbounded allocation.
// An input that starts with the checkpoint magic is taken as a checkpoint without its checksum, and the
// target appends the right one, so the fuzzer reaches every field behind it (a forger can do the same);
// any other input is loaded as it is, which exercises the magic, version and checksum checks.
// Seeds (checkpoint_corpus/): checkpoints of make_checkpoint_fuzz_network() at ticks 0, 7 and 40, checksum
// removed; ganglion_runtime_tests checks that they still load (CheckpointFuzzSeeds).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "runtime/checkpoint_format.h"
#include "runtime/simulator.h"
#include "tests/fuzz/checkpoint_fuzz_network.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ganglion;
  static runtime::Network* network = new runtime::Network(fuzz::make_checkpoint_fuzz_network());
  static runtime::Simulator* simulator = new runtime::Simulator(*network);
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  std::vector<std::byte> image(bytes, bytes + size);
  if (size >= sizeof runtime::kCheckpointMagic && std::memcmp(data, runtime::kCheckpointMagic, sizeof runtime::kCheckpointMagic) == 0) {
    const std::uint64_t sum = runtime::fnv1a(image);
    const auto* p = reinterpret_cast<const std::byte*>(&sum);
    image.insert(image.end(), p, p + sizeof sum);
  }
  try {
    simulator->load_checkpoint_image(std::move(image), "fuzz.ckpt", {{}, 1000});
    simulator->run(2);  // what was accepted must run
  } catch (const ConfigError&) {
  }
  return 0;
}
