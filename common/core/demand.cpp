#include "core/demand.hpp"

#include <cstdio>
#include <cstdlib>

namespace mrnav::core {

void demandFailed(const char* condition, const char* file, int line, const char* message) {
  std::fprintf(stderr, "MRNAV_DEMAND failed: %s\n  at %s:%d\n  %s\n", condition, file, line,
               message != nullptr ? message : "");
  std::fflush(stderr);
  std::abort();
}

}  // namespace mrnav::core
