#include "planning/rlss/trajectory_optimization.hpp"

#include "collision/separating_hyperplane.hpp"
#include "geometry/convex_polytope.hpp"
#include "planning/rlss/collision_queries.hpp"
#include "splines/bezier.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace mrnav::planning::rlss {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// p must equal e0 up to this relative tolerance.
constexpr double kStartTolerance = 1e-9;

double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) {
    r = r * static_cast<double>(n - k + i) / static_cast<double>(i);
  }
  return r;
}

double fallingFactorial(int n, int k) {
  double r = 1.0;
  for (int i = 0; i < k; ++i) {
    r *= static_cast<double>(n - i);
  }
  return r;
}

/// Tilted candidates of velocityAwareObstaclePlane() and the margin they keep [m].
constexpr int kTiltSteps = 8;
constexpr double kMinTiltMargin = 1e-3;

}  // namespace

geometry::Hyperplane velocityAwareObstaclePlane(const geometry::Hyperplane& svm,
                                                const geometry::AlignedBox& shape,
                                                const geometry::AlignedBox& region,
                                                const Vector3& p, const Vector3& velocity,
                                                const geometry::AlignedBox& obstacle,
                                                double max_braking, bool tilted) {
  const auto braking = [&](const geometry::Hyperplane& plane) {
    const geometry::Hyperplane h = collision::shiftByShape(plane, shape);
    const double w = h.normal().dot(velocity);
    if (w <= 0.0) {
      return 0.0;
    }
    const double g = -h.signedDistance(p);
    return g > 0.0 ? w * w / (2.0 * g) : std::numeric_limits<double>::infinity();
  };
  double best_braking = braking(svm);
  if (!(best_braking > max_braking)) {
    return svm;
  }
  geometry::Hyperplane best = svm;
  const auto consider = [&](const geometry::Hyperplane& plane) {
    const double b = braking(plane);
    if (b < best_braking) {
      best_braking = b;
      best = plane;
    }
  };
  consider(collision::snapToPoints(svm, obstacle));
  // Planes tilted from the SVM normal towards the velocity's orthogonal complement, snapped to
  // the obstacle, while they still separate `region` from it by kMinTiltMargin: a robot
  // sliding past a box's corner, whose SVM is the face it is about to clear, keeps a plane it
  // moves along.
  const double speed = velocity.norm();
  const Vector3& n0 = svm.normal();
  if (tilted && speed > 0.0) {
    const Vector3 u = velocity / speed;
    Vector3 across = n0 - n0.dot(u) * u;
    const double across_norm = across.norm();
    const double full = std::atan2(std::max(n0.dot(u), 0.0), across_norm);  // angle n0 -> across
    if (across_norm > 1e-9 && full > 0.0) {
      across /= across_norm;
      // Unit vector orthogonal to n0 in the plane of n0 and u, on the side of `across`.
      const Vector3 towards = (across - across.dot(n0) * n0).normalized();
      for (int k = 1; k <= kTiltSteps; ++k) {
        const double angle = full * static_cast<double>(k) / kTiltSteps;
        const Vector3 n = (std::cos(angle) * n0 + std::sin(angle) * towards).normalized();
        const double obstacle_side = -obstacle.support(-n);  // min over the obstacle of n.x
        if (region.support(n) + kMinTiltMargin <= obstacle_side) {
          consider(geometry::Hyperplane(n, -obstacle_side));
        }
      }
    }
  }
  for (int a = 0; a < 3; ++a) {
    const Vector3 axis = Vector3::Unit(a);
    if (region.max()[a] <= obstacle.min()[a]) {
      consider(geometry::Hyperplane(axis, -obstacle.min()[a]));  // x_a <= obstacle.min_a
    }
    if (region.min()[a] >= obstacle.max()[a]) {
      consider(geometry::Hyperplane(-axis, obstacle.max()[a]));  // x_a >= obstacle.max_a
    }
  }
  return best;
}

double movingPlaneDrift(double ego_speed, double other_speed, double margin) {
  const double lo = std::min(0.0, ego_speed + margin);
  const double hi = std::max(0.0, other_speed - margin);
  return std::clamp(0.5 * (ego_speed + other_speed), lo, hi);
}

Matrix3 brakingFrame(const Vector3& velocity) {
  const double speed = velocity.norm();
  const Vector3 u = speed > 1e-9 ? Vector3(velocity / speed) : Vector3::UnitX();
  // The world axis least aligned with u gives a well-conditioned first normal.
  int least = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(u[k]) < std::abs(u[least])) {
      least = k;
    }
  }
  const Vector3 v = u.cross(Vector3::Unit(least)).normalized();
  Matrix3 frame;
  frame.col(0) = u;
  frame.col(1) = v;
  frame.col(2) = u.cross(v);
  return frame;
}

