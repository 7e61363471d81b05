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

}  // namespace

geometry::Hyperplane velocityAwareObstaclePlane(const geometry::Hyperplane& svm,
                                                const geometry::AlignedBox& shape,
                                                const geometry::AlignedBox& region,
                                                const Vector3& p, const Vector3& velocity,
                                                const geometry::AlignedBox& obstacle,
                                                double max_braking) {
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
  path_durations_ = input.path->durations;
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
  piece_bounds_.assign(pieces, bounds_);
  pruned_.assign(pieces, {});
  pruning_region_ = PruningRegion::kNone;
  widenings_ = 0;
  if (input.teammate_constraints != nullptr) {
    addTeammatePlanes(*input.teammate_constraints, input.max_speed, report);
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
      planes_[0].push_back(
          {collision::shiftByShape(sep.plane, input.shape), std::min(eps, 0.25 * slack), true});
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
      if (config_.preset != RlssPreset::kDissertation) {
        mergeAdjacentBoxes(boxes_);  // fewer, equivalent obstacles (docs/rlss.md)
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

void TrajectoryOptimizer::addTeammatePlanes(const std::vector<TeammateConstraint>& constraints,
                                            double max_speed, ConstraintReport& report) {
  // DSHT constraints hold over the whole plan (Sec. 5.5.3), so on every piece.
  shifted_.clear();
  for (const TeammateConstraint& c : constraints) {
    shifted_.push_back(collision::shiftByShape(c.plane, shape_));
  }
  report.robot_planes = static_cast<int>(constraints.size());
  max_speed_ = max_speed;
  const bool prune = config_.prune_teammate_planes && max_speed > 0.0 && std::isfinite(max_speed) &&
                     !shifted_.empty();
  report.pruned_robot_planes =
      applyTeammatePlanes(prune ? PruningRegion::kSegment : PruningRegion::kNone);
}

int TrajectoryOptimizer::applyTeammatePlanes(PruningRegion region) {
  pruning_region_ = region;
  // Obstacle planes (the cover check may have added some) stay, after the teammate planes.
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    std::vector<PieceConstraint>& piece = planes_[i];
    piece.erase(std::remove_if(piece.begin(), piece.end(),
                               [](const PieceConstraint& c) { return c.robot; }),
                piece.end());
    pruned_[i].clear();
    piece_bounds_[i] = bounds_;
  }
  // A free control point passes verification within constraint_tightening + the feasibility
  // tolerance of its box; the planes are tested on the box grown by that much, so that every
  // control point that passes verification satisfies the dropped planes as well as the kept
  // ones do (docs/dsht.md "Pruning in async RLSS").
  const double slack = config_.constraint_tightening + config_.qp.feasibility_tolerance;
  geometry::AlignedBox path_box = geometry::AlignedBox::around(Points{endpoints_.front()});
  int dropped = 0;
  std::vector<PieceConstraint> robot;
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    robot.clear();
    path_box = path_box.merged(geometry::AlignedBox::around(Points{endpoints_[i + 1]}));
    // The reach region: the box of the segment (kSegment) or of the path from p to the
    // piece's end (kPath: a plan held back by teammate planes parks its last pieces along
    // it), grown by the distance the robot covers at gamma_1 over the piece's duration,
    // within the workspace bounds.
    bool pruned = false;
    if (region != PruningRegion::kNone) {
      const geometry::AlignedBox base =
          region == PruningRegion::kSegment
              ? geometry::AlignedBox::around(Points{endpoints_[i], endpoints_[i + 1]})
              : path_box;
      const geometry::AlignedBox reach = base.inflated(max_speed_ * path_durations_[i]);
      const Vector3 lo = reach.min().cwiseMax(bounds_.min());
      const Vector3 hi = reach.max().cwiseMin(bounds_.max());
      if (!(lo.array() > hi.array()).any()) {  // else a segment outside the bounds: keep all
        prunePlanes(shifted_, geometry::AlignedBox(lo, hi).inflated(slack), pruning_);
        for (const std::size_t k : pruning_.kept) {
          robot.push_back({shifted_[k], 0.0, true});
        }
        if (!pruning_.dropped.empty()) {
          piece_bounds_[i] = geometry::AlignedBox(lo, hi);
          for (const std::size_t k : pruning_.dropped) {
            pruned_[i].push_back({shifted_[k], 0.0, true});
          }
          dropped += static_cast<int>(pruning_.dropped.size());
        }
        pruned = true;
      }
    }
    if (!pruned) {
      for (const geometry::Hyperplane& h : shifted_) {
        robot.push_back({h, 0.0, true});
      }
    }
    planes_[i].insert(planes_[i].begin(), robot.begin(), robot.end());
  }
  return dropped;
}

bool TrajectoryOptimizer::fixedPointsViolatePlanes(const std::vector<double>& durations) const {
  const Points start = startControlPoints(durations.front());
  const double feasibility = config_.qp.feasibility_tolerance;
  for (const std::vector<PieceConstraint>* list : {&planes_[0], &pruned_[0]}) {
    for (const PieceConstraint& c : *list) {
      if (!c.robot) {
        continue;
      }
      for (const Vector3& x : start) {
        if (c.signedDistance(x) > feasibility) {
          return true;
        }
      }
    }
  }
  return false;
}

OptimizationResult TrajectoryOptimizer::solve(const std::vector<double>& durations,
                                              const core::StopCondition& stop) {
  // Pruned teammate planes: a failed solve is repeated once on the larger reach region (the
  // segment boxes may be what made it fail), unless the state-fixed control points already
  // violate a teammate plane, which no region changes (docs/dsht.md).
  for (;;) {
    OptimizationResult result = solveWithCover(durations, stop);
    const bool failed = result.status == OptimizationStatus::kSolverFailed ||
                        result.status == OptimizationStatus::kVerificationFailed;
    if (!failed || pruning_region_ != PruningRegion::kSegment ||
        fixedPointsViolatePlanes(durations)) {
      return result;
    }
    ++widenings_;
    applyTeammatePlanes(PruningRegion::kPath);
  }
}

OptimizationResult TrajectoryOptimizer::solveWithCover(const std::vector<double>& durations,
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
                                    config_.braking_fraction * braking_deceleration_);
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

/// One QP of solveOnce(): the variables' layout and what every term builder shares. Variables:
/// the control points of every piece relative to p (var()), then one slack per first-piece
/// plane of the braking reserve, of the one-sided J_pref and of the soft teammate planes.
struct TrajectoryOptimizer::Qp {
  Qp(const std::vector<double>& piece_durations, int degree, std::size_t piece_count,
     int braking_slacks, int pref_slacks, int soft_slacks)
      : durations(piece_durations),
        pieces(piece_count),
        h(degree),
        ncp(degree + 1),
        n(static_cast<int>(piece_count) * (degree + 1) * 3),
        braking_first(n),
        pref_first(n + braking_slacks),
        soft_first(n + braking_slacks + pref_slacks),
        builder(soft_first + soft_slacks) {}
  [[nodiscard]] int var(std::size_t piece, int j, int axis) const {
    return (static_cast<int>(piece) * ncp + j) * 3 + axis;
  }
  const std::vector<double>& durations;
  std::size_t pieces;
  int h;
  int ncp;
  int n;              ///< control-point variables
  int braking_first;  ///< first braking-reserve slack
  int pref_first;     ///< first one-sided J_pref slack
  int soft_first;     ///< first soft teammate-plane slack
  Vector3 origin{Vector3::Zero()};  ///< p: variables are control points minus p
  Points start;                     ///< P_0..P_c of piece 1, fixed by the state
  double t_b{0.0};                  ///< min(delta-t, T1): where J_pref and the reserve act
  Eigen::RowVectorXd at_tb;         ///< f(t_b) as weights of piece 1's control points
  qp::ProblemBuilder builder;
};

bool TrajectoryOptimizer::stateFixed(std::size_t piece, int j) const {
  return piece == 0 && j <= continuity_;
}

geometry::AlignedBox TrajectoryOptimizer::controlPointBounds(const Qp& q, std::size_t piece,
                                                             int j) const {
  geometry::AlignedBox box = piece_bounds_[piece];
  if (stateFixed(piece, j)) {
    const Vector3& fixed = q.start[static_cast<std::size_t>(j)];
    box = geometry::AlignedBox(box.min().cwiseMin(fixed), box.max().cwiseMax(fixed));
  }
  return box;
}

int TrajectoryOptimizer::firstPiecePlanes(bool with_obstacles) const {
  return static_cast<int>(
      std::count_if(planes_[0].begin(), planes_[0].end(), [with_obstacles](const PieceConstraint& c) {
        return c.robot || with_obstacles;
      }));
}

int TrajectoryOptimizer::robotPlanes() const {
  int count = 0;
  for (const std::vector<PieceConstraint>& piece : planes_) {
    count += static_cast<int>(std::count_if(piece.begin(), piece.end(),
                                            [](const PieceConstraint& c) { return c.robot; }));
  }
  return count;
}

bool TrajectoryOptimizer::brakingReserveOn() const {
  return config_.braking_reserve && config_.braking_weight > 0.0 && braking_deceleration_ > 0.0 &&
         continuity_ >= 1;
}

bool TrajectoryOptimizer::oneSidedPreference() const {
  return config_.preferred_distance_cost &&
         config_.preferred_distance_mode == PreferredDistanceMode::kOneSided &&
         config_.preferred_distance_one_sided_weight > 0.0;
}

void TrajectoryOptimizer::addFirstPieceSlackRow(Qp& q, const Vector3& nrm,
                                                const Eigen::RowVectorXd& weights, int slack,
                                                double rhs) {
  // sum_j weights_j n.P_1j - sigma <= rhs.
  row_index_.clear();
  row_coeff_.clear();
  for (int j = 0; j < q.ncp; ++j) {
    for (int a = 0; a < 3; ++a) {
      if (nrm[a] != 0.0 && weights[j] != 0.0) {
        row_index_.push_back(q.var(0, j, a));
        row_coeff_.push_back(nrm[a] * weights[j]);
      }
    }
  }
  row_index_.push_back(slack);
  row_coeff_.push_back(-1.0);
  q.builder.addRow(row_index_, row_coeff_, -kInf, rhs);
}

void TrajectoryOptimizer::addWorkspaceBounds(Qp& q) const {
  // The first c + 1 control points of piece 1 are fixed by the state; their bounds are widened
  // to contain them, so that a robot at the buffered workspace boundary whose velocity points
  // out by rounding (e.g. 3 mm/s up at the ceiling) is not infeasible.
  for (std::size_t i = 0; i < q.pieces; ++i) {
    for (int j = 0; j < q.ncp; ++j) {
      const geometry::AlignedBox box = controlPointBounds(q, i, j);
      for (int a = 0; a < 3; ++a) {
        q.builder.setBounds(q.var(i, j, a), box.min()[a] - q.origin[a],
                            box.max()[a] - q.origin[a]);
      }
    }
  }
}

void TrajectoryOptimizer::addEnergyCost(Qp& q) const {
  // Alg. 3 line 16: sum_k lambda_k int |f^(k)|^2, i.e. 0.5 x' (2 lambda_k Q_k) x.
  std::vector<int> index(static_cast<std::size_t>(q.ncp));
  for (std::size_t i = 0; i < q.pieces; ++i) {
    MatrixX hessian = MatrixX::Zero(q.ncp, q.ncp);
    for (std::size_t k = 1; k <= config_.energy_weights.size(); ++k) {
      const double lambda = config_.energy_weights[k - 1];
      if (lambda > 0.0 && static_cast<int>(k) <= q.h) {
        hessian += (2.0 * lambda) *
                   splines::linear_maps::energyHessian(q.h, static_cast<int>(k), q.durations[i]);
      }
    }
    if (hessian.cwiseAbs().maxCoeff() == 0.0) {
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      for (int j = 0; j < q.ncp; ++j) {
        index[static_cast<std::size_t>(j)] = q.var(i, j, a);
      }
      q.builder.addHessianBlock(index, hessian);
    }
  }
}

void TrajectoryOptimizer::addEndpointCost(Qp& q) const {
  // Alg. 3 line 17: theta_i |P_{i,h} - e_i|^2.
  for (std::size_t i = 0; i < q.pieces; ++i) {
    const double theta = config_.endpointWeight(i);
    if (theta <= 0.0) {
      continue;
    }
    const Vector3 target = endpoints_[i + 1] - q.origin;
    for (int a = 0; a < 3; ++a) {
      q.builder.addHessian(q.var(i, q.h, a), q.var(i, q.h, a), 2.0 * theta);
      q.builder.addLinear(q.var(i, q.h, a), -2.0 * theta * target[a]);
    }
  }
}

void TrajectoryOptimizer::addPreferredDistanceCost(Qp& q) {
  // Alg. 3 lines 18-19: alpha sum_{H in Upsilon_1} (n.f(dt) + a + p~)^2.
  const bool one_sided = oneSidedPreference();
  if (one_sided) {
    // alpha sum max(0, n.f(dt) + a + p~)^2 on the teammate planes: only closer than p~ costs
    // (see PreferredDistanceMode).
    int slack = q.pref_first;
    for (const PieceConstraint& c : planes_[0]) {
      if (!c.robot) {
        continue;
      }
      const Vector3& nrm = c.plane.normal();
      q.builder.setBounds(slack, 0.0, kInf);
      q.builder.addHessian(slack, slack, 2.0 * config_.preferred_distance_one_sided_weight);
      addFirstPieceSlackRow(q, nrm, q.at_tb, slack,
                            -(nrm.dot(q.origin) + c.plane.offset() + config_.preferred_distance));
      ++slack;
    }
  }
  // The text's two-sided term: on every plane of Upsilon_1 in two_sided mode, on the obstacle
  // planes of Upsilon_1 in one_sided mode (static obstacles do not approach).
  if (!config_.preferred_distance_cost || !(config_.preferred_distance_weight > 0.0) ||
      planes_[0].empty()) {
    return;
  }
  const double alpha = config_.preferred_distance_weight;
  const Eigen::RowVectorXd& w = q.at_tb;
  const int m = q.ncp * 3;
  MatrixX block = MatrixX::Zero(m, m);
  VectorX coef(m);
  VectorX linear = VectorX::Zero(m);
  for (const PieceConstraint& c : planes_[0]) {
    if (one_sided && c.robot) {
      continue;
    }
    const Vector3& nrm = c.plane.normal();
    for (int j = 0; j < q.ncp; ++j) {
      for (int a = 0; a < 3; ++a) {
        coef[j * 3 + a] = w[j] * nrm[a];
      }
    }
    const double b = nrm.dot(q.origin) + c.plane.offset() + config_.preferred_distance;
    block.noalias() += (2.0 * alpha) * coef * coef.transpose();
    linear += (2.0 * alpha * b) * coef;
  }
  std::vector<int> first(static_cast<std::size_t>(m));
  for (int k = 0; k < m; ++k) {
    first[static_cast<std::size_t>(k)] = k;
    q.builder.addLinear(k, linear[k]);
  }
  block = 0.5 * (block + block.transpose());
  q.builder.addHessianBlock(first, block);
}

void TrajectoryOptimizer::addBrakingReserve(Qp& q) {
  // Not in the text (docs/rlss.md "Safety terms"): at t_b = min(delta-t, T1) the speed towards
  // each robot BSVM of piece 1 should not exceed sqrt(2 a g), g being the distance to the plane
  // and a = braking_fraction * gamma_2, so that the next iteration can still stop inside the
  // cell. The concave bound is replaced by its secant interpolation (an inner approximation) on
  // knots g = 0, 0.01, 0.02, ... (doubling) up to max(r~, o~), capped beyond; violations are
  // paid by a slack. Obstacle planes of R(p) get the same rows when braking_reserve_obstacles
  // is set.
  if (!brakingReserveOn()) {
    return;
  }
  const Eigen::RowVectorXd wv = splines::linear_maps::evaluation(q.h, 1, q.t_b, q.durations[0]);
  const double accel = config_.braking_fraction * braking_deceleration_;
  const std::vector<double>& knots = braking_knots_;
  const auto bound = [accel](double g) { return std::sqrt(2.0 * accel * g); };
  int slack = q.braking_first;
  for (const PieceConstraint& c : planes_[0]) {
    if (!c.robot && !config_.braking_reserve_obstacles) {
      continue;
    }
    q.builder.setBounds(slack, 0.0, kInf);
    q.builder.addHessian(slack, slack, 2.0 * config_.braking_weight);
    const Vector3& nrm = c.plane.normal();
    const double b0 = nrm.dot(q.origin) + c.plane.offset();
    const auto addSecant = [&](double slope, double intercept) {
      // n.V(t_b) + slope * n.X(t_b) - sigma <= intercept - slope * b0
      const Eigen::RowVectorXd weights = wv + slope * q.at_tb;
      addFirstPieceSlackRow(q, nrm, weights, slack, intercept - slope * b0);
    };
    // Already faster than the reserve allows: ask only for a deceleration of `accel` over t_b
    // (reachable within the limits) instead of the bound, which would demand more.
    const double w0 = nrm.dot(state_[1]);
    const double g0 = -b0;
    if (w0 > bound(std::max(g0, 0.0))) {
      addSecant(0.0, w0 - accel * q.t_b);
    } else {
      for (std::size_t k = 1; k < knots.size(); ++k) {
        const double slope = (bound(knots[k]) - bound(knots[k - 1])) / (knots[k] - knots[k - 1]);
        addSecant(slope, bound(knots[k - 1]) - slope * knots[k - 1]);
      }
      addSecant(0.0, bound(knots.back()));
    }
    ++slack;
  }
}

void TrajectoryOptimizer::addCollisionRows(Qp& q) {
  // Alg. 3 line 14: n.P_ij + a <= -tightening for every control point. The rows of the c + 1
  // control points the state fixes are widened to contain them up to the plane itself (plus
  // the verification tolerance): a start inside the tightening would only make the QP
  // infeasible, while a start beyond the plane is a real intrusion and stays infeasible
  // (docs/rlss.md "State-fixed control points").
  const double feasibility = config_.qp.feasibility_tolerance;
  int soft_slack = q.soft_first;
  for (std::size_t i = 0; i < q.pieces; ++i) {
    for (const PieceConstraint& c : planes_[i]) {
      const Vector3& nrm = c.plane.normal();
      const bool soft = soft_robot_planes_ && c.robot;
      if (soft) {
        q.builder.setBounds(soft_slack, 0.0, kInf);
        q.builder.addHessian(soft_slack, soft_slack, 2.0 * kSoftPlaneWeight);
      }
      for (int j = 0; j < q.ncp; ++j) {
        const double at_plane = -(c.plane.offset() + nrm.dot(q.origin));
        const double plane_rhs = at_plane - c.tightening;
        const double rhs =
            stateFixed(i, j)
                ? std::max(plane_rhs,
                           std::min(nrm.dot(q.start[static_cast<std::size_t>(j)] - q.origin),
                                    at_plane + feasibility))
                : plane_rhs;
        row_index_.clear();
        row_coeff_.clear();
        for (int a = 0; a < 3; ++a) {
          if (nrm[a] != 0.0) {
            row_index_.push_back(q.var(i, j, a));
            row_coeff_.push_back(nrm[a]);
          }
        }
        if (soft) {
          row_index_.push_back(soft_slack);
          row_coeff_.push_back(-1.0);
        }
        q.builder.addRow(row_index_, row_coeff_, -kInf, rhs);
      }
      soft_slack += soft ? 1 : 0;
    }
  }
}

void TrajectoryOptimizer::addContinuityRows(Qp& q) {
  // Alg. 3 line 15: f^(k)(0) = p^(k), f_i^(k)(T_i) = f_{i+1}^(k)(0), rows scaled to O(1).
  const int h = q.h;
  for (int k = 0; k <= continuity_; ++k) {
    const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, 1.0);
    const Eigen::RowVectorXd first_row = d.row(0);
    const Eigen::RowVectorXd last_row = d.row(d.rows() - 1);
    const double scale = 1.0 / first_row.cwiseAbs().maxCoeff();
    const double t1k = std::pow(q.durations[0], k);
    for (int a = 0; a < 3; ++a) {
      row_index_.clear();
      row_coeff_.clear();
      for (int j = 0; j <= k; ++j) {
        row_index_.push_back(q.var(0, j, a));
        row_coeff_.push_back(first_row[j] * scale);
      }
      const double rhs = k == 0 ? 0.0 : state_[static_cast<std::size_t>(k)][a] * t1k * scale;
      q.builder.addRow(row_index_, row_coeff_, rhs, rhs);
    }
    for (std::size_t i = 0; i + 1 < q.pieces; ++i) {
      const double tm = std::min(q.durations[i], q.durations[i + 1]);
      const double left = std::pow(tm / q.durations[i], k) * scale;
      const double right = std::pow(tm / q.durations[i + 1], k) * scale;
      for (int a = 0; a < 3; ++a) {
        row_index_.clear();
        row_coeff_.clear();
        for (int j = h - k; j <= h; ++j) {
          row_index_.push_back(q.var(i, j, a));
          row_coeff_.push_back(last_row[j] * left);
        }
        for (int j = 0; j <= k; ++j) {
          row_index_.push_back(q.var(i + 1, j, a));
          row_coeff_.push_back(-first_row[j] * right);
        }
        q.builder.addRow(row_index_, row_coeff_, 0.0, 0.0);
      }
    }
  }
}

