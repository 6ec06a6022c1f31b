// The network the checkpoint fuzz target loads its inputs into (tests/fuzz/checkpoint_reader_fuzz.cc),
// shared with the runtime test that checks the committed seed corpus still loads (checkpoint_corpus/).
// Three cores, a static and a plastic (pair STDP, with rule state) projection, and one modulator, so
// every section of the format is present.
#pragma once

#include "kernels/paper_lif.h"
#include "kernels/sources.h"
#include "kernels/stdp.h"
#include "runtime/network.h"

namespace ganglion::fuzz {

inline runtime::Network make_checkpoint_fuzz_network() {
  runtime::NetworkConfig config;
  config.seed = 21;
  config.max_delay = 3;
  config.limits = {16, 0, 0};
  runtime::NetworkBuilder b(config);
  b.add_group<kernels::PoissonSource>("drive", 12, {0.3, 0});
  b.add_group<kernels::PaperLif>("lif", 24, {1.2, 1.0, 0.0, 1});
  b.connect({"drive->lif", 0, 1, runtime::Connectivity::fixed_probability(0.3, 1), runtime::WeightInit::uniform(0.2f, 0.8f), 2, 0});
  const auto plastic = b.connect({"lif->lif", 1, 1, runtime::Connectivity::fixed_probability(0.2, 2, false),
                                  runtime::WeightInit::uniform(0.1f, 0.5f), 1, 0});
  b.set_learning_rule<kernels::PairStdp>(plastic, {});
  b.add_modulator("reward");
  return std::move(b).build();
}

}  // namespace ganglion::fuzz
