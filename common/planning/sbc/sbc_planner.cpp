#include "planning/sbc/sbc_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "planning/bvc/integrator_mpc.hpp"
#include "planning/dream/goal_selection.hpp"

namespace mrnav::planning::sbc {
namespace {

/// Radius of the smallest sphere containing `box` (Sec. 6.4.3.3) [m].
double boundingRadius(const geometry::AlignedBox& box) { return 0.5 * box.size().norm(); }

control::SbcConfig barrierConfig(const SbcPlannerConfig& c, const RobotTask& task) {
  if (task.max_derivative.size() < 2 || !(task.max_derivative[1] > 0.0) ||
      !(task.max_derivative[0] > 0.0) || !std::isfinite(task.max_derivative[1])) {
    throw std::invalid_argument(
        "sbc: the task needs gamma_1 > 0 and a finite gamma_2 > 0 (robots.max_derivative): the barrier "
        "certificates bound the acceleration");
  }
  control::SbcConfig b;
  b.max_acceleration = task.max_derivative[1] / std::sqrt(3.0);
  b.teammate_max_acceleration = 0.0;  // homogeneous team: the ego's own bound
  b.gamma = c.gamma;
  b.margin = c.margin;
  b.sensing_range = c.sensing_range;
  b.solver = c.solver;
  return b;
}

}  // namespace

void SbcPlannerConfig::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  const auto positive = [&](double value, const char* key) {
    out.require(std::isfinite(value) && value > 0.0, joinPath(path, key), "finite and > 0", value);
  };
  positive(replanning_period, "replanning_period");
  positive(horizon, "horizon");
  positive(control_step, "control_step");
  positive(desired_horizon, "desired_horizon");
  positive(desired_sampling_step, "desired_sampling_step");
  positive(position_gain, "position_gain");
  positive(velocity_gain, "velocity_gain");
  positive(max_speed, "max_speed");
  positive(gamma, "gamma");
  positive(sensing_range, "sensing_range");
  out.require(std::max(horizon, replanning_period) / std::max(control_step, 1e-12) <= 100000.0,
              joinPath(path, "control_step"), ">= max(horizon, replanning_period) / 100000",
              control_step);
  out.require(existence_threshold >= 0.0 && existence_threshold <= 1.0,
              joinPath(path, "existence_threshold"), "in [0, 1]", existence_threshold);
  out.require(std::isfinite(margin) && margin >= 0.0, joinPath(path, "margin"), "finite and >= 0",
              margin);
  control::SbcConfig solver_only;
  solver_only.solver = solver;
  core::Violations solver_check;
  solver_only.validate(solver_check, "");
  out.require(solver_check.empty(), joinPath(path, "solver"),
              "active_set or a qp backend name (mrnav_ipm, alglib_dense_ipm, ...)", solver);
}

SbcPlanner::SbcPlanner(RobotTask task, SbcPlannerConfig config)
    : Planner(std::move(task)),
      config_(core::validated(std::move(config))),
      filter_(barrierConfig(config_, this->task())),
      shape_offset_(this->task().shape.center()),
      shape_radius_(boundingRadius(this->task().shape)),
      max_speed_(std::min(config_.max_speed, this->task().max_derivative[0])),
      duration_(std::max(config_.horizon, config_.replanning_period)),
      steps_(std::max(1, static_cast<int>(std::ceil(duration_ / config_.control_step - 1e-9)))) {
  if (this->task().continuity != 1 && this->task().continuity != 2) {
    throw std::invalid_argument("sbc: continuity must be 1 or 2 (double integrator), got " +
                                std::to_string(this->task().continuity));
  }
  if (this->task().desired.empty()) {
    throw std::invalid_argument("sbc: empty desired trajectory");
  }
}

void SbcPlanner::staticSpheres(const Snapshot& snapshot, std::vector<control::SbcNeighbour>& out) {
  if (snapshot.obstacles == nullptr) {
    return;
  }
  // Every box the rollout can come within sensing range of: the robot's reach over the horizon
  // at full acceleration plus the sensing range.
  const double h = duration_;
  const double reach =
      snapshot.state[1].norm() * h + 0.5 * task().max_derivative[1] * h * h + config_.sensing_range;
  boxes_.clear();
  snapshot.obstacles->boxesIntersecting(task().shape.translated(snapshot.state[0]).inflated(reach),
                                        boxes_);
  for (const map::ObstacleBox& b : boxes_) {
    if (b.existence_probability < config_.existence_threshold) {
      continue;
    }
    // An octree leaf (a cube) gives its smallest bounding sphere, as in Sec. 6.4.3.3; a pruned
    // non-cubic box is covered by the spheres of near-cubic cells instead of one huge sphere.
    const std::vector<control::SbcNeighbour> cover =
        control::coveringSpheres(b.box.min(), b.box.max());
    out.insert(out.end(), cover.begin(), cover.end());
  }
}

void SbcPlanner::movingSpheres(const Snapshot& snapshot, std::vector<control::SbcNeighbour>& out) {
  std::map<RobotId, TeammateTrack> tracks;
  for (const SensedRobot& r : snapshot.robots) {
    TeammateTrack track{snapshot.time, r.shape.center(), Vector3::Zero()};
    const auto previous = teammates_.find(r.id);
    if (previous != teammates_.end()) {
      const double dt = snapshot.time - previous->second.time;
      track.velocity = dt > 1e-9 ? Vector3((track.center - previous->second.center) / dt)
                                 : previous->second.velocity;
      if (dt <= 1e-9) {
        track.time = previous->second.time;
        track.center = previous->second.center;
      }
    }
    tracks[r.id] = track;
    control::SbcNeighbour n;
    n.kind = control::NeighbourKind::kTeammate;
    n.position = r.shape.center();
    n.velocity = track.velocity;
    n.radius = boundingRadius(r.shape);
    out.push_back(n);
  }
  teammates_ = std::move(tracks);
  for (const DynamicObstacle& d : snapshot.dynamic_obstacles) {
    control::SbcNeighbour n;
    n.kind = control::NeighbourKind::kDynamicObstacle;
    n.position = d.position + d.shape.center();
    n.velocity = d.velocity;
    n.radius = boundingRadius(d.shape);
    out.push_back(n);
  }
}

