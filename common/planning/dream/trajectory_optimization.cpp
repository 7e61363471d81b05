#include "planning/dream/trajectory_optimization.hpp"

#include "collision/separating_hyperplane.hpp"
#include "geometry/convex_polytope.hpp"
#include "planning/dream/sweep_collision.hpp"
#include "splines/bezier.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mrnav::planning::dream {
namespace {

/// Accepted violation of a constraint by the returned control points [m, or m/s^k].
constexpr double kVerifyTolerance = 1e-6;
/// Shortest piece the QP accepts [s].
constexpr double kMinPieceDuration = 1e-6;
/// Avoided regions handled before the rest is filtered by the planes found so far.
constexpr std::size_t kNearRegions = 32;

double weightOf(const std::vector<double>& weights, std::size_t piece) {
  if (weights.empty()) {
    return 0.0;
  }
  return weights[std::min(piece, weights.size() - 1)];
}

/// An avoided region of App. B's A_l with the distance used to order it.
struct Region {
  double distance{0.0};
  bool dynamic{false};
  std::size_t index{0};  // map box index, or index into x_{l+1}.D
};

/// App. B's order: closest first; ties in the order the regions are listed (map boxes by index,
/// then the dynamic sweeps by index).
bool closerRegion(const Region& x, const Region& y) {
  if (x.distance != y.distance) {
    return x.distance < y.distance;
  }
  if (x.dynamic != y.dynamic) {
    return !x.dynamic;
  }
  return x.index < y.index;
}

}  // namespace

