#include "kernels/cuba_lif.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <utility>

#include "kernels/parameter_checks.h"

namespace ganglion::kernels {
namespace {

struct ChunkResult {
  std::uint32_t spikes = 0;
  std::uint32_t non_finite = 0;  // neurons left with a NaN or infinite v, ge or gi
};

// CubaLif::update over n <= kUpdateBatch neurons, as simple loops the compiler vectorises well:
// update branch-free (reading the interleaved (ge, gi) input pairs directly, and zeroing them as
// they are consumed), then narrow the spike
// flags (a uint8 store in the main loop would stop it vectorising). Every neuron sees
// the same float operations in the same order as update().
// On x86-64 it is also built for AVX2 and AVX-512 (x86-64-v4), picked at load time; with FMA
// contraction off (kernels/CMakeLists.txt) the values do not depend on the choice.
// Not under ThreadSanitizer: gcc 12 TSan crashes at load in target_clones resolvers.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
ChunkResult update_cuba_contiguous(const CubaLif::Derived& d, std::uint32_t n, float* __restrict v,
                                   float* __restrict ge, float* __restrict gi, std::int32_t* __restrict refractory,
                                   float* __restrict input, std::uint8_t* __restrict spiked) {
  std::int32_t spike_mask[runtime::kUpdateBatch];
  const float pm = d.pm, pe = d.pe, pi = d.pi, ae = d.ae, ai = d.ai, el = d.el, vt = d.vt, vr = d.vr;
  const std::int32_t steps = d.refractory_steps;
  std::uint32_t spikes = 0;
  std::uint32_t non_finite = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const float e = ge[i] + input[2 * i];
    const float g = gi[i] + input[2 * i + 1];
    input[2 * i] = 0.0f;  // consumed (kConsumesInput): zeroed while its line is in L1
    input[2 * i + 1] = 0.0f;
    std::int32_t r = refractory[i];
    r -= static_cast<std::int32_t>(r > 0);
    const float held = v[i];
    const float integrated = el + (held - el) * pm + e * ae + g * ai;
    const float u = r == 0 ? integrated : held;
    const bool spike = (r == 0) & (u > vt);
    const float next_v = spike ? vr : u;
    v[i] = next_v;
    refractory[i] = spike ? steps : r;
    ge[i] = e * pe;
    gi[i] = g * pi;
    spike_mask[i] = spike ? 1 : 0;
    spikes += static_cast<std::uint32_t>(spike);
    // x − x is 0 for a finite x and NaN otherwise; ge and gi are non-finite exactly when e and g are.
    non_finite += static_cast<std::uint32_t>((next_v - next_v) + (e - e) + (g - g) != 0.0f);
  }
  // Spikes are sparse: most chunks have none, and then the flags are not read (BatchUpdateResult).
  if (spikes != 0) {
    for (std::uint32_t i = 0; i < n; ++i) spiked[i] = static_cast<std::uint8_t>(spike_mask[i]);
  }
  return {spikes, non_finite};
}

bool non_finite(float x) { return (std::bit_cast<std::uint32_t>(x) & 0x7F800000u) == 0x7F800000u; }

}  // namespace

std::int32_t CubaLif::refractory_steps(const Params& p) {
  constexpr double kMaxSteps = 2147483647.0;  // int32; refractory_ms is validated finite and >= 0
  if (p.refractory_rounding == RefractoryRounding::kNearest) {
    return static_cast<std::int32_t>(std::min(std::round(p.refractory_ms / p.dt_ms), kMaxSteps));
  }
  // Brian2 holds times in seconds and shifts by a thousandth of a step before truncating, so that an
  // exact multiple of dt never falls to the step below through rounding.
  const double t_ref = p.refractory_ms * 0.001;
  const double dt = p.dt_ms * 0.001;
  return static_cast<std::int32_t>(std::min((t_ref + 1e-3 * dt) / dt, kMaxSteps));
}