void TrajectoryOptimizer::boundAcceleration(Qp& q, std::size_t piece,
                                            const std::vector<Vector3>& directions,
                                            const std::vector<double>& limits) {
  // -limits[e] <= directions[e].a <= limits[e] on every acceleration control point a.
  const MatrixX d = splines::linear_maps::derivativeControlPoints(q.h, 2, q.durations[piece]);
  for (int r = 0; r < d.rows(); ++r) {
    const double scale = 1.0 / d.row(r).cwiseAbs().maxCoeff();  // O(1) coefficients
    for (std::size_t e = 0; e < directions.size(); ++e) {
      row_index_.clear();
      row_coeff_.clear();
      for (int j = 0; j < q.ncp; ++j) {
        for (int k = 0; k < 3; ++k) {
          if (d(r, j) != 0.0 && directions[e][k] != 0.0) {
            row_index_.push_back(q.var(piece, j, k));
            row_coeff_.push_back(d(r, j) * directions[e][k] * scale);
          }
        }
      }
      q.builder.addRow(row_index_, row_coeff_, -limits[e] * scale, limits[e] * scale);
    }
  }
}

void TrajectoryOptimizer::addSoftStopAccelerationBox(Qp& q) {
  // Fallback only: acceleration control points boxed in a frame aligned with the start
  // velocity, +-0.9 gamma_2 along it and +-0.3 gamma_2 across (0.81 + 2 * 0.09 < 1, so the box
  // lies in the gamma_2 ball and the hull bounds |f''|): braking may use 90 % of gamma_2, where
  // an axis-aligned box inscribed in the ball gave 58 % along an axis.
  if (!(soft_acceleration_box_ > 0.0) || q.h < 2) {
    return;
  }
  const Matrix3 frame = brakingFrame(continuity_ >= 1 ? state_[1] : Vector3::Zero());
  Vector3 limit =
      soft_acceleration_box_ * Vector3(kSoftBrakingShare, kSoftLateralShare, kSoftLateralShare);
  if (continuity_ >= 2) {
    limit = limit.cwiseMax((frame.transpose() * state_[2]).cwiseAbs());
  }
  const std::vector<Vector3> axes{frame.col(0), frame.col(1), frame.col(2)};
  const std::vector<double> limits{limit[0], limit[1], limit[2]};
  for (std::size_t i = 0; i < q.pieces; ++i) {
    boundAcceleration(q, i, axes, limits);
  }
}

