#include "dynamics/dynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/config.hpp"
#include "dynamics/state_json.hpp"

namespace mrnav::sim {

const char* toString(CommandKind kind) {
  switch (kind) {
    case CommandKind::kTrajectory:
      return "trajectory";
    case CommandKind::kMotorSpeeds:
      return "motor_speeds";
  }
  return "?";
}

const char* toString(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::kAccepted:
      return "accepted";
    case CommandOutcome::kLate:
      return "late";
    case CommandOutcome::kWrongKind:
      return "wrong_kind";
    case CommandOutcome::kInvalid:
      return "invalid";
  }
  return "?";
}

const char* toString(DynamicsNotice::Kind kind) {
  switch (kind) {
    case DynamicsNotice::Kind::kCommandTimeout:
      return "command_timeout";
    case DynamicsNotice::Kind::kCommandResumed:
      return "command_resumed";
  }
  return "?";
}

CommandOutcome Dynamics::command(std::size_t robot, RobotCommand command) {
  const CommandKind given =
      std::holds_alternative<planning::TimedTrajectory>(command) ? CommandKind::kTrajectory : CommandKind::kMotorSpeeds;
  CommandOutcome outcome = CommandOutcome::kAccepted;
  if (robot >= robot_count_) {
    outcome = CommandOutcome::kInvalid;
  } else if (given != commandKind()) {
    outcome = CommandOutcome::kWrongKind;
  } else if (const auto* trajectory = std::get_if<planning::TimedTrajectory>(&command);
             trajectory != nullptr &&
             (trajectory->trajectory.empty() || !std::isfinite(trajectory->activation_s))) {
    outcome = CommandOutcome::kInvalid;
  } else if (const auto* motors = std::get_if<MotorSpeedsCommand>(&command); motors != nullptr) {
    for (const double w : motors->speeds) {
      if (!std::isfinite(w) || w < 0.0) {
        outcome = CommandOutcome::kInvalid;
      }
    }
  }
  if (outcome == CommandOutcome::kAccepted) {
    outcome = doCommand(robot, std::move(command));
  }
  switch (outcome) {
    case CommandOutcome::kAccepted:
      ++counters_.accepted;
      break;
    case CommandOutcome::kLate:
      ++counters_.late;
      break;
    case CommandOutcome::kWrongKind:
      ++counters_.wrong_kind;
      break;
    case CommandOutcome::kInvalid:
      ++counters_.invalid;
      break;
  }
  return outcome;
}

void Dynamics::advanceTo(double t) {
  if (!std::isfinite(t) || t < time()) {
    throw std::invalid_argument("Dynamics::advanceTo: time " + std::to_string(t) +
                                " is not finite or before the current time " + std::to_string(time()));
  }
  doAdvanceTo(t);
}

RobotState Dynamics::robot(std::size_t i) const {
  if (i >= robot_count_) {
    throw std::out_of_range("Dynamics::robot: no robot " + std::to_string(i));
  }
  return doRobot(i);
}

std::vector<DynamicsNotice> Dynamics::takeNotices() { return std::exchange(notices_, {}); }

void Dynamics::notify(DynamicsNotice notice) { notices_.push_back(notice); }

nlohmann::json Dynamics::saveState() const {
  const DynamicsCounters& c = counters_;
  return nlohmann::json{{"kind", toString(kind())},
                        {"robot_count", robot_count_},
                        {"counters",
                         {{"accepted", c.accepted},
                          {"late", c.late},
                          {"wrong_kind", c.wrong_kind},
                          {"invalid", c.invalid},
                          {"activated", c.activated},
                          {"command_timeouts", c.command_timeouts},
                          {"command_resumes", c.command_resumes}}},
                        {"state", doSaveState()}};
}

void Dynamics::restoreState(const nlohmann::json& state) {
  using namespace state_json;
  const std::string where = "dynamics";
  const nlohmann::json& kind_name = field(state, "kind", where);
  if (!kind_name.is_string() || kind_name.get<std::string>() != toString(kind())) {
    throw CheckpointError(where + ".kind: " + kind_name.dump() + ", this world runs " + toString(kind()) +
                          " dynamics");
  }
  const std::uint64_t robots = count(state, "robot_count", where);
  if (robots != robot_count_) {
    throw CheckpointError(where + ".robot_count: " + std::to_string(robots) + " robots, this world has " +
                          std::to_string(robot_count_));
  }
  const nlohmann::json& c = field(state, "counters", where);
  const std::string at = where + ".counters";
  DynamicsCounters counters;
  counters.accepted = count(c, "accepted", at);
  counters.late = count(c, "late", at);
  counters.wrong_kind = count(c, "wrong_kind", at);
  counters.invalid = count(c, "invalid", at);
  counters.activated = count(c, "activated", at);
  counters.command_timeouts = count(c, "command_timeouts", at);
  counters.command_resumes = count(c, "command_resumes", at);
  doRestoreState(field(state, "state", where));
  counters_ = counters;
  notices_.clear();
}

}  // namespace mrnav::sim
