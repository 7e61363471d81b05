#pragma once
/// Always-on invariant checks (conventions: "broken internal invariant").

namespace mrnav::core {

/// Prints file, line, the failed condition and a message to stderr and aborts.
[[noreturn]] void demandFailed(const char* condition, const char* file, int line, const char* message);

}  // namespace mrnav::core

/// Aborts with file, line and message when `cond` is false; active in every build type.
#define MRNAV_DEMAND(cond, message)                                          \
  do {                                                                       \
    if (!(cond)) {                                                           \
      ::mrnav::core::demandFailed(#cond, __FILE__, __LINE__, (message));     \
    }                                                                        \
  } while (false)