const char* toString(ConstraintStatus s) {
  switch (s) {
    case ConstraintStatus::kReady:
      return "ready";
    case ConstraintStatus::kOverlap:
      return "overlap";
    case ConstraintStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

const char* toString(OptimizationStatus s) {
  switch (s) {
    case OptimizationStatus::kSolved:
      return "solved";
    case OptimizationStatus::kSolverFailed:
      return "solver_failed";
    case OptimizationStatus::kVerificationFailed:
      return "verification_failed";
    case OptimizationStatus::kStopped:
      return "stopped";
    case OptimizationStatus::kNoConstraints:
      return "no_constraints";
  }
  return "unknown";
}

TrajectoryOptimizer::TrajectoryOptimizer(const RlssConfig& config, int continuity,
                                         double max_acceleration)
    : config_(config),
      continuity_(continuity),
      braking_deceleration_(std::isfinite(max_acceleration) ? std::max(max_acceleration, 0.0)
                                                            : 0.0) {
  // Braking-reserve knots g = 0, 0.01, 0.02, 0.04, ... up to max(r~, o~) (see solve()).
  const double top = std::max(config.robot_check_distance, config.obstacle_check_distance);
  braking_knots_.push_back(0.0);
  for (double g = 0.01;; g *= 2.0) {
    braking_knots_.push_back(std::min(g, top));
    if (g >= top) {
      break;
    }
  }
  if (continuity < 0 || config.bezier_degree < 2 * continuity + 1) {
    throw std::invalid_argument(
        "TrajectoryOptimizer: bezier_degree " + std::to_string(config.bezier_degree) +
        " must be >= 2 * continuity + 1 = " + std::to_string(2 * continuity + 1));
  }
  solver_ = qp::makeSolver(config.qp);
}

TrajectoryOptimizer::~TrajectoryOptimizer() = default;

double TrajectoryOptimizer::movingPlaneMargin() const {
  return 0.5 * config_.moving_plane_braking_fraction * braking_deceleration_ *
         config_.safety_duration;
}

ConstraintReport TrajectoryOptimizer::setConstraints(const OptimizationInput& input) {
  ready_ = false;
  soft_robot_planes_ = false;
  soft_acceleration_box_ = 0.0;
  first_piece_bound_ = 0.0;
  ConstraintReport report;
  if (input.path == nullptr || input.path->endpoints.size() < 2 ||
      input.path->endpoints.size() != input.path->durations.size() + 1) {
    report.message = "discrete path must hold L >= 1 segments and L + 1 endpoints";
    return report;
  }
  if (input.state.size() != static_cast<std::size_t>(continuity_) + 1) {
    report.message = "state must hold continuity + 1 derivatives";
    return report;
  }
  const Vector3 p = input.state[0];
  if ((p - input.path->endpoints.front()).norm() > kStartTolerance * (1.0 + p.norm())) {
    report.message = "the discrete path must start at the current position (e0 = p)";
    return report;
  }
  endpoints_ = input.path->endpoints;
  state_ = input.state;
  end_at_rest_ = input.end_at_rest;
  const double eps = config_.constraint_tightening;

  try {
    bounds_ = rlss::positionBounds(input.workspace, input.shape, eps, p);
  } catch (const std::invalid_argument& e) {
    report.message = e.what();
    return report;
  }

  const std::size_t pieces = endpoints_.size() - 1;
  planes_.assign(pieces, {});
  covered_.assign(pieces, {});
  obstacles_ = input.obstacles;
  shape_ = input.shape;
  cover_planes_ = 0;

  // Robot-robot BSVMs on the first piece (Alg. 3 lines 5-7).
  const geometry::AlignedBox body = input.shape.translated(p);
  const bool moving = config_.moving_robot_planes && input.velocity_estimate.allFinite() &&
                      input.robot_velocities != nullptr && input.robots != nullptr &&
                      input.robot_velocities->size() == input.robots->size();
  if (input.teammate_constraints != nullptr) {
    // DSHT constraints hold over the whole plan (Sec. 5.5.3), so on every piece.
    for (std::size_t i = 0; i < pieces; ++i) {
      for (const TeammateConstraint& c : *input.teammate_constraints) {
        planes_[i].push_back({collision::shiftByShape(c.plane, input.shape), 0.0, true, 0.0});
      }
    }
    report.robot_planes = static_cast<int>(input.teammate_constraints->size());
  } else if (input.robots != nullptr) {
    for (std::size_t k = 0; k < input.robots->size(); ++k) {
      const SensedRobot& robot = (*input.robots)[k];
      if (body.distance(robot.shape) > config_.robot_check_distance) {
        continue;
      }
      const bool given = input.robot_separations != nullptr &&
                         input.robot_separations->size() == input.robots->size();
      const collision::Separation sep =
          given ? (*input.robot_separations)[k] : collision::svm(body, robot.shape);
      if (sep.status == collision::SeparationStatus::kOverlapping ||
          sep.status == collision::SeparationStatus::kInvalidInput) {
        report.status = sep.status == collision::SeparationStatus::kOverlapping
                            ? ConstraintStatus::kOverlap
                            : ConstraintStatus::kInvalidInput;
        report.message = "robot shape at p overlaps robot " + std::to_string(robot.id.value) +
                         " (" + collision::toString(sep.status) + ")";
        return report;
      }
      const double slack = std::max(sep.margin, 0.0);
      double drift = 0.0;
      if (moving && (*input.robot_velocities)[k].allFinite()) {
        drift = movingPlaneDrift(sep.plane.normal().dot(input.velocity_estimate),
                                 sep.plane.normal().dot((*input.robot_velocities)[k]),
                                 movingPlaneMargin());
      }
      planes_[0].push_back({collision::shiftByShape(sep.plane, input.shape),
                            std::min(eps, 0.25 * slack), true, drift});
      ++report.robot_planes;
    }
  }

  // Robot-obstacle BSVMs per piece (Alg. 3 lines 8-13). Pieces whose sweep is R(p) look out to
  // the braking distance when obstacle_braking_reach is set (docs/rlss.md "Obstacle reach").
  const double speed = continuity_ >= 1 ? state_[1].norm() : 0.0;
  const double braking_reach =
      config_.obstacle_braking_reach && braking_deceleration_ > 0.0
          ? std::max(config_.obstacle_check_distance,
                     speed * speed / (2.0 * braking_deceleration_) +
                         speed * config_.replanning_period)
          : config_.obstacle_check_distance;
  report.first_piece_obstacle_reach = braking_reach;
  if (input.obstacles != nullptr) {
    for (std::size_t i = 0; i < pieces; ++i) {
      const geometry::ConvexPolytope zeta =
          geometry::sweep(input.shape, endpoints_[i], endpoints_[i + 1]);
      const bool at_p = endpoints_[i] == p && endpoints_[i + 1] == p;
      const double reach = at_p || i == 0 ? braking_reach : config_.obstacle_check_distance;
      query_.clear();
      input.obstacles->boxesIntersecting(zeta.boundingBox().inflated(reach), query_);
      report.candidate_boxes += static_cast<int>(query_.size());
      boxes_.clear();
      for (const map::ObstacleBox& o : query_) {
        boxes_.push_back(o.box);
      }
      if (config_.merge_obstacle_boxes) {
        mergeAdjacentBoxes(boxes_);
      }
      report.merged_boxes += static_cast<int>(boxes_.size());
      for (const geometry::AlignedBox& box : boxes_) {
        const collision::Separation sep = collision::svm(zeta, box);
        if (sep.status == collision::SeparationStatus::kOverlapping ||
            sep.status == collision::SeparationStatus::kInvalidInput) {
          report.status = sep.status == collision::SeparationStatus::kOverlapping
                              ? ConstraintStatus::kOverlap
                              : ConstraintStatus::kInvalidInput;
          report.message = "sweep of segment " + std::to_string(i + 1) + " overlaps an obstacle (" +
                           collision::toString(sep.status) + ")";
          return report;
        }
        if (sep.margin > reach) {
          continue;
        }
        addObstaclePlane(i, obstaclePlane(i, sep.plane, box, zeta.boundingBox()), sep.margin,
                         box);
        ++report.obstacle_planes;
      }
    }
  }
  report.status = ConstraintStatus::kReady;
  ready_ = true;
  return report;
}

OptimizationResult TrajectoryOptimizer::solve(const std::vector<double>& durations,
                                              const core::StopCondition& stop) {
  int added = 0;
  for (int round = 0;; ++round) {
    OptimizationResult result = solveOnce(durations, stop);
    result.solves = round + 1;
    result.added_obstacle_planes = added;
    if (!result.ok() || !config_.obstacle_cover_check || obstacles_ == nullptr) {
      return result;
    }
    const int more = coverEscapes(result.trajectory);
    if (more == 0) {
      return result;
    }
    if (more < 0 || round + 1 >= kMaxCoverRounds) {
      result.status = OptimizationStatus::kVerificationFailed;
      result.message = more < 0 ? "a sweep overlaps an obstacle its piece reaches"
                                : "a piece still reaches obstacles without planes after " +
                                      std::to_string(kMaxCoverRounds) + " cover rounds";
      result.trajectory = splines::PiecewiseBezier();
      return result;
    }
    added += more;
  }
}

void TrajectoryOptimizer::addObstaclePlane(std::size_t piece, const geometry::Hyperplane& plane,
                                           double margin, const geometry::AlignedBox& box) {
  const double slack = std::max(margin, 0.0);
  planes_[piece].push_back({collision::shiftByShape(plane, shape_),
                            std::min(config_.constraint_tightening, 0.25 * slack), false});
  covered_[piece].push_back(box);
}

geometry::Hyperplane TrajectoryOptimizer::obstaclePlane(std::size_t piece,
                                                       const geometry::Hyperplane& svm,
                                                       const geometry::AlignedBox& box,
                                                       const geometry::AlignedBox& region) const {
  const Vector3& p = state_[0];
  if (!config_.velocity_aware_obstacle_planes || endpoints_[piece] != p || continuity_ < 1 ||
      !(braking_deceleration_ > 0.0)) {
    return svm;
  }
  return velocityAwareObstaclePlane(svm, shape_, region, p, state_[1], box,
                                    config_.braking_fraction * braking_deceleration_,
                                    config_.velocity_aware_tilted_planes);
}

int TrajectoryOptimizer::coverEscapes(const splines::PiecewiseBezier& trajectory) {
  int added = 0;
  for (std::size_t i = 0; i < planes_.size() && i < trajectory.size(); ++i) {
    const geometry::AlignedBox hull =
        geometry::AlignedBox::around(trajectory.piece(i).controlPoints());
    query_.clear();
    obstacles_->boxesIntersecting(
        geometry::AlignedBox(hull.min() + shape_.min(), hull.max() + shape_.max()), query_);
    std::optional<geometry::ConvexPolytope> zeta;  // built once, when a box needs a plane
    for (const map::ObstacleBox& o : query_) {
      const std::vector<geometry::AlignedBox>& covered = covered_[i];
      if (std::any_of(covered.begin(), covered.end(),
                      [&o](const geometry::AlignedBox& c) { return c.contains(o.box); })) {
        continue;
      }
      if (!zeta) {
        zeta = geometry::sweep(shape_, endpoints_[i], endpoints_[i + 1]);
      }
      const collision::Separation sep = collision::svm(*zeta, o.box);
      if (sep.status == collision::SeparationStatus::kOverlapping ||
          sep.status == collision::SeparationStatus::kInvalidInput) {
        return -1;
      }
      addObstaclePlane(i, obstaclePlane(i, sep.plane, o.box, zeta->boundingBox()), sep.margin,
                       o.box);
      ++added;
      ++cover_planes_;
    }
  }
  return added;
}

OptimizationResult TrajectoryOptimizer::solveOnce(const std::vector<double>& durations,
                                                  const core::StopCondition& stop) {
  OptimizationResult result;
  if (!ready_) {
    result.message = "setConstraints() has not succeeded";
    return result;
  }
  const std::size_t pieces = planes_.size();
  if (durations.size() != pieces || std::any_of(durations.begin(), durations.end(), [](double t) {
        return !(t > 0.0) || !std::isfinite(t);
      })) {
    result.status = OptimizationStatus::kNoConstraints;
    result.message = "durations must hold one finite positive value per piece";
    return result;
  }
  if (stop.stopRequested()) {
    result.status = OptimizationStatus::kStopped;
    result.message = "stop requested before the solve";
    return result;
  }
  const int h = config_.bezier_degree;
  const int ncp = h + 1;
  const int n = static_cast<int>(pieces) * ncp * 3;
  const auto var = [ncp](std::size_t piece, int j, int axis) {
    return (static_cast<int>(piece) * ncp + j) * 3 + axis;
  };
  const Vector3 origin = state_[0];
  // Slack variables follow the control points: braking reserve, one-sided J_pref, soft planes.
  const auto firstPiecePlanes = [this](bool with_obstacles) {
    return static_cast<int>(std::count_if(
        planes_[0].begin(), planes_[0].end(),
        [with_obstacles](const PieceConstraint& c) { return c.robot || with_obstacles; }));
  };
  const bool braking = config_.braking_reserve && config_.braking_weight > 0.0 &&
                       braking_deceleration_ > 0.0 && continuity_ >= 1;
  const int braking_planes = braking ? firstPiecePlanes(config_.braking_reserve_obstacles) : 0;
  const bool one_sided = config_.preferred_distance_cost &&
                         config_.preferred_distance_mode == PreferredDistanceMode::kOneSided &&
                         config_.preferred_distance_one_sided_weight > 0.0;
  const int pref_slacks = one_sided ? firstPiecePlanes(false) : 0;
  const int soft_slacks = soft_robot_planes_ ? firstPiecePlanes(false) : 0;
  const int soft_first = n + braking_planes + pref_slacks;
  qp::ProblemBuilder builder(soft_first + soft_slacks);
  // J_pref and the braking reserve act on the state at t_b = min(delta-t, T1).
  const double t_b = std::min(config_.replanning_period, durations[0]);
  const Eigen::RowVectorXd at_tb = splines::linear_maps::evaluation(h, 0, t_b, durations[0]);
  // Adds sum_j weights_j n.P_1j - sigma <= rhs for a first-piece plane with slack sigma.
  const auto addFirstPieceSlackRow = [&](const Vector3& nrm, const Eigen::RowVectorXd& weights,
                                         int slack, double rhs) {
    row_index_.clear();
    row_coeff_.clear();
    for (int j = 0; j < ncp; ++j) {
      for (int a = 0; a < 3; ++a) {
        if (nrm[a] != 0.0 && weights[j] != 0.0) {
          row_index_.push_back(var(0, j, a));
          row_coeff_.push_back(nrm[a] * weights[j]);
        }
      }
    }
    row_index_.push_back(slack);
    row_coeff_.push_back(-1.0);
    builder.addRow(row_index_, row_coeff_, -kInf, rhs);
  };

  // Workspace bounds. The first c + 1 control points of piece 1 are fixed by the state; their
  // bounds are widened to contain them, so that a robot at the buffered workspace boundary
  // whose velocity points out by rounding (e.g. 3 mm/s up at the ceiling) is not infeasible.
  const Points start = startControlPoints(durations[0]);
  const auto stateFixed = [&](std::size_t i, int j) { return i == 0 && j <= continuity_; };
  const auto boundsOf = [&](std::size_t i, int j) {
    geometry::AlignedBox box = bounds_;
    if (stateFixed(i, j)) {
      const Vector3& fixed = start[static_cast<std::size_t>(j)];
      box = geometry::AlignedBox(box.min().cwiseMin(fixed), box.max().cwiseMax(fixed));
    }
    return box;
  };
  for (std::size_t i = 0; i < pieces; ++i) {
    for (int j = 0; j < ncp; ++j) {
      const geometry::AlignedBox box = boundsOf(i, j);
      for (int a = 0; a < 3; ++a) {
        builder.setBounds(var(i, j, a), box.min()[a] - origin[a], box.max()[a] - origin[a]);
      }
    }
  }

  // Energy (Alg. 3 line 16): sum_k lambda_k int |f^(k)|^2, i.e. 0.5 x' (2 lambda_k Q_k) x.
  std::vector<int> index(static_cast<std::size_t>(ncp));
  for (std::size_t i = 0; i < pieces; ++i) {
    MatrixX q = MatrixX::Zero(ncp, ncp);
    for (std::size_t k = 1; k <= config_.energy_weights.size(); ++k) {
      const double lambda = config_.energy_weights[k - 1];
      if (lambda > 0.0 && static_cast<int>(k) <= h) {
        q += (2.0 * lambda) *
             splines::linear_maps::energyHessian(h, static_cast<int>(k), durations[i]);
      }
    }
    if (q.cwiseAbs().maxCoeff() == 0.0) {
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < ncp; ++j) {
        index[static_cast<std::size_t>(j)] = var(i, j, a);
      }
      builder.addHessianBlock(index, q);
    }
  }

  // Endpoint deviation (line 17): theta_i |P_{i,h} - e_i|^2.
  for (std::size_t i = 0; i < pieces; ++i) {
    const double theta = config_.endpointWeight(i);
    if (theta <= 0.0) {
      continue;
    }
    const Vector3 target = endpoints_[i + 1] - origin;
    for (int a = 0; a < 3; ++a) {
      builder.addHessian(var(i, h, a), var(i, h, a), 2.0 * theta);
      builder.addLinear(var(i, h, a), -2.0 * theta * target[a]);
    }
  }

  // Preferred distance (lines 18-19): alpha sum_{H in Upsilon_1} (n.f(dt) + a + p~)^2, with the
  // planes at their place at t = 0 (moving teammate planes relax only the hard rows below).
  if (one_sided) {
    // alpha sum max(0, n.f(dt) + a + p~)^2: only closer than p~ costs (see PreferredDistanceMode).
    int slack = n + braking_planes;
    for (const PieceConstraint& c : planes_[0]) {
      if (!c.robot) {
        continue;
      }
      const Vector3& nrm = c.plane.normal();
      builder.setBounds(slack, 0.0, kInf);
      builder.addHessian(slack, slack, 2.0 * config_.preferred_distance_one_sided_weight);
      addFirstPieceSlackRow(nrm, at_tb, slack,
                            -(nrm.dot(origin) + c.plane.offset() + config_.preferred_distance));
      ++slack;
    }
  }
  // The text's two-sided term: on every plane of Upsilon_1 in two_sided mode, on the obstacle
  // planes of Upsilon_1 in one_sided mode (static obstacles do not approach).
  if (config_.preferred_distance_cost && config_.preferred_distance_weight > 0.0 &&
      !planes_[0].empty()) {
    const double alpha = config_.preferred_distance_weight;
    const Eigen::RowVectorXd& w = at_tb;
    const int m = ncp * 3;
    MatrixX block = MatrixX::Zero(m, m);
    VectorX coef(m);
    VectorX linear = VectorX::Zero(m);
    for (const PieceConstraint& c : planes_[0]) {
      if (one_sided && c.robot) {
        continue;
      }
      const Vector3& nrm = c.plane.normal();
      for (int j = 0; j < ncp; ++j) {
        for (int a = 0; a < 3; ++a) {
          coef[j * 3 + a] = w[j] * nrm[a];
        }
      }
      const double b = nrm.dot(origin) + c.plane.offset() + config_.preferred_distance;
      block.noalias() += (2.0 * alpha) * coef * coef.transpose();
      linear += (2.0 * alpha * b) * coef;
    }
    std::vector<int> first(static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) {
      first[static_cast<std::size_t>(k)] = k;
      builder.addLinear(k, linear[k]);
    }
    block = 0.5 * (block + block.transpose());
    builder.addHessianBlock(first, block);
  }

  // Braking reserve (not in the text, docs/rlss.md): at t_b = min(delta-t, T1) the speed towards
  // each robot BSVM of piece 1 (at its place at t = 0, also when it moves: the reserve keeps the
  // gap a robot needs to stop should its teammate stop) should not exceed sqrt(2 a g), g being
  // the distance to the plane and a = braking_fraction * gamma_2, so that the next iteration can
  // still stop inside the cell.
  // The concave bound is replaced by its secant interpolation (an inner approximation) on knots
  // g = 0, 0.01, 0.02, ... (doubling) up to max(r~, o~), capped beyond; violations are paid by a
  // slack. Obstacle planes of R(p) get the same rows when braking_reserve_obstacles is set.
  if (braking_planes > 0) {
    const Eigen::RowVectorXd wv = splines::linear_maps::evaluation(h, 1, t_b, durations[0]);
    const double accel = config_.braking_fraction * braking_deceleration_;
    const std::vector<double>& knots = braking_knots_;
    const auto bound = [accel](double g) { return std::sqrt(2.0 * accel * g); };
    int slack = n;
    for (const PieceConstraint& c : planes_[0]) {
      if (!c.robot && !config_.braking_reserve_obstacles) {
        continue;
      }
      builder.setBounds(slack, 0.0, kInf);
      builder.addHessian(slack, slack, 2.0 * config_.braking_weight);
      const Vector3& nrm = c.plane.normal();
      const double b0 = nrm.dot(origin) + c.plane.offset();
      const auto addSecant = [&](double slope, double intercept) {
        // n.V(t_b) + slope * n.X(t_b) - sigma <= intercept - slope * b0
        const Eigen::RowVectorXd weights = wv + slope * at_tb;
        addFirstPieceSlackRow(nrm, weights, slack, intercept - slope * b0);
      };
      // Already faster than the reserve allows: ask only for a deceleration of `accel` over
      // t_b (reachable within the limits) instead of the bound, which would demand more.
      const double w0 = continuity_ >= 1 ? nrm.dot(state_[1]) : 0.0;
      const double g0 = -b0;
      if (w0 > bound(std::max(g0, 0.0))) {
        addSecant(0.0, w0 - accel * t_b);
      } else {
        for (std::size_t k = 1; k < knots.size(); ++k) {
          const double slope =
              (bound(knots[k]) - bound(knots[k - 1])) / (knots[k] - knots[k - 1]);
          addSecant(slope, bound(knots[k - 1]) - slope * knots[k - 1]);
        }
        addSecant(0.0, bound(knots.back()));
      }
      ++slack;
    }
  }

  // Collision avoidance (line 14): n.P_ij + a <= -tightening for every control point. The rows
  // of the c + 1 control points the state fixes are widened to contain them up to the plane
  // itself (plus the verification tolerance): a start inside the tightening would only make the
  // QP infeasible, while a start beyond the plane is a real intrusion and stays infeasible
  // (docs/rlss.md "State-fixed control points").
  const double feasibility = config_.qp.feasibility_tolerance;
  int soft_slack = soft_first;
  for (std::size_t i = 0; i < pieces; ++i) {
    for (const PieceConstraint& c : planes_[i]) {
      const Vector3& nrm = c.plane.normal();
      const bool soft = soft_robot_planes_ && c.robot;
      if (soft) {
        builder.setBounds(soft_slack, 0.0, kInf);
        builder.addHessian(soft_slack, soft_slack, 2.0 * kSoftPlaneWeight);
      }
      for (int j = 0; j < ncp; ++j) {
        // Bezier coefficient j of the plane's offset a - w t is a - w T_i j / h.
        const double at_plane = -(c.plane.offset() + nrm.dot(origin)) +
                                c.drift * durations[i] * static_cast<double>(j) / h;
        const double plane_rhs = at_plane - c.tightening;
        const double rhs =
            stateFixed(i, j)
                ? std::max(plane_rhs, std::min(nrm.dot(start[static_cast<std::size_t>(j)] - origin),
                                               at_plane + feasibility))
                : plane_rhs;
        row_index_.clear();
        row_coeff_.clear();
        for (int a = 0; a < 3; ++a) {
          if (nrm[a] != 0.0) {
            row_index_.push_back(var(i, j, a));
            row_coeff_.push_back(nrm[a]);
          }
        }
        if (soft) {
          row_index_.push_back(soft_slack);
          row_coeff_.push_back(-1.0);
        }
        builder.addRow(row_index_, row_coeff_, -kInf, rhs);
      }
      soft_slack += soft ? 1 : 0;
    }
  }

  // Continuity (line 15): f^(k)(0) = p^(k), f_i^(k)(T_i) = f_{i+1}^(k)(0), rows scaled to O(1).
  for (int k = 0; k <= continuity_; ++k) {
    const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, 1.0);
    const Eigen::RowVectorXd first_row = d.row(0);
    const Eigen::RowVectorXd last_row = d.row(d.rows() - 1);
    const double scale = 1.0 / first_row.cwiseAbs().maxCoeff();
    const double t1k = std::pow(durations[0], k);
    for (int a = 0; a < 3; ++a) {
      row_index_.clear();
      row_coeff_.clear();
      for (int j = 0; j <= k; ++j) {
        row_index_.push_back(var(0, j, a));
        row_coeff_.push_back(first_row[j] * scale);
      }
      const double rhs = k == 0 ? 0.0 : state_[static_cast<std::size_t>(k)][a] * t1k * scale;
      builder.addRow(row_index_, row_coeff_, rhs, rhs);
    }
    for (std::size_t i = 0; i + 1 < pieces; ++i) {
      const double tm = std::min(durations[i], durations[i + 1]);
      const double left = std::pow(tm / durations[i], k) * scale;
      const double right = std::pow(tm / durations[i + 1], k) * scale;
      for (int a = 0; a < 3; ++a) {
        row_index_.clear();
        row_coeff_.clear();
        for (int j = h - k; j <= h; ++j) {
          row_index_.push_back(var(i, j, a));
          row_coeff_.push_back(last_row[j] * left);
        }
        for (int j = 0; j <= k; ++j) {
          row_index_.push_back(var(i + 1, j, a));
          row_coeff_.push_back(-first_row[j] * right);
        }
        builder.addRow(row_index_, row_coeff_, 0.0, 0.0);
      }
    }
  }

  // -limits[e] <= directions[e].a <= limits[e] on every acceleration control point a of piece i.
  const auto boundAcceleration = [&](std::size_t i, const std::vector<Vector3>& directions,
                                     const std::vector<double>& limits) {
    const MatrixX d = splines::linear_maps::derivativeControlPoints(h, 2, durations[i]);
    for (int r = 0; r < d.rows(); ++r) {
      const double scale = 1.0 / d.row(r).cwiseAbs().maxCoeff();  // O(1) coefficients
      for (std::size_t e = 0; e < directions.size(); ++e) {
        row_index_.clear();
        row_coeff_.clear();
        for (int j = 0; j < ncp; ++j) {
          for (int k = 0; k < 3; ++k) {
            if (d(r, j) != 0.0 && directions[e][k] != 0.0) {
              row_index_.push_back(var(i, j, k));
              row_coeff_.push_back(d(r, j) * directions[e][k] * scale);
            }
          }
        }
        builder.addRow(row_index_, row_coeff_, -limits[e] * scale, limits[e] * scale);
      }
    }
  };

  // Fallback only: acceleration control points boxed in a frame aligned with the start
  // velocity, +-0.9 gamma_2 along it and +-0.3 gamma_2 across (0.81 + 2 * 0.09 < 1, so the box
  // lies in the gamma_2 ball and the hull bounds |f''|): braking may use 90 % of gamma_2, where
  // an axis-aligned box inscribed in the ball gave 58 % along an axis.
  if (soft_acceleration_box_ > 0.0 && h >= 2) {
    const Matrix3 frame = brakingFrame(continuity_ >= 1 ? state_[1] : Vector3::Zero());
    Vector3 limit =
        soft_acceleration_box_ * Vector3(kSoftBrakingShare, kSoftLateralShare, kSoftLateralShare);
    if (continuity_ >= 2) {
      limit = limit.cwiseMax((frame.transpose() * state_[2]).cwiseAbs());
    }
    const std::vector<Vector3> axes{frame.col(0), frame.col(1), frame.col(2)};
    const std::vector<double> limits{limit[0], limit[1], limit[2]};
    for (std::size_t i = 0; i < pieces; ++i) {
      boundAcceleration(i, axes, limits);
    }
  }

  // First-piece bound only: piece 1's acceleration control points in the polytope
  // |a_e| <= 0.9 g, sum |a_e| <= 1.335 g of the braking frame (vertices (0.9, 0.435, 0) g and
  // permutations lie in the g ball), scaled to contain the start acceleration when c >= 2.
  if (first_piece_bound_ > 0.0 && h >= 2) {
    const Matrix3 frame = brakingFrame(continuity_ >= 1 ? state_[1] : Vector3::Zero());
    std::vector<Vector3> directions{frame.col(0), frame.col(1), frame.col(2)};
    std::vector<double> limits(3, kFirstPieceAxisShare * first_piece_bound_);
    for (const Vector3& signs : {Vector3(1, 1, 1), Vector3(1, 1, -1), Vector3(1, -1, 1),
                                 Vector3(-1, 1, 1)}) {
      directions.push_back(frame * signs);
      limits.push_back(kFirstPieceSumShare * first_piece_bound_);
    }
    double grow = 1.0;
    if (continuity_ >= 2) {
      for (std::size_t e = 0; e < directions.size(); ++e) {
        grow = std::max(grow, std::abs(directions[e].dot(state_[2])) / limits[e]);
      }
    }
    for (double& l : limits) {
      l = grow * l;
    }
    boundAcceleration(0, directions, limits);
  }

  // Optional rest at the end of the last piece: derivatives 1..c of its end are zero.
  if (end_at_rest_) {
    for (int k = 1; k <= continuity_; ++k) {
      const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, 1.0);
      const Eigen::RowVectorXd last_row = d.row(d.rows() - 1);
      const double scale = 1.0 / last_row.cwiseAbs().maxCoeff();
      for (int a = 0; a < 3; ++a) {
        row_index_.clear();
        row_coeff_.clear();
        for (int j = h - k; j <= h; ++j) {
          row_index_.push_back(var(pieces - 1, j, a));
          row_coeff_.push_back(last_row[j] * scale);
        }
        builder.addRow(row_index_, row_coeff_, 0.0, 0.0);
      }
    }
  }

  const qp::Problem problem = builder.build();
  result.variables = problem.numVariables();
  result.rows = problem.numConstraints();
  const qp::Result solved = solver_->solve(problem, stop);
  result.solver_status = solved.status;
  result.iterations = solved.iterations;
  result.solve_seconds = solved.solve_time_s;
  if (solved.status != qp::Status::kOptimal) {
    result.status = solved.status == qp::Status::kTimeLimit ? OptimizationStatus::kStopped
                                                            : OptimizationStatus::kSolverFailed;
    result.message = std::string("QP ") + qp::toString(solved.status) + ": " + solved.message;
    return result;
  }

  std::vector<Points> control(pieces, Points(static_cast<std::size_t>(ncp)));
  for (std::size_t i = 0; i < pieces; ++i) {
    for (int j = 0; j < ncp; ++j) {
      control[i][static_cast<std::size_t>(j)] =
          origin + Vector3(solved.solution[var(i, j, 0)], solved.solution[var(i, j, 1)],
                           solved.solution[var(i, j, 2)]);
    }
  }
  restoreContinuity(durations, control);

  double worst = 0.0;
  const Vector3 tol_box = Vector3::Constant(config_.constraint_tightening);
  for (std::size_t i = 0; i < pieces; ++i) {
    for (int j = 0; j < ncp; ++j) {
      const Vector3& point = control[i][static_cast<std::size_t>(j)];
      const double tj = durations[i] * static_cast<double>(j) / h;
      for (const PieceConstraint& c : planes_[i]) {
        if (soft_robot_planes_ && c.robot) {
          result.robot_plane_intrusion =
              std::max(result.robot_plane_intrusion, c.signedDistance(point, tj));
          continue;
        }
        worst = std::max(worst, c.signedDistance(point, tj));
      }
      const geometry::AlignedBox box = boundsOf(i, j);
      worst = std::max({worst, (box.min() - tol_box - point).maxCoeff(),
                        (point - box.max() - tol_box).maxCoeff()});
    }
  }
  result.max_violation = worst;
  if (!(worst <= config_.qp.feasibility_tolerance)) {
    result.status = OptimizationStatus::kVerificationFailed;
    result.message = "solution violates a buffered constraint by " + std::to_string(worst) + " m";
    return result;
  }
  std::vector<splines::Bezier> beziers;
  beziers.reserve(pieces);
  for (std::size_t i = 0; i < pieces; ++i) {
    beziers.emplace_back(std::move(control[i]), durations[i]);
  }
  result.trajectory = splines::PiecewiseBezier(std::move(beziers));
  result.status = OptimizationStatus::kSolved;
  return result;
}