const char* toString(OptimizationStatus s) {
  switch (s) {
    case OptimizationStatus::kSolved:
      return "solved";
    case OptimizationStatus::kInvalidInput:
      return "invalid_input";
    case OptimizationStatus::kSeparationFailed:
      return "separation_failed";
    case OptimizationStatus::kSolverFailed:
      return "solver_failed";
    case OptimizationStatus::kVerificationFailed:
      return "verification_failed";
    case OptimizationStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

TrajectoryOptimizer::TrajectoryOptimizer(const DreamConfig& config, int continuity)
    : config_(config), continuity_(continuity), solver_(qp::makeSolver(config.qp)) {
  if (config.qp_fallback && config.qp.backend != qp::Backend::kAlglibDenseIpm) {
    qp::SolverSettings dense = config.qp;
    dense.backend = qp::Backend::kAlglibDenseIpm;
    fallback_ = qp::makeSolver(dense);
  }
  if (config.bezier_degree < 2 * continuity + 1) {
    throw std::invalid_argument("dream: bezier_degree must be >= 2 * continuity + 1");
  }
}

TrajectoryOptimizer::~TrajectoryOptimizer() = default;

bool TrajectoryOptimizer::generateConstraints(const OptimizationInput& input, std::size_t piece,
                                              PruningRegion pruning, OptimizationResult& result) {
  const std::vector<PathState>& path = *input.path;
  const PathState& from = path[piece];
  const PathState& to = path[piece + 1];
  const Vector3& a = from.p;
  const Vector3& b = to.p;
  std::vector<PieceConstraint>& out = result.constraints[piece];
  // Planes in their unshifted form (robot region on the negative side): App. B's H_l, the
  // obstacle planes and the DSHT planes apart (the region test below tries the obstacle planes
  // first: they exclude most regions, and with delays the DSHT planes are hundreds).
  std::vector<geometry::Hyperplane> excluding;
  std::vector<geometry::Hyperplane> team_excluding;
  const auto add = [&](const geometry::Hyperplane& plane, double clearance,
                       PieceConstraint::Source source) {
    excluding.push_back(plane);
    const double tightening = std::min(config_.constraint_tightening, std::max(0.0, clearance) / 4.0);
    out.push_back(
        PieceConstraint{collision::shiftByShape(plane, input.shape).shifted(-tightening), source});
  };

  // DSHT planes not violated by x1..x_{l+1}, while x_l.t < T_team.
  if (input.teammates != nullptr && from.t < input.teammate_horizon) {
    team_planes_.clear();
    for (std::size_t i = 0; i < input.teammates->size(); ++i) {
      if (std::binary_search(to.violated.begin(), to.violated.end(), static_cast<int>(i))) {
        continue;
      }
      const geometry::Hyperplane& plane = (*input.teammates)[i].plane;
      const geometry::Hyperplane shifted = collision::shiftByShape(plane, input.shape);
      const double clearance = -std::max(shifted.signedDistance(a), shifted.signedDistance(b));
      const double tightening =
          std::min(config_.constraint_tightening, std::max(0.0, clearance) / 4.0);
      team_excluding.push_back(plane);
      team_planes_.push_back(shifted.shifted(-tightening));
      ++result.teammate_planes;
    }
    // The pruning region: the segment's (or the path's) box grown by the per-axis speed bound
    // gamma_1 / sqrt(3) times the piece's duration, within the workspace box; the planes are
    // tested on it grown by the slack with which the solver may leave a box (docs/dream.md
    // "Teammate plane pruning").
    bool pruned = false;
    if (pruning != PruningRegion::kNone && !team_planes_.empty()) {
      geometry::AlignedBox base = geometry::AlignedBox::around(Points{a, b});
      if (pruning == PruningRegion::kPath) {
        for (std::size_t l = 0; l < piece; ++l) {
          base = base.merged(geometry::AlignedBox::around(Points{path[l].p}));
        }
      }
      const geometry::AlignedBox reach =
          base.inflated(input.max_derivative.front() / std::sqrt(3.0) * (to.t - from.t));
      const Vector3 lo = reach.min().cwiseMax(input.positions.min());
      const Vector3 hi = reach.max().cwiseMin(input.positions.max());
      if (!(lo.array() > hi.array()).any()) {
        const double slack = config_.constraint_tightening + config_.qp.feasibility_tolerance;
        prunePlanes(team_planes_, geometry::AlignedBox(lo, hi).inflated(slack), pruning_);
        for (const std::size_t k : pruning_.kept) {
          out.push_back(PieceConstraint{team_planes_[k], PieceConstraint::Source::kTeammate});
        }
        for (const std::size_t k : pruning_.dropped) {
          result.pruned[piece].push_back(
              PieceConstraint{team_planes_[k], PieceConstraint::Source::kTeammate});
        }
        if (!pruning_.dropped.empty()) {
          result.piece_bounds[piece] = geometry::AlignedBox(lo, hi);
        }
        result.pruned_teammate_planes += static_cast<int>(pruning_.dropped.size());
        pruned = true;
      }
    }
    if (!pruned) {
      for (const geometry::Hyperplane& h : team_planes_) {
        out.push_back(PieceConstraint{h, PieceConstraint::Source::kTeammate});
      }
    }
  }

  // A_l: the static obstacles not in x_{l+1}.O and the sweeps of the models in x_{l+1}.D.
  std::vector<Region> regions;
  const double resolution = input.obstacles != nullptr ? input.obstacles->resolution() : 1.0;
  if (input.obstacles != nullptr) {
    const std::vector<map::ObstacleBox>& boxes = input.obstacles->boxes();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const geometry::AlignedBox& box = boxes[i].box;
      if (!to.colliding.empty() &&
          std::binary_search(to.colliding.begin(), to.colliding.end(), obstacleKey(box, resolution))) {
        continue;
      }
      regions.push_back(Region{pointSegmentDistance(box.center(), a, b) - 0.5 * box.size().norm(),
                               false, i});
    }
  }
  const auto startOf = [&](int model) -> const ModelPosition* {
    const auto it = std::lower_bound(
        from.surviving.begin(), from.surviving.end(), model,
        [](const ModelPosition& m, int value) { return m.model < value; });
    return it != from.surviving.end() && it->model == model ? &*it : nullptr;
  };
  const auto obstacleOf = [&](const ModelPosition& m) -> const DynamicObstacle& {
    return (*input.dynamic)[static_cast<std::size_t>(
        (*input.models)[static_cast<std::size_t>(m.model)].obstacle)];
  };
  for (std::size_t i = 0; i < to.surviving.size(); ++i) {
    const ModelPosition& m = to.surviving[i];
    const ModelPosition* start = startOf(m.model);
    if (start == nullptr) {
      result.message = "model in x_{l+1}.D but not in x_l.D";
      return false;
    }
    const DynamicObstacle& o = obstacleOf(m);
    const Vector3 c = o.shape.center();
    regions.push_back(Region{segmentSegmentDistance(a, b, start->position + c, m.position + c) -
                                 0.5 * o.shape.size().norm(),
                             true, i});
  }

  const geometry::ConvexPolytope robot_sweep = geometry::sweep(input.shape, a, b);
  // One region of A_l: skipped when a plane of H_l already has all of it on its other side
  // (`lowest(n)` = min over the region of n.x), else its snapped-and-shifted SVM is added.
  const auto isExcluded = [&](const auto& lowest) {
    const auto excludes = [&](const geometry::Hyperplane& h) {
      return h.offset() + lowest(h.normal()) >= 0.0;
    };
    return std::any_of(excluding.begin(), excluding.end(), excludes) ||
           std::any_of(team_excluding.begin(), team_excluding.end(), excludes);
  };
  const auto avoid = [&](const auto& region, const auto& lowest, PieceConstraint::Source source,
                         const char* what) {
    if (isExcluded(lowest)) {
      ++result.skipped_regions;
      return true;
    }
    const collision::Separation sep = collision::svm(robot_sweep, region);
    if (sep.status != collision::SeparationStatus::kSeparated &&
        sep.status != collision::SeparationStatus::kTouching) {
      result.message = std::string(what) + " not separable from piece " + std::to_string(piece) +
                       ": " + collision::toString(sep.status);
      return false;
    }
    add(collision::snapToPoints(sep.plane, region), sep.margin, source);
    ++(source == PieceConstraint::Source::kStatic ? result.static_planes : result.dynamic_planes);
    return true;
  };
  // Calls f(region, lowest, source, what) for region r of A_l: its map box or the sweep of its
  // behaviour model over the piece, with `lowest(n)` = min over it of n.x.
  const auto visitRegion = [&](const Region& r, const auto& f) {
    if (!r.dynamic) {
      const geometry::AlignedBox& box = input.obstacles->boxes()[r.index].box;
      return f(box, [&](const Vector3& n) { return -box.support(-n); }, PieceConstraint::Source::kStatic,
               "static obstacle");
    }
    const ModelPosition& m = to.surviving[r.index];
    const geometry::ConvexPolytope region =
        geometry::sweep(obstacleOf(m).shape, startOf(m.model)->position, m.position);
    return f(region, [&](const Vector3& n) { return region.minAlong(n); }, PieceConstraint::Source::kDynamic,
             "dynamic behaviour model");
  };
  const auto handle = [&](const Region& r) { return visitRegion(r, avoid); };
  const auto excludedNow = [&](const Region& r) {
    return visitRegion(r, [&](const auto&, const auto& lowest, PieceConstraint::Source, const char*) {
      return isExcluded(lowest);
    });
  };
  // The regions in App. B's order (closerRegion) without sorting all of them: the nearest
  // kNearRegions first; then the rest loses every region the planes found so far exclude (H_l
  // only grows, so such a region is skipped at its turn too) and only the remainder is sorted.
  // The planes, the first failing region and (for a piece that succeeds) the skip count are
  // those of one full sort.
  const std::size_t near = std::min(regions.size(), kNearRegions);
  std::nth_element(regions.begin(), regions.begin() + static_cast<std::ptrdiff_t>(near), regions.end(),
                   closerRegion);
  std::sort(regions.begin(), regions.begin() + static_cast<std::ptrdiff_t>(near), closerRegion);
  for (std::size_t i = 0; i < near; ++i) {
    if (!handle(regions[i])) {
      return false;
    }
  }
  const auto rest = std::remove_if(regions.begin() + static_cast<std::ptrdiff_t>(near), regions.end(),
                                   [&](const Region& r) {
                                     const bool excluded = excludedNow(r);
                                     result.skipped_regions += excluded ? 1 : 0;
                                     return excluded;
                                   });
  std::sort(regions.begin() + static_cast<std::ptrdiff_t>(near), rest, closerRegion);
  for (auto it = regions.begin() + static_cast<std::ptrdiff_t>(near); it != rest; ++it) {
    if (!handle(*it)) {
      return false;
    }
  }
  return true;
}

OptimizationResult TrajectoryOptimizer::optimize(const OptimizationInput& input,
                                                 const core::StopCondition& stop) {
  if (!config_.prune_teammate_planes || input.max_derivative.empty() ||
      !(input.max_derivative.front() > 0.0) || !std::isfinite(input.max_derivative.front())) {
    return optimizeOn(input, stop, PruningRegion::kNone);
  }
  OptimizationResult result = optimizeOn(input, stop, PruningRegion::kSegment);
  // A plan held back by teammate planes may park its last pieces behind their segments, outside
  // the segment boxes: a failed solve that pruned something is repeated on the path regions.
  const bool failed = result.status == OptimizationStatus::kSolverFailed ||
                      result.status == OptimizationStatus::kVerificationFailed;
  if (failed && result.pruned_teammate_planes > 0 && !stop.stopRequested()) {
    result = optimizeOn(input, stop, PruningRegion::kPath);
    result.widened = true;
  }
  return result;
}

OptimizationResult TrajectoryOptimizer::optimizeOn(const OptimizationInput& input,
                                                   const core::StopCondition& stop,
                                                   PruningRegion region) {
  OptimizationResult result;
  if (input.path == nullptr || input.path->size() < 2 ||
      input.state.size() != static_cast<std::size_t>(continuity_) + 1) {
    result.message = "need a path of >= 2 states and c + 1 state derivatives";
    return result;
  }
  const std::vector<PathState>& path = *input.path;
  const std::size_t pieces = path.size() - 1;
  std::vector<double> durations(pieces);
  for (std::size_t l = 0; l < pieces; ++l) {
    durations[l] = path[l + 1].t - path[l].t;
    if (!(durations[l] >= kMinPieceDuration)) {
      result.message = "segment " + std::to_string(l) + " has a non-positive duration";
      return result;
    }
  }
  result.constraints.assign(pieces, {});
  result.pruned.assign(pieces, {});
  result.piece_bounds.assign(pieces, input.positions);
  for (std::size_t l = 0; l < pieces; ++l) {
    if (!generateConstraints(input, l, region, result)) {
      result.status = OptimizationStatus::kSeparationFailed;
      return result;
    }
    if (stop.stopRequested()) {
      result.status = OptimizationStatus::kStopped;
      result.message = "stopped during constraint generation";
      return result;
    }
  }

  const int h = config_.bezier_degree;
  const int np = h + 1;
  const int c = continuity_;
  const auto var = [np](std::size_t piece, int j, int axis) {
    return (static_cast<int>(piece) * np + j) * 3 + axis;
  };
  const auto fixed = [c](std::size_t piece, int j) { return piece == 0 && j <= c; };
  // The variables are the control points relative to their piece's origin o_l = x_l.p (the
  // segment's start; x_1.p = the current position): P_{l,j} = o_l + Q_{l,j}. The energy and the
  // derivative rows do not see a translation of a whole piece, so only the position rows (state,
  // position continuity, planes, workspace) and the position-matching cost move by o_l, and the
  // QP's numbers are metres of the piece instead of workspace coordinates: the rounding error of
  // the energy gradient, about 1e-16 |H| |Q| with |H| up to 1e18 on short pieces, falls with |Q|
  // (docs/dream.md "Solver").
  std::vector<Vector3> origin(pieces);
  for (std::size_t l = 0; l < pieces; ++l) {
    origin[l] = path[l].p;
  }
  qp::ProblemBuilder pb(static_cast<int>(pieces) * np * 3);
  std::vector<int> index;
  std::vector<double> coeff;
  // Adds lower <= sum_j row_j P_{piece, j}[axis] (+ sum_j other_j P_{other_piece, j}[axis]) <= upper,
  // scaled so that its largest coefficient is 1.
  const auto addAxisRow = [&](std::size_t piece, const Eigen::RowVectorXd& row, int axis,
                              double lower, double upper, std::size_t other_piece = 0,
                              const Eigen::RowVectorXd* other = nullptr) {
    index.clear();
    coeff.clear();
    double scale = row.cwiseAbs().maxCoeff();
    if (other != nullptr) {
      scale = std::max(scale, other->cwiseAbs().maxCoeff());
    }
    scale = scale > 0.0 ? 1.0 / scale : 1.0;
    for (int j = 0; j < row.size(); ++j) {
      if (row[j] != 0.0) {
        index.push_back(var(piece, j, axis));
        coeff.push_back(row[j] * scale);
      }
    }
    if (other != nullptr) {
      for (int j = 0; j < other->size(); ++j) {
        if ((*other)[j] != 0.0) {
          index.push_back(var(other_piece, j, axis));
          coeff.push_back((*other)[j] * scale);
        }
      }
    }
    pb.addRow(index, coeff, lower * scale, upper * scale);
  };

  // Continuity with the current state (derivatives 0..c at t = 0).
  for (int k = 0; k <= c; ++k) {
    const Eigen::RowVectorXd row = splines::linear_maps::evaluation(h, k, 0.0, durations[0]);
    for (int axis = 0; axis < 3; ++axis) {
      const double value = input.state[static_cast<std::size_t>(k)][axis] - (k == 0 ? origin[0][axis] : 0.0);
      addAxisRow(0, row, axis, value, value);
    }
  }
  // Continuity between pieces.
  for (std::size_t l = 0; l + 1 < pieces; ++l) {
    for (int k = 0; k <= c; ++k) {
      const Eigen::RowVectorXd end = splines::linear_maps::evaluation(h, k, durations[l], durations[l]);
      const Eigen::RowVectorXd start =
          -splines::linear_maps::evaluation(h, k, 0.0, durations[l + 1]);
      for (int axis = 0; axis < 3; ++axis) {
        const double shift = k == 0 ? origin[l + 1][axis] - origin[l][axis] : 0.0;
        addAxisRow(l, end, axis, shift, shift, l + 1, &start);
      }
    }
  }
  // Per-axis dynamic limits gamma_k / sqrt(3) on the derivative control points (convex hull);
  // the derivative control points the state fixes are left out.
  const double root_d = std::sqrt(3.0);
  for (std::size_t l = 0; l < pieces; ++l) {
    for (std::size_t kk = 0; kk < input.max_derivative.size(); ++kk) {
      const int k = static_cast<int>(kk) + 1;
      if (k > h) {
        break;
      }
      const double bound = input.max_derivative[kk] / root_d;
      const MatrixX d = splines::linear_maps::derivativeControlPoints(h, k, durations[l]);
      for (int i = 0; i < d.rows(); ++i) {
        if (l == 0 && i + k <= c) {
          continue;
        }
        for (int axis = 0; axis < 3; ++axis) {
          addAxisRow(l, d.row(i), axis, -bound, bound);
        }
      }
    }
  }
  // Collision constraints on every control point of their piece.
  for (std::size_t l = 0; l < pieces; ++l) {
    for (const PieceConstraint& pc : result.constraints[l]) {
      const Vector3& n = pc.plane.normal();
      for (int j = 0; j < np; ++j) {
        pb.addRow({var(l, j, 0), var(l, j, 1), var(l, j, 2)}, {n.x(), n.y(), n.z()},
                  -std::numeric_limits<double>::infinity(), -pc.plane.offset() - n.dot(origin[l]));
      }
    }
  }
  // Workspace: control points in the position box, or the pruning region of a pruned piece
  // (the state-fixed ones are exempt).
  for (std::size_t l = 0; l < pieces; ++l) {
    const geometry::AlignedBox& bounds = result.piece_bounds[l];
    for (int j = 0; j < np; ++j) {
      if (fixed(l, j)) {
        continue;
      }
      for (int axis = 0; axis < 3; ++axis) {
        pb.setBounds(var(l, j, axis), bounds.min()[axis] - origin[l][axis],
                     bounds.max()[axis] - origin[l][axis]);
      }
    }
  }

  // Objective: energy, position matching (piece ends at x_{l+1}.p), velocity matching (piece
  // starts with the segment's velocity).
  std::vector<int> block(static_cast<std::size_t>(np));
  for (std::size_t l = 0; l < pieces; ++l) {
    const double duration = durations[l];
    const Vector3 segment_velocity = (path[l + 1].p - path[l].p) / duration;
    const double theta = weightOf(config_.position_weights, l);
    const double beta = weightOf(config_.velocity_weights, l);
    const Eigen::RowVectorXd v0 = splines::linear_maps::evaluation(h, 1, 0.0, duration);
    MatrixX energy = MatrixX::Zero(np, np);
    for (std::size_t kk = 0; kk < config_.energy_weights.size(); ++kk) {
      const int k = static_cast<int>(kk) + 1;
      if (config_.energy_weights[kk] > 0.0 && k <= h) {
        energy += 2.0 * config_.energy_weights[kk] *
                  splines::linear_maps::energyHessian(h, k, duration);
      }
    }
    const MatrixX velocity_block = 2.0 * beta * v0.transpose() * v0;
    for (int axis = 0; axis < 3; ++axis) {
      for (int j = 0; j < np; ++j) {
        block[static_cast<std::size_t>(j)] = var(l, j, axis);
      }
      pb.addHessianBlock(block, energy + velocity_block);
      for (int j = 0; j < np; ++j) {
        pb.addLinear(var(l, j, axis), -2.0 * beta * segment_velocity[axis] * v0[j]);
      }
      pb.addHessian(var(l, h, axis), var(l, h, axis), 2.0 * theta);
      pb.addLinear(var(l, h, axis), -2.0 * theta * (path[l + 1].p[axis] - origin[l][axis]));
    }
  }

  const qp::Problem problem = pb.build();
  result.variables = problem.numVariables();
  result.rows = problem.numConstraints();
  qp::Result solved = solver_->solve(problem, stop);
  if (solved.status != qp::Status::kOptimal && solved.status != qp::Status::kTimeLimit &&
      fallback_ && !stop.stopRequested()) {
    solved = fallback_->solve(problem, stop);
    result.fallback_solve = true;
  }
  result.solver_status = solved.status;
  if (stop.stopRequested()) {
    result.status = OptimizationStatus::kStopped;
    result.message = "stopped during the QP solve";
    return result;
  }
  if (solved.status != qp::Status::kOptimal) {
    result.status = OptimizationStatus::kSolverFailed;
    result.message = std::string("QP solver: ") + qp::toString(solved.status) + " " + solved.message;
    return result;
  }

  // Control points, with the first c + 1 of each piece recomputed from the previous piece's
  // end (the state for piece 1) so that continuity holds exactly.
  std::vector<Points> cps(pieces, Points(static_cast<std::size_t>(np)));
  for (std::size_t l = 0; l < pieces; ++l) {
    for (int j = 0; j < np; ++j) {
      for (int axis = 0; axis < 3; ++axis) {
        cps[l][static_cast<std::size_t>(j)][axis] = origin[l][axis] + solved.solution[var(l, j, axis)];
      }
    }
  }
  for (std::size_t l = 0; l < pieces; ++l) {
    std::vector<Vector3> wanted(static_cast<std::size_t>(c) + 1);
    if (l == 0) {
      wanted = input.state;
    } else {
      const splines::Bezier previous(cps[l - 1], durations[l - 1]);
      for (int k = 0; k <= c; ++k) {
        wanted[static_cast<std::size_t>(k)] = previous.derivative(durations[l - 1], k);
      }
    }
    for (int k = 0; k <= c; ++k) {
      Vector3 p = wanted[static_cast<std::size_t>(k)] * std::pow(durations[l], k) /
                  splines::fallingFactorial(h, k);
      for (int i = 0; i < k; ++i) {
        const double sign = ((k - i) % 2 == 0) ? 1.0 : -1.0;
        p -= sign * splines::binomial(k, i) * cps[l][static_cast<std::size_t>(i)];
      }
      cps[l][static_cast<std::size_t>(k)] = p;
    }
  }

  // Verification on the control points, against the pruned planes too.
  double worst = 0.0;
  std::vector<splines::Bezier> beziers;
  for (std::size_t l = 0; l < pieces; ++l) {
    beziers.emplace_back(cps[l], durations[l]);
    for (const auto* list : {&result.constraints[l], &result.pruned[l]}) {
      for (const PieceConstraint& pc : *list) {
        for (const Vector3& p : cps[l]) {
          worst = std::max(worst, pc.plane.signedDistance(p));
        }
      }
    }
    for (std::size_t kk = 0; kk < input.max_derivative.size(); ++kk) {
      const int k = static_cast<int>(kk) + 1;
      const splines::Bezier derivative = beziers.back().derivativeCurve(k);
      const Points& d = derivative.controlPoints();
      for (std::size_t i = 0; i < d.size(); ++i) {
        if (l == 0 && static_cast<int>(i) + k <= c) {
          continue;
        }
        worst = std::max(worst, d[i].cwiseAbs().maxCoeff() - input.max_derivative[kk] / root_d);
      }
    }
  }
  result.max_violation = worst;
  if (worst > kVerifyTolerance) {
    std::ostringstream msg;
    msg << "solution violates a constraint by " << worst;
    result.status = OptimizationStatus::kVerificationFailed;
    result.message = msg.str();
    return result;
  }
  result.trajectory = splines::PiecewiseBezier(std::move(beziers));
  result.status = OptimizationStatus::kSolved;
  return result;
}

}  // namespace mrnav::planning::dream
