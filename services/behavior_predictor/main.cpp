#include "behavior_predictor/behavior_predictor_service.hpp"
#include "service_kit/service_main.hpp"

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  const kit::ServiceSpec spec{"behavior_predictor", kit::RobotArgument::kRequired, {}};
  return kit::runService(argc, argv, spec, [](kit::ServiceContext& context) {
    mrnav::behavior_predictor::BehaviorPredictorService service(context);
    return service.run();
  });
}
