// ganglion/kernels/cuba_lif.h — the COBA/CUBA benchmark neuron of Brette et al. 2007 (benchmark 2, CUBA).
//
//   dv/dt  = (ge + gi − (v − El)) / tau_m     (unless refractory)
//   dge/dt = −ge / tau_e,  dgi/dt = −gi / tau_i
//   spike when v > Vt; then v = Vr and the neuron is refractory for t_ref
//
// Integration is exact for a step dt (the linear system's propagators, as Brian2's method='exact'):
//   ge' = ge·Pe,  gi' = gi·Pi,  v' = El + (v − El)·Pm + ge·Ae + gi·Ai
//   Pm = exp(−dt/tau_m), Pe = exp(−dt/tau_e), Ae = tau_e/(tau_e − tau_m)·(Pe − Pm), likewise for i.
// Receives: receptor 0 adds to ge (mV), receptor 1 adds to gi (mV), at the start of the tick the
// spike arrives, before integration — the same effective timing as Brian2's default schedule, where
// `ge += we` runs after the state update of the spike's step.
// Refractory, as Brian2 counts `refractory=t_ref` with `(unless refractory)`: after a spike at tick n,
// v is held at Vr (ge and gi still decay) in ticks n+1 .. n+R−1 and integrates again at tick n+R, so
// the neuron can spike again at n+R at the earliest (Brian2: not_refractory = timestep(t − lastspike)
// >= timestep(t_ref)). R is Brian2's timestep(t_ref, dt) = int64((t_ref + 1e-3·dt)/dt), truncated
// after the small shift (brian2/core/functions.py; 50 for the defaults, 49 for 4.96 ms), evaluated in
// seconds as Brian2 holds them (t_ref_ms·0.001), so a value written as `X*ms` gives Brian2's count.
// refractory_rounding = kNearest gives round(t_ref/dt) instead (ganglion's rule before). `refractory`
// counts the held ticks left.
// Input: a value on receptor 0 adds to ge at the start of every tick it arrives, before the decay; a
// constant c each tick makes ge settle at c·Pe/(1 − Pe) after the tick (c/(1 − Pe) ≈ 50.5·c while
// integrating, for the defaults). docs/kernels.md gives the formula for a Brian2-style bias.
// State and arithmetic are single precision (float): v, ge, gi are floats, and the propagators Pm,
// Pe, Pi, Ae, Ai and El, Vt, Vr are computed in double from Params once and rounded to float
// (Derived). Every update is the float expression above evaluated left to right, without FMA. Float
// halves the state's memory traffic and doubles the vector width; the rounding error it adds
// (≈1e-6 relative per step, far below the membrane noise of the recurrent network) leaves the CUBA
// network's mean rate within a fraction of a percent of the double-precision model's.
// update_batch is the same update over a range, written so the compiler vectorises it (and, on
// x86-64, also built for AVX2 and AVX-512, chosen at load time). It gives bit-identical results:
// the same IEEE operations in the same order per neuron, compiled with -ffp-contract=off.
// Numerical warnings: an update that leaves v, ge or gi NaN or infinite is reported as non-finite
// (the batch counts them in its vectorised loop, from x − x, which is 0 only for a finite x). A NaN v never spikes
// (v > Vt is false) and stays NaN; an infinite ge or gi makes the neuron spike whenever it is not
// refractory, which the count makes visible.
// Units: mV and ms. Defaults are the benchmark's: tau_m 20, tau_e 5, tau_i 10, El −49, Vt −50, Vr −60,
// t_ref 5 ms, dt 0.1 ms; v starts uniform in [Vr, Vt], drawn per neuron id from the network seed.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/neuron_model.h"
#include "runtime/random.h"

namespace ganglion::kernels {

struct CubaLif {
  static constexpr const char* kName = "cuba_lif";
  static constexpr std::size_t kReceptors = 2;

  // How t_ref/dt becomes a whole number of ticks: Brian2's timestep() truncation, or nearest.
  enum class RefractoryRounding { kBrian2, kNearest };

  struct Params {
    double dt_ms = 0.1;
    double tau_m_ms = 20.0;
    double tau_e_ms = 5.0;
    double tau_i_ms = 10.0;
    double el_mv = -49.0;
    double vt_mv = -50.0;
    double vr_mv = -60.0;
    double refractory_ms = 5.0;
    RefractoryRounding refractory_rounding = RefractoryRounding::kBrian2;
    bool random_initial_v = true;  // uniform in [Vr, Vt]; else v = Vr
  };

  // Constants derived once from Params when the group is built (NEST's V_).
  // Propagators and voltages as the update uses them: computed in double, rounded to float once.
  struct Derived {
    float pm = 0, pe = 0, pi = 0, ae = 0, ai = 0;
    float el = 0, vt = 0, vr = 0;
    std::int32_t refractory_steps = 0;
  };
  static Derived derive(const Params& p);
  // R, the ticks from a spike to the first integration after it (see the refractory rule above).
  static std::int32_t refractory_steps(const Params& p);
  static void validate(const Params& p, std::string_view where);

  struct State {
    std::vector<float> v, ge, gi;
    std::vector<std::int32_t> refractory;
    Derived d;

    void resize(std::size_t n, const Params& p, const runtime::StateInit& init) {
      d = derive(p);
      v.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double u = runtime::random_uniform(init.seed, runtime::stream_id(runtime::RandomStream::kNeuron, 0),
                                                 init.first_id + i);
        v[i] = static_cast<float>(p.random_initial_v ? p.vr_mv + u * (p.vt_mv - p.vr_mv) : p.vr_mv);
      }
      ge.assign(n, 0.0f);
      gi.assign(n, 0.0f);
      refractory.assign(n, 0);
    }
    void for_each_field(runtime::FieldVisitor& f) {
      f.field("v", v);
      f.field("ge", ge);
      f.field("gi", gi);
      f.field("refractory", refractory);
    }
  };

  // Defined in cuba_lif.cc, which is compiled without FMA contraction, so that update() and
  // update_batch() round identically on every target (x86-64 with or without FMA, aarch64).
  static runtime::UpdateResult update(const Params& p, State& s, std::uint32_t i, const float* input,
                                      const runtime::UpdateContext& c);
  // Consumes its input: zeroes each value as it reads it, in the same pass (runtime/neuron_model.h).
  static constexpr bool kConsumesInput = true;
  static runtime::BatchUpdateResult update_batch(const Params& p, State& s, std::uint32_t begin, std::uint32_t end,
                                                  float* input, std::size_t input_stride,
                                                  const runtime::UpdateContext& c, std::uint8_t* spiked);
};

}  // namespace ganglion::kernels
