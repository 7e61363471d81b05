#include "service_kit/service_main.hpp"

#include "core/config.hpp"
#include "dds/profiles.hpp"
#include "dds/security.hpp"
#include "dds/sim_clock.hpp"
#include "service_kit/logging.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

namespace mrnav::service_kit {
namespace {

std::string oneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

}  // namespace

std::uint64_t ServiceContext::seed() const { return options.seed.value_or(config.scenario.seed); }

dds::ParticipantOptions ServiceContext::participantOptions() const {
  dds::ParticipantOptions p;
  p.domain_id = options.domain_id;
  p.name = options.robot ? spec.name + "/" + std::to_string(options.robot->value) : spec.name;
  p.seed_salt = options.robot ? std::uint64_t{options.robot->value} + 1 : 0;
  if (options.seed) {
    // --seed: every run draws its own loss and delay streams (docs/links.md).
    p.seed_salt ^= *options.seed * 0x9E3779B97F4A7C15ULL;
  }
  if (!options.security_dir.empty()) {
    // Identity names of deploy/security/make-team.sh: "<process>" or "robot_<id>.<process>".
    const std::string identity =
        options.robot ? dds::robotPartition(*options.robot) + "." + spec.name : spec.name;
    p.security_dir = options.security_dir + "/" + identity;
    if (options.robot) {
      p.publish_partition = dds::robotPartition(*options.robot);
    }
  }
  return p;
}

RobotId ServiceContext::robot() const {
  if (!options.robot) {
    throw UsageError(spec.name + " serves no robot");
  }
  return *options.robot;
}

dds::ValidationContext ServiceContext::validation() const {
  dds::ValidationContext v;
  v.robots = dds::RobotRegistry::firstN(static_cast<std::uint32_t>(config.scenario.robotCount()));
  return v;
}

std::unique_ptr<dds::Clock> ServiceContext::makeClock(const dds::Participant& participant) const {
  switch (options.clock) {
    case ClockKind::kSim:
      return std::make_unique<dds::SimClock>(participant);
    case ClockKind::kWall:
      return std::make_unique<dds::WallClock>();
  }
  return std::make_unique<dds::WallClock>();
}

namespace {

/// stack.restart as deploy/lib/launch.py reads it: {"<module>": {policy, max_restarts, backoff_s}}.
nlohmann::json restartPolicies(const RestartStackConfig& restart) {
  auto one = [](const RestartPolicy& p) {
    return nlohmann::json{{"policy", p.policy}, {"max_restarts", p.max_restarts}, {"backoff_s", p.backoff_s}};
  };
  return {{"medium_horizon_planner", one(restart.planner)}, {"safe_controller", one(restart.controller)},
          {"world", one(restart.world)}, {"recorder", one(restart.recorder)}};
}

}  // namespace

int exitCodeFor(const std::exception& e) {
  if (dynamic_cast<const UsageError*>(&e) != nullptr || dynamic_cast<const core::ConfigError*>(&e) != nullptr ||
      dynamic_cast<const dds::ProfileError*>(&e) != nullptr) {
    return kExitBadConfig;
  }
  return kExitFailure;
}

int runService(int argc, char** argv, const ServiceSpec& spec,
               const std::function<int(ServiceContext&)>& body) {
  bool logging = false;
  try {
    const std::optional<ServiceOptions> options = parseOptions(argc, argv, spec);
    if (!options) {
      return kExitOk;
    }
    setupLogging(spec.name, options->robot, options->log_level);
    logging = true;
    for (const std::string& file : options->profile_files) {
      dds::loadProfileFile(file);
    }
    const StackScenario config = loadStackScenario(options->scenario_file);
    if (options->robot && options->robot->value >= config.scenario.robotCount()) {
      throw UsageError("--robot " + std::to_string(options->robot->value) + ": the scenario has " +
                       std::to_string(config.scenario.robotCount()) + " robots");
    }
    if (options->describe_only) {
      const nlohmann::json described{{"process", spec.name},
                                     {"scenario", config.scenario.name},
                                     {"robots", config.scenario.robotCount()},
                                     {"planner", config.scenario.planner.name},
                                     {"seed", options->seed.value_or(config.scenario.seed)},
                                     {"duration_s", config.scenario.duration},
                                     {"robot_modules", robotModules(config)},
                                     {"restart", restartPolicies(config.stack.restart)},
                                     {"stack", oneLine(core::describeConfig(config.stack))}};
      std::cout << described.dump() << std::endl;
      return kExitOk;
    }
    spdlog::info("config loaded: scenario '{}' ({}), {} robots, planner {}, seed {}, domain {}, profile {}, "
                 "clock {}, security {}, profiles [{}]",
                 config.scenario.name, options->scenario_file, config.scenario.robotCount(),
                 config.scenario.planner.name,
                 options->seed.value_or(config.scenario.seed), options->domain_id,
                 options->participant_profile, toString(options->clock),
                 options->security_dir.empty() ? "off" : options->security_dir,
                 fmt::join(options->profile_files, ", "));
    spdlog::info("config loaded: stack {}", oneLine(core::describeConfig(config.stack)));
    ShutdownSignal shutdown;
    PublicationTrace trace(options->trace_file);
    ServiceContext context{spec, *options, config, shutdown, trace};
    const int code = body(context);
    spdlog::info("stop: exit code {}{}", code,
                 shutdown.signalNumber() != 0 ? " after signal " + std::to_string(shutdown.signalNumber()) : "");
    return code;
  } catch (const std::exception& e) {
    const int code = exitCodeFor(e);
    if (logging) {
      spdlog::error("stop: {} (exit code {})", oneLine(e.what()), code);
    } else {
      std::cerr << spec.name << ": " << e.what() << " (exit code " << code << ")\n";
    }
    return code;
  }
}

}  // namespace mrnav::service_kit
