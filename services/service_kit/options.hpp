#pragma once
/// Command-line arguments every MRNAV service process accepts (docs/deploy.md, "Processes").

#include "core/types.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace mrnav::service_kit {

/// Bad command-line arguments (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether a process serves one robot (`--robot ID` required) or the whole team.
enum class RobotArgument { kNone, kRequired };

/// Where a service takes its time from (architecture.md, "Time").
enum class ClockKind { kSim, kWall };
[[nodiscard]] const char* toString(ClockKind kind);

/// What a process is, for argument parsing and logging.
struct ServiceSpec {
  std::string name;                          ///< process name, e.g. "medium_horizon_planner"
  RobotArgument robot{RobotArgument::kNone};
  /// Adds process-specific options to the parser (called once before parsing).
  std::function<void(CLI::App&)> extra_options;
};

/// Parsed common arguments.
struct ServiceOptions {
  std::string scenario_file;                  ///< --scenario: scenario YAML
  std::optional<RobotId> robot;               ///< --robot: robot id served
  std::vector<std::string> profile_files;     ///< --profile-file: QoS XML files, loaded in order
  std::string participant_profile{"mrnav_link_clean"};  ///< --profile: participant profile
  /// --radio-profile: participant profile of the inter-robot radio, the link the planning-success
  /// signals cross (docs/links.md, "Radio and on-board links"); empty = `participant_profile`.
  std::string radio_profile;
  std::uint32_t domain_id{0};                 ///< --domain: DDS domain id, in [0, 232]
  std::optional<std::uint64_t> seed;          ///< --seed: run seed (default: the scenario's)
  std::string log_level{"info"};              ///< --log-level: trace|debug|info|warn|error
  ClockKind clock{ClockKind::kSim};           ///< --clock: sim (world's clock topic) or wall
  std::string trace_file;                     ///< --trace: JSON lines of own publications
  /// --security: team credentials directory of deploy/security/make-team.sh; the process uses
  /// its identity's subdirectory ("<process>" or "robot_<id>.<process>"). Empty = no security.
  std::string security_dir;
  /// --describe-config: print the effective configuration as one JSON line and exit.
  bool describe_only{false};
};

/// Parses argv. Returns nullopt after printing --help (exit code 0). Throws UsageError for
/// unknown options, missing required ones or malformed values.
[[nodiscard]] std::optional<ServiceOptions> parseOptions(int argc, char** argv,
                                                         const ServiceSpec& spec);

}  // namespace mrnav::service_kit
