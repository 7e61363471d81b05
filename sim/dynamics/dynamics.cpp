#include "dynamics/dynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/config.hpp"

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

}  // namespace mrnav::sim
