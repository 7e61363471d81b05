#include "control/sbc.hpp"

#include <cmath>

namespace mrnav::control {
namespace {

/// Gap |dp| - D_s at which h is evaluated for pairs already inside D_s [m].
constexpr double kInsideGap = 1e-4;
/// Exact-solver tolerance: rows may be violated by this distance in acceleration space [m/s^2].
constexpr double kActiveSetTolerance = 1e-10;

bool isActiveSet(const std::string& solver) { return solver == "active_set"; }

std::shared_ptr<const qp::Solver> makeBackend(const std::string& solver) {
  if (isActiveSet(solver)) {
    return nullptr;
  }
  qp::SolverSettings settings;
  if (!qp::parseEnum(solver, settings.backend)) {
    throw core::ConfigError({"sbc.solver: unknown solver '" + solver + "'"});
  }
  return qp::makeSolver(settings);
}

Vector3 braking(const SbcEgo& ego, double alpha) {
  const double speed = ego.velocity.norm();
  if (!(speed > 1e-9) || !std::isfinite(speed)) {
    return Vector3::Zero();
  }
  return -alpha * ego.velocity / speed;
}

bool finite(const SbcNeighbour& n) {
  return n.position.allFinite() && n.velocity.allFinite() && std::isfinite(n.radius) && n.radius >= 0.0 &&
         std::isfinite(n.max_acceleration);
}

}  // namespace

void SbcConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(std::isfinite(max_acceleration) && max_acceleration > 0.0, core::joinPath(path, "max_acceleration"),
              "> 0", max_acceleration);
  out.require(std::isfinite(teammate_max_acceleration) && teammate_max_acceleration >= 0.0,
              core::joinPath(path, "teammate_max_acceleration"), ">= 0", teammate_max_acceleration);
  out.require(std::isfinite(gamma) && gamma > 0.0, core::joinPath(path, "gamma"), "> 0", gamma);
  out.require(std::isfinite(margin) && margin >= 0.0, core::joinPath(path, "margin"), ">= 0", margin);
  out.require(std::isfinite(sensing_range) && sensing_range > 0.0, core::joinPath(path, "sensing_range"), "> 0",
              sensing_range);
  qp::Backend backend{};
  out.require(isActiveSet(solver) || qp::parseEnum(solver, backend), core::joinPath(path, "solver"),
              "active_set, mrnav_ipm, alglib_sparse_ipm, alglib_dense_ipm or alglib_dense_aul", solver);
}

const char* toString(NeighbourKind k) {
  switch (k) {
    case NeighbourKind::kTeammate:
      return "teammate";
    case NeighbourKind::kStaticObstacle:
      return "static_obstacle";
    case NeighbourKind::kDynamicObstacle:
      return "dynamic_obstacle";
  }
  return "unknown";
}

const char* toString(SbcStatus s) {
  switch (s) {
    case SbcStatus::kUnmodified:
      return "unmodified";
    case SbcStatus::kModified:
      return "modified";
    case SbcStatus::kBraking:
      return "braking";
  }
  return "unknown";
}

BarrierTerms barrierTerms(const Vector3& dp, const Vector3& dv, double a, double safety_distance, double gamma) {
  BarrierTerms t;
  t.distance = dp.norm();
  t.safety_distance = safety_distance;
  t.a = a;
  const double gap_raw = t.distance - safety_distance;
  t.inside = gap_raw <= 0.0;
  const double gap = std::max(gap_raw, kInsideGap);
  const double root = std::sqrt(2.0 * a * gap);
  const double along = dp.dot(dv) / t.distance;  // dp'dv / |dp|
  t.h = root + along;
  t.b = gamma * t.h * t.h * t.h * t.distance - along * along + dv.squaredNorm() + a * along * t.distance / root;
  return t;
}

std::vector<SbcNeighbour> coveringSpheres(const Vector3& min_corner, const Vector3& max_corner, double min_edge,
                                          int max_spheres) {
  const Vector3 size = (max_corner - min_corner).cwiseMax(0.0);
  double edge = std::max(size.minCoeff(), min_edge);
  Eigen::Vector3i cells = Eigen::Vector3i::Ones();
  while (true) {
    for (int i = 0; i < 3; ++i) {
      cells[i] = std::max(1, static_cast<int>(std::ceil(size[i] / edge - 1e-9)));
    }
    if (cells.prod() <= std::max(1, max_spheres)) {
      break;
    }
    edge *= 1.25;
  }
  const Vector3 cell = size.cwiseQuotient(cells.cast<double>());
  const double radius = 0.5 * cell.norm();
  std::vector<SbcNeighbour> out;
  out.reserve(static_cast<std::size_t>(cells.prod()));
  for (int i = 0; i < cells.x(); ++i) {
    for (int j = 0; j < cells.y(); ++j) {
      for (int k = 0; k < cells.z(); ++k) {
        const Vector3 centre = min_corner + cell.cwiseProduct(Vector3(i + 0.5, j + 0.5, k + 0.5));
        out.push_back({NeighbourKind::kStaticObstacle, centre, Vector3::Zero(), radius, 0.0});
      }
    }
  }
  return out;
}

SafetyBarrierFilter::SafetyBarrierFilter(const SbcConfig& config) : config_(config) {
  core::validateConfig(config_, "sbc");
  solver_ = makeBackend(config_.solver);
}