void TrajectoryOptimizer::addFirstPieceAccelerationBound(Qp& q) {
  // First-piece bound only: piece 1's acceleration control points in the polytope
  // |a_e| <= 0.9 g, sum |a_e| <= 1.335 g of the braking frame (vertices (0.9, 0.435, 0) g and
  // permutations lie in the g ball), scaled to contain the start acceleration when c >= 2.
  if (!(first_piece_bound_ > 0.0) || q.h < 2) {
    return;
  }
  const Matrix3 frame = brakingFrame(continuity_ >= 1 ? state_[1] : Vector3::Zero());
  std::vector<Vector3> directions{frame.col(0), frame.col(1), frame.col(2)};
  std::vector<double> limits(3, kFirstPieceAxisShare * first_piece_bound_);
  for (const Vector3& signs :
       {Vector3(1, 1, 1), Vector3(1, 1, -1), Vector3(1, -1, 1), Vector3(-1, 1, 1)}) {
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
  boundAcceleration(q, 0, directions, limits);
}

void TrajectoryOptimizer::addEndAtRest(Qp& q) {
  // stop_at_desired_end: derivatives 1..c of the last piece's end are zero.
  if (!end_at_rest_) {
    return;
  }
  const int h = q.h;
  for (int k = 1; k <= continuity_; ++k) {
    const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, 1.0);
    const Eigen::RowVectorXd last_row = d.row(d.rows() - 1);
    const double scale = 1.0 / last_row.cwiseAbs().maxCoeff();
    for (int a = 0; a < 3; ++a) {
      row_index_.clear();
      row_coeff_.clear();
      for (int j = h - k; j <= h; ++j) {
        row_index_.push_back(q.var(q.pieces - 1, j, a));
        row_coeff_.push_back(last_row[j] * scale);
      }
      q.builder.addRow(row_index_, row_coeff_, 0.0, 0.0);
    }
  }
}

