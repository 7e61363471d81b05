#include "service_kit/options.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <map>

namespace mrnav::service_kit {

const char* toString(ClockKind kind) {
  switch (kind) {
    case ClockKind::kSim:
      return "sim";
    case ClockKind::kWall:
      return "wall";
  }
  return "?";
}

std::optional<ServiceOptions> parseOptions(int argc, char** argv, const ServiceSpec& spec) {
  ServiceOptions o;
  CLI::App app{"MRNAV " + spec.name + " (docs/deploy.md)", spec.name};
  app.add_option("--scenario", o.scenario_file, "scenario YAML file")->required()->check(CLI::ExistingFile);
  std::uint32_t robot = 0;
  CLI::Option* robot_option = app.add_option("--robot", robot, "robot id this process serves");
  if (spec.robot == RobotArgument::kRequired) {
    robot_option->required();
  }
  app.add_option("--profile-file", o.profile_files, "QoS profile XML file (repeatable)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--profile", o.participant_profile, "participant profile name")->capture_default_str();
  app.add_option("--radio-profile", o.radio_profile,
                 "participant profile of the inter-robot radio (default: --profile)");
  app.add_option("--domain", o.domain_id, "DDS domain id [0, 232]")->capture_default_str()->check(CLI::Range(0, 232));
  std::uint64_t seed = 0;
  CLI::Option* seed_option = app.add_option("--seed", seed, "run seed (default: scenario seed)");
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error")
      ->capture_default_str()
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  const std::map<std::string, ClockKind> clocks{{"sim", ClockKind::kSim}, {"wall", ClockKind::kWall}};
  app.add_option("--clock", o.clock, "time source: sim (world clock topic) or wall")
      ->transform(CLI::CheckedTransformer(clocks));
  app.add_option("--security", o.security_dir,
                 "DDS Security team directory (deploy/security/make-team.sh); the process uses its "
                 "identity's subdirectory (docs/security.md)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--trace", o.trace_file, "write one JSON line per own publication to this file");
  app.add_flag("--describe-config", o.describe_only,
               "print the effective configuration as one JSON line and exit");
  if (spec.extra_options) {
    spec.extra_options(app);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    app.exit(e);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    throw UsageError(std::string(e.what()) + " (run with --help)");
  }
  if (robot_option->count() > 0) {
    o.robot = RobotId{robot};
  }
  if (seed_option->count() > 0) {
    o.seed = seed;
  }
  return o;
}

}  // namespace mrnav::service_kit