Points TrajectoryOptimizer::startControlPoints(double first_duration) const {
  const int h = config_.bezier_degree;
  // Delta^k P_0 = p^(k) T^k / (h!/(h-k)!), k = 0..c.
  Points start(static_cast<std::size_t>(continuity_) + 1);
  start[0] = state_[0];
  for (int k = 1; k <= continuity_; ++k) {
    Vector3 diff = state_[static_cast<std::size_t>(k)] * std::pow(first_duration, k) /
                   fallingFactorial(h, k);
    for (int m = 0; m < k; ++m) {
      diff -=
          (((k - m) % 2 == 0) ? 1.0 : -1.0) * binomial(k, m) * start[static_cast<std::size_t>(m)];
    }
    start[static_cast<std::size_t>(k)] = diff;
  }
  return start;
}

void TrajectoryOptimizer::restoreContinuity(const std::vector<double>& durations,
                                            std::vector<Points>& pieces) const {
  const int h = config_.bezier_degree;
  const int c = continuity_;
  // Start group of piece 1 from the current state.
  Points& first = pieces.front();
  const Points start = startControlPoints(durations[0]);
  for (int k = 0; k <= c; ++k) {
    first[static_cast<std::size_t>(k)] = start[static_cast<std::size_t>(k)];
  }
  // Each boundary: the shorter piece takes the other's derivatives (the smaller correction).
  for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
    Points& left = pieces[i];
    Points& right = pieces[i + 1];
    const double ratio = durations[i] / durations[i + 1];
    const auto hs = static_cast<std::size_t>(h);
    if (durations[i] <= durations[i + 1]) {
      left[hs] = right[0];
      for (int k = 1; k <= c; ++k) {
        // Forward difference of the right piece's start, scaled to the left piece's duration.
        Vector3 forward = Vector3::Zero();
        for (int m = 0; m <= k; ++m) {
          forward += (((k - m) % 2 == 0) ? 1.0 : -1.0) * binomial(k, m) *
                     right[static_cast<std::size_t>(m)];
        }
        Vector3 backward = forward * std::pow(ratio, k);
        for (int m = 0; m < k; ++m) {
          backward -=
              ((m % 2 == 0) ? 1.0 : -1.0) * binomial(k, m) * left[hs - static_cast<std::size_t>(m)];
        }
        left[hs - static_cast<std::size_t>(k)] = ((k % 2 == 0) ? 1.0 : -1.0) * backward;
      }
    } else {
      right[0] = left[hs];
      for (int k = 1; k <= c; ++k) {
        Vector3 backward = Vector3::Zero();
        for (int m = 0; m <= k; ++m) {
          backward +=
              ((m % 2 == 0) ? 1.0 : -1.0) * binomial(k, m) * left[hs - static_cast<std::size_t>(m)];
        }
        Vector3 forward = backward / std::pow(ratio, k);
        for (int m = 0; m < k; ++m) {
          forward -= (((k - m) % 2 == 0) ? 1.0 : -1.0) * binomial(k, m) *
                     right[static_cast<std::size_t>(m)];
        }
        right[static_cast<std::size_t>(k)] = forward;
      }
    }
  }
  if (end_at_rest_) {
    Points& last = pieces.back();
    for (int k = 1; k <= c; ++k) {
      last[static_cast<std::size_t>(h - k)] = last[static_cast<std::size_t>(h)];
    }
  }
}

}  // namespace mrnav::planning::rlss