void TrajectoryOptimizer::extractAndVerify(const Qp& q, const VectorX& solution,
                                           OptimizationResult& result) const {
  // Control points from the solution, exact continuity, then every buffered plane and
  // workspace bound checked on every control point (the convex hull covers the curve).
  std::vector<Points> control(q.pieces, Points(static_cast<std::size_t>(q.ncp)));
  for (std::size_t i = 0; i < q.pieces; ++i) {
    for (int j = 0; j < q.ncp; ++j) {
      control[i][static_cast<std::size_t>(j)] =
          q.origin +
          Vector3(solution[q.var(i, j, 0)], solution[q.var(i, j, 1)], solution[q.var(i, j, 2)]);
    }
  }
  restoreContinuity(q.durations, control);

  double worst = 0.0;
  const Vector3 tol_box = Vector3::Constant(config_.constraint_tightening);
  for (std::size_t i = 0; i < q.pieces; ++i) {
    for (int j = 0; j < q.ncp; ++j) {
      const Vector3& point = control[i][static_cast<std::size_t>(j)];
      // The pruned DSHT planes too: they hold by construction on the verified box, except
      // possibly at a state-fixed point outside it (docs/dsht.md "Pruning in async RLSS").
      for (const std::vector<PieceConstraint>* list : {&planes_[i], &pruned_[i]}) {
        for (const PieceConstraint& c : *list) {
          if (soft_robot_planes_ && c.robot) {
            result.robot_plane_intrusion =
                std::max(result.robot_plane_intrusion, c.signedDistance(point));
            continue;
          }
          worst = std::max(worst, c.signedDistance(point));
        }
      }
      const geometry::AlignedBox box = controlPointBounds(q, i, j);
      worst = std::max({worst, (box.min() - tol_box - point).maxCoeff(),
                        (point - box.max() - tol_box).maxCoeff()});
    }
  }
  result.max_violation = worst;
  if (!(worst <= config_.qp.feasibility_tolerance)) {
    result.status = OptimizationStatus::kVerificationFailed;
    result.message = "solution violates a buffered constraint by " + std::to_string(worst) + " m";
    return;
  }
  std::vector<splines::Bezier> beziers;
  beziers.reserve(q.pieces);
  for (std::size_t i = 0; i < q.pieces; ++i) {
    beziers.emplace_back(std::move(control[i]), q.durations[i]);
  }
  result.trajectory = splines::PiecewiseBezier(std::move(beziers));
  result.status = OptimizationStatus::kSolved;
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
  Qp q(durations, config_.bezier_degree, pieces,
       brakingReserveOn() ? firstPiecePlanes(config_.braking_reserve_obstacles) : 0,
       oneSidedPreference() ? firstPiecePlanes(false) : 0,
       soft_robot_planes_ ? robotPlanes() : 0);
  q.origin = state_[0];
  q.start = startControlPoints(durations[0]);
  q.t_b = std::min(config_.replanning_period, durations[0]);
  q.at_tb = splines::linear_maps::evaluation(q.h, 0, q.t_b, durations[0]);
  // Costs, then the rows, in a fixed order (the solver's result depends on it).
  addWorkspaceBounds(q);
  addEnergyCost(q);
  addEndpointCost(q);
  addPreferredDistanceCost(q);
  addBrakingReserve(q);
  addCollisionRows(q);
  addContinuityRows(q);
  addSoftStopAccelerationBox(q);
  addFirstPieceAccelerationBound(q);
  addEndAtRest(q);

  const qp::Problem problem = q.builder.build();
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
  extractAndVerify(q, solved.solution, result);
  return result;
}

