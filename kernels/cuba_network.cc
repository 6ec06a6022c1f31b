#include "kernels/cuba_network.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ganglion::kernels {

runtime::Network build_cuba_network(const CubaNetworkOptions& options) {
  const std::string where = "cuba network";
  if (!std::isfinite(options.scale) || options.scale <= 0.0) {
    throw ConfigError(where, "scale", "must be finite and positive, got " + std::to_string(options.scale));
  }
  const auto scaled = [&](std::uint32_t n, const char* field) {
    const double size = std::round(n * options.scale);
    if (size < 1.0 || size > 4.0e9) {
      throw ConfigError(where, field,
                        std::to_string(n) + " x scale " + std::to_string(options.scale) + " is not a valid group size");
    }
    return static_cast<std::size_t>(size);
  };
  const std::size_t excitatory = scaled(options.excitatory, "excitatory");
  const std::size_t inhibitory = scaled(options.inhibitory, "inhibitory");
  const double p = options.connection_probability / options.scale;
  if (!(p >= 0.0 && p <= 1.0)) {
    throw ConfigError(where, "connection_probability",
                      "p / scale = " + std::to_string(p) + " is outside [0, 1]");
  }

  runtime::NetworkConfig config;
  config.max_delay = 1;
  config.limits = options.limits;
  config.seed = options.seed;
  runtime::NetworkBuilder builder(config);
  builder.add_group<CubaLif>("exc", excitatory, options.neuron);
  builder.add_group<CubaLif>("inh", inhibitory, options.neuron);
  using runtime::Connectivity;
  using runtime::WeightInit;
  constexpr std::uint32_t kDelay = 1;
  constexpr std::uint32_t kExcitatoryReceptor = 0;  // ge
  constexpr std::uint32_t kInhibitoryReceptor = 1;  // gi
  for (const char* post : {"exc", "inh"}) {
    builder.connect(std::string("exc->") + post, "exc", post, Connectivity::fixed_probability(p),
                    WeightInit::constant(options.excitatory_weight_mv), kDelay, kExcitatoryReceptor);
  }
  for (const char* post : {"exc", "inh"}) {
    builder.connect(std::string("inh->") + post, "inh", post, Connectivity::fixed_probability(p),
                    WeightInit::constant(options.inhibitory_weight_mv), kDelay, kInhibitoryReceptor);
  }
  return std::move(builder).build();
}

std::uint32_t default_cuba_core_size(double scale) {
  if (!(scale > 1.0)) return 800;
  return static_cast<std::uint32_t>(std::min(std::round(2000.0 * scale), 16000.0));
}

runtime::CoreLimits cuba_core_limits(double scale, std::uint32_t core_size) {
  if (core_size == 0) return runtime::CoreLimits::unlimited();
  if (scale > 1.0) return {core_size, 0, 0};
  runtime::CoreLimits limits;  // Loihi's fan-in and fan-out
  limits.compartments = core_size;
  return limits;
}

}  // namespace ganglion::kernels
