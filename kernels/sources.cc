#include "kernels/sources.h"

#include <cmath>

#include "kernels/parameter_checks.h"

namespace ganglion::kernels {

using detail::got;
using detail::require;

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
