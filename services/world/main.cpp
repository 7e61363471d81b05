#include "service_kit/service_main.hpp"
#include "world/world_service.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  mrnav::world::WorldOptions world_options;
  const kit::ServiceSpec spec{"world", kit::RobotArgument::kNone, [&](CLI::App& app) {
                                app.add_option("--expect-readers", world_options.expect_readers,
                                               "recorders to wait for before starting the clock");
                              }};
  return kit::runService(argc, argv, spec, [&](kit::ServiceContext& context) {
    mrnav::world::WorldService world(context, world_options);
    return world.run();
  });
}