namespace {

/// The k-th derivative of a degree-h piece of duration T at its start (`at_end` false) or end,
/// as the row of linear_maps::derivativeControlPoints() acting on its control points.
Eigen::RowVectorXd derivativeRow(int h, int k, double duration, bool at_end) {
  const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, duration);
  return at_end ? Eigen::RowVectorXd(d.row(d.rows() - 1)) : Eigen::RowVectorXd(d.row(0));
}

Vector3 derivativeValue(const Eigen::RowVectorXd& row, const Points& points) {
  Vector3 value = Vector3::Zero();
  for (Eigen::Index j = 0; j < row.size(); ++j) {
    if (row[j] != 0.0) {
      value += row[j] * points[static_cast<std::size_t>(j)];
    }
  }
  return value;
}

/// Sets points[free] so that row . points = target, the other points kept.
void solveFor(const Eigen::RowVectorXd& row, Eigen::Index free, const Vector3& target,
              Points& points) {
  Vector3 rest = Vector3::Zero();
  for (Eigen::Index j = 0; j < row.size(); ++j) {
    if (j != free && row[j] != 0.0) {
      rest += row[j] * points[static_cast<std::size_t>(j)];
    }
  }
  points[static_cast<std::size_t>(free)] = (target - rest) / row[free];
}

}  // namespace

