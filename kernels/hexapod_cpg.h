// ganglion/kernels/hexapod_cpg.h — the seed paper's spiking CPG (Lele et al., Fig. 2), built through the
// runtime's public API exactly as any user circuit would be.
//
// Contract
//   add_hexapod_cpg(builder, params) adds to `builder`:
//     group "hexapod.input"  1 PeriodicSource, period 1: spikes every tick (Algorithm 1 sets S_in = 1 for good)
//     group "hexapod.gyro"   1 RelaySource: the io phase of tick t injects `gyro_injection` when balance was
//                            lost at t, so it fires at t+1 (and its spike reaches the CPG at t+2)
//     group "hexapod.cpg"    6 PaperLif neurons (eq. 1), neuron k drives leg k+1; legs are numbered around
//                            the body so that {1,3,5} and {2,4,6} are the tripods, as in the paper's
//                            learned weights (1,3,5 drive 2,4,6 and back)
//     projections "hexapod.input_to_cpg" (1×6), "hexapod.gyro_to_cpg" (1×6), "hexapod.cpg_to_cpg"
//                            (6×6 all-to-all without self-synapses: with a refractory tick a self-synapse's
//                            spike always lands while the neuron ignores input, so it could never act or
//                            learn), all with delay 1 and initial weights U(weight_low, weight_high)
//     modulators "hexapod.reward" (R_total[t], eq. 2) and "hexapod.reward_unfired" (the leg-count part of the
//                            gyro reward for neurons that did not fire, used by the `paper` and `improved`
//                            rules), "hexapod.lost_legs" (the number of legs moved when balance was lost, −1 when it was kept; the `improved`
//                            rule's credit assignment reads it), "hexapod.legs_moved" (legs moved at t, same)
//   and returns the ids. The learning rule is chosen by set_hexapod_rule (kernels/hexapod_rules.h).
// Defaults are the paper's: α 1.1, V_thresh 1, reset 0, refractory 1 tick (minimum inter-spike interval 2,
// kernels/paper_lif.h), initial weights U(0, 1).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "kernels/paper_lif.h"
#include "runtime/network.h"

namespace ganglion::kernels {

inline constexpr std::size_t kHexapodLegs = 6;

struct HexapodCpgParams {
  PaperLif::Params neuron{};  // eq. 1: alpha 1.1, threshold 1, reset 0, refractory 1 tick
  float weight_low = 0.0f;    // initial weights U(weight_low, weight_high), every projection
  float weight_high = 1.0f;
  float gyro_injection = 1.0f;  // input injected into the gyro neuron when balance was lost
};

struct HexapodCpg {
  GroupId input = 0;
  GroupId gyro = 0;
  GroupId cpg = 0;
  ProjectionId input_to_cpg = 0;
  ProjectionId gyro_to_cpg = 0;
  ProjectionId cpg_to_cpg = 0;
  runtime::ModulatorId reward = 0;
  runtime::ModulatorId reward_unfired = 0;
  runtime::ModulatorId lost_legs = 0;
  runtime::ModulatorId legs_moved = 0;
  std::array<ProjectionId, 3> plastic() const { return {input_to_cpg, gyro_to_cpg, cpg_to_cpg}; }
};

// Validates `params` (ConfigError naming the field) and adds the circuit.
HexapodCpg add_hexapod_cpg(runtime::NetworkBuilder& builder, const HexapodCpgParams& params);

// Resolves the ids of a circuit added by add_hexapod_cpg in a built network.
HexapodCpg find_hexapod_cpg(const runtime::Network& network);

// Global ids after build: the CPG's neuron k is cpg_first + k.
struct HexapodNeuronIds {
  NeuronId input = 0;
  NeuronId gyro = 0;
  NeuronId cpg_first = 0;
};
HexapodNeuronIds hexapod_neuron_ids(const runtime::Network& network, const HexapodCpg& cpg);

// Bit k set = leg k+1 (CPG neuron k) fired, from a tick's ascending global spike ids.
std::uint8_t leg_mask_from_spikes(std::span<const NeuronId> spikes, NeuronId cpg_first);

void validate(const HexapodCpgParams& params, std::string_view where);

}  // namespace ganglion::kernels
