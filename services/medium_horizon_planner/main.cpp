#include "medium_horizon_planner/planner_service.hpp"
#include "service_kit/service_main.hpp"

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  const kit::ServiceSpec spec{"medium_horizon_planner", kit::RobotArgument::kRequired, {}};
  return kit::runService(argc, argv, spec, [](kit::ServiceContext& context) {
    mrnav::mhp::PlannerService service(context);
    return service.run();
  });
}
