#include "planning/bvc/bvc_planner.hpp"

#include "geometry/convex_polytope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace mrnav::planning::bvc {

namespace {

/// The ego robot's sphere at the origin: radius r around the shape centre, or the enclosing
/// sphere of the shape when r = 0.
Sphere egoSphere(const geometry::AlignedBox& shape, double radius) {
  const Sphere enclosing = enclosingSphere(shape);
  if (radius <= 0.0) {
    return enclosing;
  }
  if (radius < enclosing.radius - 1e-12) {
    std::ostringstream msg;
    msg << "BvcPlanner: robot_radius " << radius
        << " m does not contain the robot shape (enclosing radius " << enclosing.radius << " m)";
    throw std::invalid_argument(msg.str());
  }
  return Sphere{enclosing.center, radius};
}


}  // namespace

void BvcConfig::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  out.require(horizon_steps >= 1 && horizon_steps <= 10000, joinPath(path, "horizon_steps"),
              "in [1, 10000]", horizon_steps);
  out.require(time_step > 0.0 && std::isfinite(time_step), joinPath(path, "time_step"),
              "finite and > 0", time_step);
  out.require(goal_weight >= 0.0 && std::isfinite(goal_weight), joinPath(path, "goal_weight"),
              "finite and >= 0", goal_weight);
  out.require(input_weight > 0.0 && std::isfinite(input_weight), joinPath(path, "input_weight"),
              "finite and > 0", input_weight);
  for (std::size_t k = 0; k < axis_limits.size(); ++k) {
    out.require(axis_limits[k] > 0.0 && std::isfinite(axis_limits[k]),
                joinPath(path, "axis_limits") + "[" + std::to_string(k) + "]", "finite and > 0",
                axis_limits[k]);
  }
  out.require(robot_radius >= 0.0 && robot_radius <= 100.0, joinPath(path, "robot_radius"),
              "in [0, 100]", robot_radius);
  out.require(right_hand_offset >= 0.0 && right_hand_offset <= 100.0,
              joinPath(path, "right_hand_offset"), "in [0, 100]", right_hand_offset);
  out.require(stall_climb >= 0.0 && stall_climb <= 100.0, joinPath(path, "stall_climb"),
              "in [0, 100]", stall_climb);
  out.require(stall_window > 0.0 && std::isfinite(stall_window), joinPath(path, "stall_window"),
              "finite and > 0", stall_window);
  out.require(stall_distance > 0.0 && std::isfinite(stall_distance),
              joinPath(path, "stall_distance"), "finite and > 0", stall_distance);
  out.require(constraint_tolerance >= 0.0 && constraint_tolerance <= 1e-2,
              joinPath(path, "constraint_tolerance"), "in [0, 1e-2]", constraint_tolerance);
}

BvcPlanner::BvcPlanner(RobotTask task, BvcConfig config, TeammateSource source)
    : Planner(std::move(task)),
      config_(core::validated(std::move(config))),
      source_(source),
      chain_(IntegratorChain::forContinuity(this->task().continuity, config_.time_step)),
      sphere_(egoSphere(this->task().shape, config_.robot_radius)),
      true_radius_(enclosingSphere(this->task().shape).radius),
      position_bounds_(geometry::shrinkWorkspace(
          this->task().workspace,
          geometry::AlignedBox::fromCenterSize(sphere_.center,
                                               Vector3::Constant(2.0 * sphere_.radius)))),
      solver_(qp::makeSolver(config_.qp)),
      stall_(config_.stall_window, config_.stall_distance) {
  // Sec. 5.6.3: per-axis bounds on velocity and acceleration; the task's norm limits gamma_k
  // hold as well when every axis stays within gamma_k / sqrt 3.
  const auto& gamma = this->task().max_derivative;
  for (int k = 1; k <= chain_.order(); ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    double limit = std::numeric_limits<double>::infinity();
    if (i < config_.axis_limits.size()) {
      limit = config_.axis_limits[i];
    }
    if (i < gamma.size()) {
      limit = std::min(limit, gamma[i] / std::sqrt(3.0));
    }
    derivative_limits_.push_back(limit);
  }
}

BvcPlanner::~BvcPlanner() = default;

const char* BvcPlanner::name() const {
  return source_ == TeammateSource::kVoronoiCell ? "bvc" : "async_bvc";
}

