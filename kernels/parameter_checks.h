// ganglion/kernels/parameter_checks.h — the helpers the models' validate() functions share.
//
//   require(ok, where, field, what)  throws ConfigError(where, field, what) when `ok` is false
//   got(v)                           "got <v>", the tail of a message that quotes the bad value
#pragma once

#include <string>
#include <string_view>

#include "runtime/types.h"

namespace ganglion::kernels::detail {

inline void require(bool ok, std::string_view where, const char* field, const std::string& what) {
  if (!ok) throw ConfigError(std::string(where), field, what);
}

inline std::string got(double v) { return "got " + std::to_string(v); }

}  // namespace ganglion::kernels::detail