// Double arithmetic with no multiply-add pairs, so -ffp-contract=off (this file) changes nothing here.
CubaLif::Derived CubaLif::derive(const Params& p) {
  Derived d;
  const double pm = std::exp(-p.dt_ms / p.tau_m_ms);
  const double pe = std::exp(-p.dt_ms / p.tau_e_ms);
  const double pi = std::exp(-p.dt_ms / p.tau_i_ms);
  d.pm = static_cast<float>(pm);
  d.pe = static_cast<float>(pe);
  d.pi = static_cast<float>(pi);
  d.ae = static_cast<float>(p.tau_e_ms / (p.tau_e_ms - p.tau_m_ms) * (pe - pm));
  d.ai = static_cast<float>(p.tau_i_ms / (p.tau_i_ms - p.tau_m_ms) * (pi - pm));
  d.el = static_cast<float>(p.el_mv);
  d.vt = static_cast<float>(p.vt_mv);
  d.vr = static_cast<float>(p.vr_mv);
  d.refractory_steps = refractory_steps(p);
  return d;
}

void CubaLif::validate(const Params& p, std::string_view where) {
  using detail::got;
  using detail::require;
  auto positive = [&](double v, const char* field) {
    require(std::isfinite(v) && v > 0.0, where, field, "must be finite and positive, " + got(v));
  };
  positive(p.dt_ms, "dt_ms");
  positive(p.tau_m_ms, "tau_m_ms");
  positive(p.tau_e_ms, "tau_e_ms");
  positive(p.tau_i_ms, "tau_i_ms");
  require(p.tau_e_ms != p.tau_m_ms, where, "tau_e_ms", "must differ from tau_m_ms (exact propagator)");
  require(p.tau_i_ms != p.tau_m_ms, where, "tau_i_ms", "must differ from tau_m_ms (exact propagator)");
  for (auto [v, field] : {std::pair{p.el_mv, "el_mv"}, {p.vt_mv, "vt_mv"}, {p.vr_mv, "vr_mv"}}) {
    require(std::isfinite(v), where, field, "must be finite, " + got(v));
  }
  require(p.vr_mv < p.vt_mv, where, "vr_mv", "reset must be below threshold vt_mv");
  require(std::isfinite(p.refractory_ms) && p.refractory_ms >= 0.0, where, "refractory_ms",
          "must be finite and >= 0, " + got(p.refractory_ms));
}

runtime::UpdateResult CubaLif::update(const Params&, State& s, std::uint32_t i, const float* input,
                                      const runtime::UpdateContext&) {
  const Derived& d = s.d;
  const float ge = s.ge[i] + input[0];
  const float gi = s.gi[i] + input[1];
  float v = s.v[i];
  std::int32_t refractory = s.refractory[i];
  if (refractory > 0) --refractory;
  if (refractory == 0) v = d.el + (v - d.el) * d.pm + ge * d.ae + gi * d.ai;
  s.ge[i] = ge * d.pe;
  s.gi[i] = gi * d.pi;
  const bool spiked = refractory == 0 && v > d.vt;
  s.v[i] = spiked ? d.vr : v;
  s.refractory[i] = spiked ? d.refractory_steps : refractory;
  return {spiked, true, non_finite(s.v[i]) || non_finite(s.ge[i]) || non_finite(s.gi[i]), false};
}

runtime::BatchUpdateResult CubaLif::update_batch(const Params& p, State& s, std::uint32_t begin, std::uint32_t end,
                                                 float* input, std::size_t input_stride,
                                                 const runtime::UpdateContext& c, std::uint8_t* spiked) {
  // Every update integrates: a CUBA neuron is never at rest (El > Vt), so all count as active.
  runtime::BatchUpdateResult result{end - begin, 0};
  if (input_stride == kReceptors) {
    const ChunkResult chunk = update_cuba_contiguous(s.d, end - begin, s.v.data() + begin, s.ge.data() + begin,
                                                     s.gi.data() + begin, s.refractory.data() + begin, input, spiked);
    result.spikes = chunk.spikes;
    result.non_finite = chunk.non_finite;
  } else {
    for (std::uint32_t i = begin; i < end; ++i, input += input_stride) {
      const runtime::UpdateResult one = update(p, s, i, input, c);
      std::fill(input, input + input_stride, 0.0f);
      spiked[i - begin] = one.spiked ? 1 : 0;
      result.spikes += one.spiked ? 1 : 0;
      result.non_finite += one.non_finite ? 1 : 0;
    }
  }
  return result;
}

}  // namespace ganglion::kernels