std::optional<std::vector<geometry::Hyperplane>> BvcPlanner::faces(
    const Snapshot& snapshot) const {
  const Vector3& position = snapshot.state.front();
  if (source_ == TeammateSource::kVoronoiCell) {
    // Sec. 5.6.1: the Voronoi cell of the robot against every sensed robot, buffered by the
    // radii (bufferedVoronoiHalfSpace splits the pair's radius sum equally).
    std::vector<Sphere> robots;
    robots.reserve(snapshot.robots.size());
    for (const SensedRobot& robot : snapshot.robots) {
      if (robot.id == task().id) {
        continue;
      }
      Sphere other = enclosingSphere(robot.shape);
      if (config_.robot_radius > 0.0) {
        other.radius = config_.robot_radius;
      }
      robots.push_back(other);
    }
    auto cell = bufferedVoronoiCell(position, sphere_, robots, {});
    if (!cell) {
      return std::nullopt;
    }
    return std::move(cell->faces);
  }
  // Sec. 5.6.2: R_i(p_k) in H-_ij(t) for every stored t, i.e. the sphere centre p + c0 at least
  // r inside the plane: n.p + (a + n.c0 + r) <= 0 (|n| = 1).
  std::vector<geometry::Hyperplane> out;
  out.reserve(snapshot.teammate_constraints.size());
  for (const TeammateConstraint& c : snapshot.teammate_constraints) {
    const geometry::Hyperplane& h = c.plane;
    out.emplace_back(h.normal(), h.offset() + h.normal().dot(sphere_.center) + sphere_.radius);
  }
  return out;
}

PlanResult BvcPlanner::doPlan(const Snapshot& snapshot, const core::StopCondition& stop) {
  PlanResult result;
  if (stop.stopRequested()) {
    result.status = PlanStatus::kTimeLimit;
    result.message = "stop requested before planning";
    return result;
  }

  core::Stopwatch watch;
  auto cell = faces(snapshot);
  result.stages.push_back({"constraints", watch.elapsedS()});
  if (!cell) {
    result.status = PlanStatus::kOptimizationFailed;
    result.message =
        "the robot's sphere centre coincides with a teammate's: the Voronoi cell is undefined";
    return result;
  }
  // Sec. 5.6.4: a robot whose sphere already crosses a robot-robot plane cannot plan at all
  // until the planes change (a synchronization-induced deadlock when it lasts).
  const Vector3& position = snapshot.state.front();
  int relaxed = 0;
  for (std::size_t f = 0; f < cell->size(); ++f) {
    geometry::Hyperplane& face = (*cell)[f];
    double violation = face.signedDistance(position);
    if (config_.relax_violated_buffers && violation > 0.0) {
      // The buffer is sphere_.radius (AsyncBVC) or half the pair's radius sum (BVC); give up
      // at most the part above the true radius.
      const double give_up = std::min(violation, sphere_.radius - true_radius_);
      if (give_up > 0.0) {
        face = face.shifted(give_up);
        violation -= give_up;
        ++relaxed;
      }
    }
    if (violation > config_.constraint_tolerance) {
      result.status = PlanStatus::kOptimizationFailed;
      result.start_infeasible = true;
      std::ostringstream msg;
      msg << "current position violates robot-robot face " << f << " of " << cell->size()
          << " by " << violation << " m (Sec. 5.6.4)";
      result.message = msg.str();
      return result;
    }
  }

  const int m = config_.horizon_steps;
  MpcProblem problem;
  problem.steps = m;
  problem.initial_state = snapshot.state;
  // Sec. 5.6.1: every position is pulled towards the goal g_i (the end of d).
  problem.goal = task().desired.eval(task().desired.duration());
  if (snapshot.time < last_time_) {
    climb_until_ = -std::numeric_limits<double>::infinity();  // time went back: a new run
  }
  last_time_ = snapshot.time;
  // Progress is horizontal: the climb itself must not end the stall.
  const Vector3 flat(1.0, 1.0, 0.0);
  if (config_.stall_climb > 0.0 &&
      stall_.update(snapshot.time, position.cwiseProduct(flat), problem.goal.cwiseProduct(flat))) {
    climb_until_ = snapshot.time + config_.stall_window;
  }
  const bool climbing = snapshot.time < climb_until_;
  const Vector3 to_goal(problem.goal.x() - position.x(), problem.goal.y() - position.y(), 0.0);
  const double distance = to_goal.norm();
  if (config_.right_hand_offset > 0.0 && distance > 1e-9) {
    const Vector3 right(to_goal.y() / distance, -to_goal.x() / distance, 0.0);
    problem.goal += std::min(config_.right_hand_offset, 0.5 * distance) * right;
  }
  if (climbing) {
    problem.goal.z() += (task().id.value % 2 == 0 ? 1.0 : -1.0) * config_.stall_climb;
  }
  problem.goal_weights.assign(static_cast<std::size_t>(m), config_.goal_weight);
  problem.input_weights.assign(static_cast<std::size_t>(m), config_.input_weight);
  problem.cell = std::move(*cell);
  problem.position_bounds = position_bounds_;
  problem.derivative_limits = derivative_limits_;
  problem.tolerance = config_.constraint_tolerance;
  problem.continuous_constraints = config_.continuous_constraints;
  problem.skip_unreachable_faces = config_.continuous_constraints && config_.prune_faces;

  MpcSolution solution = solveMpc(chain_, problem, *solver_, stop);
  std::ostringstream detail;
  detail << problem.cell.size() << " robot-robot faces (" << relaxed << " relaxed"
         << (climbing ? ", stall climb" : "") << "); qp "
         << solution.num_variables << " variables, " << solution.num_constraints << " rows, " << solution.qp.iterations
         << " iterations";
  toPlanResult(std::move(solution), detail.str(), result);
  return result;
}

}  // namespace mrnav::planning::bvc
