#include "planning/bvc/ebvc_planner.hpp"

#include "geometry/convex_polytope.hpp"
#include "map/obstacle_map.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace mrnav::planning::bvc {

void EbvcConfig::validate(core::Violations& out, const std::string& path) const {
  using core::joinPath;
  out.require(horizon_steps >= 1 && horizon_steps <= 10000, joinPath(path, "horizon_steps"),
              "in [1, 10000]", horizon_steps);
  out.require(time_step > 0.0 && std::isfinite(time_step), joinPath(path, "time_step"),
              "finite and > 0", time_step);
  out.require(first_goal_weight >= 0.0 && std::isfinite(first_goal_weight),
              joinPath(path, "first_goal_weight"), "finite and >= 0", first_goal_weight);
  out.require(goal_weight >= 0.0 && std::isfinite(goal_weight), joinPath(path, "goal_weight"),
              "finite and >= 0", goal_weight);
  out.require(input_weight > 0.0 && std::isfinite(input_weight), joinPath(path, "input_weight"),
              "finite and > 0", input_weight);
  out.require(obstacle_check_distance >= 0.0 && std::isfinite(obstacle_check_distance),
              joinPath(path, "obstacle_check_distance"), "finite and >= 0",
              obstacle_check_distance);
  out.require(robot_check_distance >= 0.0 && std::isfinite(robot_check_distance),
              joinPath(path, "robot_check_distance"), "finite and >= 0", robot_check_distance);
  out.require(axis_limit_fraction > 0.0 && axis_limit_fraction <= 1.0,
              joinPath(path, "axis_limit_fraction"), "in (0, 1]", axis_limit_fraction);
  out.require(constraint_tolerance >= 0.0 && constraint_tolerance <= 1e-2,
              joinPath(path, "constraint_tolerance"), "in [0, 1e-2]", constraint_tolerance);
}

EbvcPlanner::EbvcPlanner(RobotTask task, EbvcConfig config)
    : Planner(std::move(task)),
      config_(core::validated(std::move(config))),
      chain_(IntegratorChain::forContinuity(this->task().continuity, config_.time_step)),
      position_bounds_(geometry::shrinkWorkspace(this->task().workspace, this->task().shape)),
      sphere_(enclosingSphere(this->task().shape)),
      solver_(qp::makeSolver(config_.qp)) {
  // Sec. 4.6.3.3: the state and input bounds obey the robot's dynamic limits; derivative k of
  // position (state for k <= continuity, input for k = continuity + 1) gets the per-axis bound
  // fraction * gamma_k, and no bound when the task gives no gamma_k.
  const auto& gamma = this->task().max_derivative;
  for (int k = 1; k <= chain_.order(); ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    derivative_limits_.push_back(i < gamma.size() ? config_.axis_limit_fraction * gamma[i]
                                                  : std::numeric_limits<double>::infinity());
  }
}

EbvcPlanner::~EbvcPlanner() = default;

std::optional<BufferedVoronoiCell> EbvcPlanner::cell(const Snapshot& snapshot) const {
  const Vector3& position = snapshot.state.front();
  const Sphere self{position + sphere_.center, sphere_.radius};
  // Sites: the enclosing spheres of the other robots and, as robots (Sec. 4.6.3.1), of the octree
  // leaf boxes; only those within the check distances of the robot's sphere count (l. 3155).
  std::vector<Sphere> robots;
  for (const auto& robot : snapshot.robots) {
    if (robot.id == task().id) {
      continue;
    }
    const Sphere other = enclosingSphere(robot.shape);
    if (surfaceDistance(self, other) <= config_.robot_check_distance) {
      robots.push_back(other);
    }
  }
  std::vector<Sphere> obstacles;
  if (snapshot.obstacles != nullptr) {
    // Every leaf box has edge resolution(), so this cube holds every leaf whose sphere is in reach.
    const double leaf_radius = 0.5 * std::sqrt(3.0) * snapshot.obstacles->resolution();
    const double reach = self.radius + config_.obstacle_check_distance + leaf_radius;
    const auto query =
        geometry::AlignedBox::fromCenterSize(self.center, Vector3::Constant(2.0 * reach));
    std::vector<map::ObstacleBox> boxes;
    snapshot.obstacles->boxesIntersecting(query, boxes);
    for (const auto& obstacle : boxes) {
      const Sphere other = enclosingSphere(obstacle.box);
      if (surfaceDistance(self, other) <= config_.obstacle_check_distance) {
        obstacles.push_back(other);
      }
    }
  }
  return bufferedVoronoiCell(position, sphere_, robots, obstacles);
}

PlanResult EbvcPlanner::doPlan(const Snapshot& snapshot, const core::StopCondition& stop) {
  PlanResult result;
  if (stop.stopRequested()) {
    result.status = PlanStatus::kTimeLimit;
    result.message = "stop requested before planning";
    return result;
  }

  core::Stopwatch watch;
  const auto voronoi = cell(snapshot);
  result.stages.push_back({"voronoi_cell", watch.elapsedS()});
  if (!voronoi) {
    result.status = PlanStatus::kOptimizationFailed;
    result.message =
        "the robot's sphere centre coincides with a Voronoi site: the cell is undefined";
    return result;
  }

  const int m = config_.horizon_steps;
  MpcProblem problem;
  problem.steps = m;
  problem.initial_state = snapshot.state;
  // Sec. 4.6.3.1: every position is pulled towards d(T~ + M dt), the robot's position after the
  // horizon if it could follow the desired trajectory perfectly (clamped at the end of d).
  problem.goal = task().desired.eval(snapshot.time + m * config_.time_step);
  problem.goal_weights.assign(static_cast<std::size_t>(m), config_.goal_weight);
  problem.goal_weights.front() = config_.first_goal_weight;
  problem.input_weights.assign(static_cast<std::size_t>(m), config_.input_weight);
  problem.cell = voronoi->faces;
  problem.position_bounds = position_bounds_;
  problem.derivative_limits = derivative_limits_;
  problem.tolerance = config_.constraint_tolerance;

  MpcSolution solution = solveMpc(chain_, problem, *solver_, stop);
  std::ostringstream detail;
  detail << "cell " << voronoi->num_robot_faces << " robot + " << voronoi->num_obstacle_faces
         << " obstacle faces; qp " << solution.num_variables << " variables, "
         << solution.num_constraints << " rows, " << solution.qp.iterations << " iterations";
  toPlanResult(std::move(solution), detail.str(), result);
  return result;
}

}  // namespace mrnav::planning::bvc
