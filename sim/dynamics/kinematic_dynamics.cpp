#include "dynamics/kinematic_dynamics.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "dynamics/state_json.hpp"

namespace mrnav::sim {
namespace {
constexpr double kTimeEpsilon = 1e-9;
}  // namespace

KinematicDynamics::KinematicDynamics(const Points& starts, ObstacleSwarm obstacles)
    : Dynamics(starts.size()), obstacles_(std::move(obstacles)) {
  if (obstacles_.time() != 0.0) {
    throw std::invalid_argument("KinematicDynamics: the obstacle swarm must start at t = 0");
  }
  for (const Vector3& s : starts) {
    motions_.emplace_back(s);
  }
}

double KinematicDynamics::speedBound(double until) const {
  double bound = obstacles_.maxSpeed();
  for (const RobotMotion& m : motions_) {
    bound = std::max(bound, m.speedBound(until));
  }
  return bound;
}

CommandOutcome KinematicDynamics::doCommand(std::size_t robot, RobotCommand command) {
  auto& trajectory = std::get<planning::TimedTrajectory>(command);
  if (trajectory.activation_s < time_ - kTimeEpsilon) {
    return CommandOutcome::kLate;
  }
  RobotMotion& motion = motions_[robot];
  motion.enqueue(std::move(trajectory));
  if (motion.activate(time_)) {
    ++counters_.activated;
  }
  return CommandOutcome::kAccepted;
}

void KinematicDynamics::doAdvanceTo(double t) {
  for (RobotMotion& m : motions_) {
    if (m.activate(t)) {
      ++counters_.activated;
    }
  }
  if (obstacles_.size() > 0) {
    Points positions;
    Points velocities;
    for (const RobotMotion& m : motions_) {
      positions.push_back(m.derivative(t, 0));
      velocities.push_back(m.derivative(t, 1));
    }
    obstacles_.advanceTo(t, positions, velocities);
  }
  time_ = t;
}

RobotState KinematicDynamics::doRobot(std::size_t i) const {
  const RobotMotion& m = motions_[i];
  RobotState s;
  s.position = m.derivative(time_, 0);
  s.velocity = m.derivative(time_, 1);
  s.acceleration = m.derivative(time_, 2);
  return s;
}

}  // namespace mrnav::sim

namespace mrnav::sim {

using nlohmann::json;
using namespace state_json;

json KinematicDynamics::doSaveState() const {
  json robots = json::array();
  for (const RobotMotion& m : motions_) {
    json pending = json::array();
    for (const planning::TimedTrajectory& p : m.pending()) {
      pending.push_back(trajectoryToJson(p));
    }
    robots.push_back(json{{"hold", vec(m.hold())},
                          {"active", m.active() ? trajectoryToJson(*m.active()) : json()},
                          {"pending", pending}});
  }
  return json{{"time_s", time_}, {"robots", robots}, {"obstacles", obstacles_.saveState()}};
}

void KinematicDynamics::doRestoreState(const json& state) {
  const std::string where = "dynamics.state";
  const double t = number(state, "time_s", where);
  if (t < 0.0) {
    throw CheckpointError(where + ".time_s: " + std::to_string(t) + " < 0");
  }
  const json& robots = array(state, "robots", where);
  if (robots.size() != motions_.size()) {
    throw CheckpointError(where + ".robots: " + std::to_string(robots.size()) + " robots, the scenario has " +
                          std::to_string(motions_.size()));
  }
  std::vector<RobotMotion> motions;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string at = where + ".robots[" + std::to_string(i) + "]";
    std::optional<planning::TimedTrajectory> active;
    const json& a = field(robots[i], "active", at);
    if (!a.is_null()) {
      active = trajectoryFromJson(a, at + ".active");
    }
    std::vector<planning::TimedTrajectory> pending;
    const json& queue = array(robots[i], "pending", at);
    for (std::size_t k = 0; k < queue.size(); ++k) {
      pending.push_back(trajectoryFromJson(queue[k], at + ".pending[" + std::to_string(k) + "]"));
    }
    motions.emplace_back(vec(robots[i], "hold", at), std::move(active), std::move(pending));
  }
  ObstacleSwarm obstacles = obstacles_;
  obstacles.restoreState(field(state, "obstacles", where), t);
  motions_ = std::move(motions);
  obstacles_ = std::move(obstacles);
  time_ = t;
}

}  // namespace mrnav::sim
