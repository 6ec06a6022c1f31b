// ganglion/runtime/check.h — the abort tiers of error handling: broken invariants and debug asserts.
//
// Errors come in three tiers (docs/runtime.md, "Errors"):
//   input that can be wrong (a file, a flag, a parameter)   throws ConfigError (runtime/types.h);
//   a device that fails at run time                          throws DeviceFault (runtime/types.h);
//   a broken invariant, a bug in ganglion or its caller      aborts, here.
//
//   GANGLION_CHECK(condition, message)   always on. When `condition` is false, prints
//                                        "FILE:LINE: check failed: CONDITION: MESSAGE" to stderr and
//                                        calls std::abort(). `message` is a C string literal. Use it
//                                        outside hot loops: once per call, per core, per message batch.
//   GANGLION_DCHECK(condition, message)  the same in builds without NDEBUG; in release builds the
//                                        condition is compiled but never evaluated, so it costs
//                                        nothing. Use it inside per-neuron and per-synapse loops.
//   invariant_failure(where, what)       prints "ganglion: broken invariant in WHERE: WHAT" and aborts;
//                                        for call sites that have already tested the condition.
// None of these allocates, so they are safe where allocation is not (the tick's hot path).
#pragma once

namespace ganglion::runtime {

[[noreturn]] void invariant_failure(const char* where, const char* what);
[[noreturn]] void check_failure(const char* file, int line, const char* condition, const char* message);

}  // namespace ganglion::runtime

#define GANGLION_CHECK(condition, message)                                                   \
  do {                                                                                       \
    if (!(condition)) [[unlikely]] {                                                         \
      ::ganglion::runtime::check_failure(__FILE__, __LINE__, #condition, message);           \
    }                                                                                        \
  } while (false)

#ifdef NDEBUG
#define GANGLION_DCHECK(condition, message)       \
  do {                                            \
    if (false) {                                  \
      static_cast<void>(condition);               \
      static_cast<void>(message);                 \
    }                                             \
  } while (false)
#else
#define GANGLION_DCHECK(condition, message) GANGLION_CHECK(condition, message)
#endif
