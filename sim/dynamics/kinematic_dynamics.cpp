#include "dynamics/kinematic_dynamics.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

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
  auto& trajectory = std::get<splines::TimedTrajectory>(command);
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
