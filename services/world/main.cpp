#include "dynamics/checkpoint.hpp"
#include "service_kit/service_main.hpp"
#include "world/world_service.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  mrnav::world::WorldOptions world_options;
  std::string resume_file;
  const kit::ServiceSpec spec{"world", kit::RobotArgument::kNone, [&](CLI::App& app) {
                                app.add_option("--expect-readers", world_options.expect_readers,
                                               "recorders to wait for before starting the clock");
                                app.add_option("--checkpoint", world_options.checkpoint,
                                               "checkpoint file to write every stack.world.checkpoint_period_s "
                                               "(docs/faults.md)");
                                app.add_option("--resume", resume_file,
                                               "checkpoint file to resume the run from (a restarted world)");
                              }};
  return kit::runService(argc, argv, spec, [&](kit::ServiceContext& context) {
    if (!resume_file.empty()) {
      try {
        world_options.resume = mrnav::sim::readCheckpointFile(resume_file);
        world_options.resume_file = resume_file;
      } catch (const mrnav::sim::CheckpointError& e) {
        throw kit::UsageError(std::string("--resume: ") + e.what());
      }
    }
    mrnav::world::WorldService world(context, world_options);
    return world.run();
  });
}
