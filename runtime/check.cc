#include "runtime/check.h"

#include <cstdio>
#include <cstdlib>

namespace ganglion::runtime {

void invariant_failure(const char* where, const char* what) {
  std::fprintf(stderr, "ganglion: broken invariant in %s: %s\n", where, what);
  std::abort();
}

void check_failure(const char* file, int line, const char* condition, const char* message) {
  std::fprintf(stderr, "%s:%d: check failed: %s: %s\n", file, line, condition, message);
  std::abort();
}

}  // namespace ganglion::runtime