PlanResult SbcPlanner::doPlan(const Snapshot& snapshot, const core::StopCondition& stop) {
  PlanResult result;
  diagnostics_ = SbcDiagnostics{};
  if (stop.stopRequested()) {
    result.status = PlanStatus::kTimeLimit;
    result.message = "stop requested before goal selection";
    return result;
  }
  core::Stopwatch watch;
  const Vector3& p0 = snapshot.state[0];
  diagnostics_.goal = dream::selectGoal(task().desired, task().shape, snapshot.obstacles, p0,
                                        config_.desired_horizon, config_.existence_threshold,
                                        config_.desired_sampling_step, boxes_)
                          .goal;
  result.stages.push_back({"goal_selection", watch.elapsedS()});

  watch.restart();
  std::vector<control::SbcNeighbour> fixed;
  staticSpheres(snapshot, fixed);
  std::vector<control::SbcNeighbour> moving;
  movingSpheres(snapshot, moving);
  diagnostics_.neighbours = static_cast<int>(fixed.size() + moving.size());
  std::vector<control::SbcNeighbour> neighbours = fixed;
  neighbours.insert(neighbours.end(), moving.begin(), moving.end());
  result.stages.push_back({"neighbours", watch.elapsedS()});

  watch.restart();
  const int continuity = task().continuity;
  const int steps = steps_;
  const double dt = duration_ / steps;
  const bvc::IntegratorChain chain = bvc::IntegratorChain::forContinuity(continuity, dt);
  const double gamma_1 = task().max_derivative[0];
  const double gamma_2 = task().max_derivative[1];
  std::vector<Vector3> state(snapshot.state.begin(), snapshot.state.begin() + continuity + 1);
  std::vector<splines::Bezier> pieces;
  pieces.reserve(static_cast<std::size_t>(steps));
  diagnostics_.min_h = std::numeric_limits<double>::infinity();
  bool first_braked = false;
  for (int k = 0; k < steps; ++k) {
    if (stop.stopRequested()) {
      result.status = PlanStatus::kTimeLimit;
      result.message = "stop requested after " + std::to_string(k) + " of " +
                       std::to_string(steps) + " control steps";
      return result;
    }
    const double t = k * dt;
    const Vector3& p = state[0];
    const Vector3& v = state[1];
    for (std::size_t j = fixed.size(); j < neighbours.size(); ++j) {
      const control::SbcNeighbour& m = moving[j - fixed.size()];
      neighbours[j].position = m.position + t * m.velocity;
    }
    // Nominal controller: velocity reference towards the selected goal, capped at max_speed.
    Vector3 v_ref = config_.position_gain * (diagnostics_.goal - p);
    if (v_ref.norm() > max_speed_) {
      v_ref *= max_speed_ / v_ref.norm();
    }
    // Saturated to the filter's box, so that the filter reports only barrier modifications.
    const double alpha = filter_.config().max_acceleration;
    const Vector3 nominal = (config_.velocity_gain * (v_ref - v)).cwiseMax(-alpha).cwiseMin(alpha);
    const control::SbcResult safe =
        filter_.filter(control::SbcEgo{p + shape_offset_, v, shape_radius_}, nominal, neighbours);
    Vector3 u = safe.acceleration;
    diagnostics_.modified_steps += safe.status == control::SbcStatus::kModified ? 1 : 0;
    diagnostics_.braking_steps += safe.status == control::SbcStatus::kBraking ? 1 : 0;
    diagnostics_.min_h = std::min(diagnostics_.min_h, safe.min_h);
    first_braked = first_braked || (k == 0 && safe.status == control::SbcStatus::kBraking);
    // Keep the speed within gamma_1: remove the part of u that would push it beyond.
    const double speed = v.norm();
    if (speed > 1e-9) {
      const Vector3 along = v / speed;
      const double drive = continuity == 2 ? 0.5 * (state[2] + u).dot(along) : u.dot(along);
      const double excess = speed + drive * dt - gamma_1;
      if (excess > 0.0) {
        u -= (continuity == 2 ? 2.0 : 1.0) * (excess / dt) * along;
        if (u.norm() > gamma_2) {
          u *= gamma_2 / u.norm();
        }
      }
    }
    // Continuity 1: u is held over the step; continuity 2: the acceleration ramps to u (held jerk).
    const Vector3 input = continuity == 2 ? Vector3((u - state[2]) / dt) : u;
    pieces.push_back(chain.stepCurve(state, input));
    state = chain.step(state, input);
    ++diagnostics_.steps;
  }
  result.stages.push_back({"rollout", watch.elapsedS()});
  result.trajectory = splines::PiecewiseBezier(std::move(pieces));
  result.status = PlanStatus::kSuccess;
  if (first_braked) {
    result.fallback = true;
    result.message = "barrier QP infeasible at the current state: braking";
  }
  return result;
}

}  // namespace mrnav::planning::sbc
