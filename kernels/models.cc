#include <cmath>
#include <string>

#include "kernels/cuba_lif.h"
#include "kernels/paper_lif.h"
#include "kernels/sources.h"

namespace ganglion::kernels {
namespace {

void require(bool ok, std::string_view where, const char* field, const std::string& what) {
  if (!ok) throw ConfigError(std::string(where), field, what);
}

std::string got(double v) { return "got " + std::to_string(v); }

}  // namespace

void PaperLif::validate(const Params& p, std::string_view where) {
  require(std::isfinite(p.alpha) && p.alpha > 1.0, where, "alpha", "leak divisor must be finite and > 1, " + got(p.alpha));
  require(std::isfinite(p.threshold), where, "threshold", "must be finite, " + got(p.threshold));
  require(std::isfinite(p.reset) && p.reset < p.threshold, where, "reset", "must be finite and below threshold, " + got(p.reset));
  require(p.refractory >= 0, where, "refractory", "must be >= 0 ticks, " + got(p.refractory));
}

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

void PeriodicSource::validate(const Params& p, std::string_view where) {
  require(p.period >= 1, where, "period", "must be >= 1 tick, " + got(static_cast<double>(p.period)));
  require(p.phase >= 0, where, "phase", "must be >= 0, " + got(static_cast<double>(p.phase)));
}

void PoissonSource::validate(const Params& p, std::string_view where) {
  require(p.probability >= 0.0 && p.probability <= 1.0, where, "probability", "must be in [0, 1], " + got(p.probability));
}

void RelaySource::validate(const Params& p, std::string_view where) {
  require(std::isfinite(p.threshold), where, "threshold", "must be finite, " + got(p.threshold));
}

}  // namespace ganglion::kernels
