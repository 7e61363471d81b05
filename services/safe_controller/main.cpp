#include "safe_controller/safe_controller.hpp"
#include "service_kit/service_main.hpp"

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  const kit::ServiceSpec spec{"safe_controller", kit::RobotArgument::kRequired, {}};
  return kit::runService(argc, argv, spec, [](kit::ServiceContext& context) {
    mrnav::safe_controller::SafeController service(context);
    return service.run();
  });
}
