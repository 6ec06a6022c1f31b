#include "kernels/paper_lif.h"

#include <cmath>

#include "kernels/parameter_checks.h"

namespace ganglion::kernels {

using detail::got;
using detail::require;

void PaperLif::validate(const Params& p, std::string_view where) {
  require(std::isfinite(p.alpha) && p.alpha > 1.0, where, "alpha", "leak divisor must be finite and > 1, " + got(p.alpha));
  require(std::isfinite(p.threshold), where, "threshold", "must be finite, " + got(p.threshold));
  require(std::isfinite(p.reset) && p.reset < p.threshold, where, "reset", "must be finite and below threshold, " + got(p.reset));
  require(p.refractory >= 0, where, "refractory", "must be >= 0 ticks, " + got(p.refractory));
}

}  // namespace ganglion::kernels