Points TrajectoryOptimizer::startControlPoints(double first_duration) const {
  // f^(k)(0) = p^(k) for k = 0..c fixes P_0..P_c one after the other: the k-th derivative at
  // the start involves P_0..P_k only.
  const int h = config_.bezier_degree;
  Points points(static_cast<std::size_t>(h) + 1, Vector3::Zero());
  points[0] = state_[0];
  for (int k = 1; k <= continuity_; ++k) {
    solveFor(derivativeRow(h, k, first_duration, false), k, state_[static_cast<std::size_t>(k)],
             points);
  }
  points.resize(static_cast<std::size_t>(continuity_) + 1);
  return points;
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
  // Each boundary: the shorter piece takes the other's derivatives (the smaller correction),
  // derivative k by moving its control point k away from the boundary.
  for (std::size_t i = 0; i + 1 < pieces.size(); ++i) {
    Points& left = pieces[i];
    Points& right = pieces[i + 1];
    const bool left_moves = durations[i] <= durations[i + 1];
    if (left_moves) {
      left[static_cast<std::size_t>(h)] = right[0];
    } else {
      right[0] = left[static_cast<std::size_t>(h)];
    }
    for (int k = 1; k <= c; ++k) {
      const Eigen::RowVectorXd at_left_end = derivativeRow(h, k, durations[i], true);
      const Eigen::RowVectorXd at_right_start = derivativeRow(h, k, durations[i + 1], false);
      if (left_moves) {
        solveFor(at_left_end, h - k, derivativeValue(at_right_start, right), left);
      } else {
        solveFor(at_right_start, k, derivativeValue(at_left_end, left), right);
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