std::vector<HalfSpace> SafetyBarrierFilter::rows(const SbcEgo& ego, const std::vector<SbcNeighbour>& neighbours,
                                                 SbcResult* counts) const {
  SbcResult local;
  SbcResult& c = counts != nullptr ? *counts : local;
  const double alpha_i = config_.max_acceleration;
  const double alpha_team = config_.teammate_max_acceleration > 0.0 ? config_.teammate_max_acceleration : alpha_i;
  std::vector<HalfSpace> out;
  out.reserve(neighbours.size());
  for (const SbcNeighbour& n : neighbours) {
    if (!finite(n)) {
      ++c.ignored;
      continue;
    }
    const Vector3 dp = ego.position - n.position;
    const double distance = dp.norm();
    const double safety_distance = ego.radius + n.radius + config_.margin;
    if (distance - safety_distance > config_.sensing_range) {
      continue;
    }
    if (!(distance > 1e-9)) {
      ++c.ignored;
      continue;
    }
    double a = alpha_i;
    double share = 1.0;
    Vector3 dv = ego.velocity;
    switch (n.kind) {
      case NeighbourKind::kTeammate: {
        const double alpha_j = n.max_acceleration > 0.0 ? n.max_acceleration : alpha_team;
        a = alpha_i + alpha_j;
        share = alpha_i / a;
        dv -= n.velocity;
        break;
      }
      case NeighbourKind::kDynamicObstacle:
        dv -= n.velocity;
        break;
      case NeighbourKind::kStaticObstacle:
        break;
    }
    const BarrierTerms t = barrierTerms(dp, dv, a, safety_distance, config_.gamma);
    c.inside += t.inside ? 1 : 0;
    c.min_h = std::min(c.min_h, t.h);
    ++c.rows;
    // -dp'u <= s b, divided by |dp| so that every row has a unit normal.
    out.push_back(HalfSpace{-dp / distance, share * t.b / distance});
  }
  return out;
}

SbcResult SafetyBarrierFilter::filter(const SbcEgo& ego, const Vector3& desired,
                                      const std::vector<SbcNeighbour>& neighbours) const {
  SbcResult result;
  const double alpha = config_.max_acceleration;
  if (!ego.position.allFinite() || !ego.velocity.allFinite() || !std::isfinite(ego.radius) || !desired.allFinite()) {
    result.status = SbcStatus::kBraking;
    result.solver_failed = true;
    result.acceleration = braking(ego, alpha);
    return result;
  }
  std::vector<HalfSpace> constraints = rows(ego, neighbours, &result);
  const int barrier_rows = static_cast<int>(constraints.size());
  bool feasible = true;
  if (solver_ == nullptr) {
    for (int axis = 0; axis < 3; ++axis) {
      constraints.push_back(HalfSpace{Vector3::Unit(axis), alpha});
      constraints.push_back(HalfSpace{-Vector3::Unit(axis), alpha});
    }
    const ProjectionResult p = projectOntoPolyhedron(desired, constraints, kActiveSetTolerance);
    switch (p.status) {
      case ProjectionStatus::kOptimal:
        result.acceleration = p.x;
        result.active_rows = p.num_active;
        break;
      case ProjectionStatus::kInfeasible:
        feasible = false;
        break;
      case ProjectionStatus::kIterationLimit:
      case ProjectionStatus::kNumericalFailure:
        feasible = false;
        result.solver_failed = true;
        break;
    }
  } else {
    qp::ProblemBuilder builder(3);
    for (int axis = 0; axis < 3; ++axis) {
      builder.addHessian(axis, axis, 1.0);
      builder.addLinear(axis, -desired[axis]);
      builder.setBounds(axis, -alpha, alpha);
    }
    for (int r = 0; r < barrier_rows; ++r) {
      const Vector3& a = constraints[static_cast<std::size_t>(r)].normal;
      builder.addRow({0, 1, 2}, {a.x(), a.y(), a.z()}, -std::numeric_limits<double>::infinity(),
                     constraints[static_cast<std::size_t>(r)].bound);
    }
    const qp::Result q = solver_->solve(builder.build());
    switch (q.status) {
      case qp::Status::kOptimal: {
        result.acceleration = q.solution.head<3>();
        for (const HalfSpace& h : constraints) {
          result.active_rows += h.normal.dot(result.acceleration) >= h.bound - 1e-6 ? 1 : 0;
        }
        for (int axis = 0; axis < 3; ++axis) {
          result.active_rows += std::abs(result.acceleration[axis]) >= alpha - 1e-6 ? 1 : 0;
        }
        break;
      }
      case qp::Status::kInfeasible:
        feasible = false;
        break;
      case qp::Status::kUnbounded:
      case qp::Status::kIterationLimit:
      case qp::Status::kTimeLimit:
      case qp::Status::kNumericalFailure:
      case qp::Status::kInvalidProblem:
        feasible = false;
        result.solver_failed = true;
        break;
    }
  }
  if (!feasible) {
    result.status = SbcStatus::kBraking;
    result.acceleration = braking(ego, alpha);
    return result;
  }
  result.status = (result.acceleration - desired).norm() > 1e-9 ? SbcStatus::kModified : SbcStatus::kUnmodified;
  return result;
}

}  // namespace mrnav::control
