#include "service_kit/dsht_guard.hpp"

namespace mrnav::service_kit {

bool mayPlanWith(const planning::dsht::ActiveSet& active, const planning::dsht::HyperplaneTrajectories& dsht,
                 std::size_t team_size) {
  return active.ready() && dsht.teammates().size() + 1 >= team_size;
}

}  // namespace mrnav::service_kit
