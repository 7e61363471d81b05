#include "planning/rlss/temporal_rescaling.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mrnav::planning::rlss {

const char* toString(RescalingStatus s) {
  switch (s) {
    case RescalingStatus::kFeasible:
      return "feasible";
    case RescalingStatus::kBudgetSpent:
      return "budget_spent";
    case RescalingStatus::kOptimizationFailed:
      return "optimization_failed";
    case RescalingStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

namespace {

double maxControlPointNorm(const splines::Bezier& curve) {
  double m = 0.0;
  for (const Vector3& p : curve.controlPoints()) {
    m = std::max(m, p.norm());
  }
  return m;
}

/// Branch and bound over de Casteljau halves: returns the bound ratio when |g| <= limit is proven,
/// or a negative value -ratio when a violation is found (or left undecided).
double boundedRatio(const splines::Bezier& g, double limit) {
  struct Part {
    splines::Bezier curve;
    int depth;
  };
  std::vector<Part> stack{{g, 0}};
  const double accept = limit * (1.0 + kDynamicLimitTolerance);
  double proven = 0.0;
  while (!stack.empty()) {
    Part part = std::move(stack.back());
    stack.pop_back();
    const double upper = maxControlPointNorm(part.curve);
    if (upper <= accept) {
      proven = std::max(proven, upper / limit);
      continue;
    }
    const Points& cp = part.curve.controlPoints();
    const double at_ends = std::max(cp.front().norm(), cp.back().norm());
    if (at_ends > accept) {
      return -at_ends / limit;
    }
    if (part.depth >= kMaxSubdivisionDepth) {
      return -upper / limit;
    }
    auto halves = part.curve.split(0.5 * part.curve.duration());
    stack.push_back({std::move(halves.first), part.depth + 1});
    stack.push_back({std::move(halves.second), part.depth + 1});
  }
  return proven;
}

/// |g(t)| / limit maximised over t = 0, period, 2 period, ... and the end of g; negative (as
/// boundedRatio()) when a sample exceeds the limit.
double sampledRatio(const splines::Bezier& g, double limit) {
  const double accept = limit * (1.0 + kDynamicLimitTolerance);
  double worst = g.eval(g.duration()).norm();
  for (int k = 0;; ++k) {
    const double t = static_cast<double>(k) * kValiditySamplePeriod;
    if (t >= g.duration()) {
      break;
    }
    worst = std::max(worst, g.eval(t).norm());
  }
  return worst <= accept ? worst / limit : -worst / limit;
}

}  // namespace

DynamicLimitCheck checkDynamicLimits(const splines::PiecewiseBezier& trajectory,
                                     const std::vector<double>& max_derivative,
                                     ValidityCheck mode) {
  DynamicLimitCheck check;
  check.piece_violates.assign(trajectory.size(), false);
  check.ratio_per_derivative.assign(max_derivative.size(), 0.0);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const splines::Bezier& piece = trajectory.piece(i);
    for (std::size_t k = 1; k <= max_derivative.size(); ++k) {
      if (static_cast<int>(k) > piece.degree()) {
        continue;
      }
      const splines::Bezier curve = piece.derivativeCurve(static_cast<int>(k));
      double ratio = mode == ValidityCheck::kSampled ? sampledRatio(curve, max_derivative[k - 1])
                                                     : boundedRatio(curve, max_derivative[k - 1]);
      if (ratio < 0.0) {
        check.ok = false;
        check.piece_violates[i] = true;
        ratio = -ratio;
      }
      check.ratio_per_derivative[k - 1] = std::max(check.ratio_per_derivative[k - 1], ratio);
      if (ratio > check.worst_ratio) {
        check.worst_ratio = ratio;
        check.worst_derivative = static_cast<int>(k);
      }
    }
  }
  return check;
}

namespace {

/// "dynamic limit of derivative K exceeded by a factor R" for the worst violation of `check`.
std::string violationText(const DynamicLimitCheck& check) {
  return "dynamic limit of derivative " + std::to_string(check.worst_derivative) +
         " exceeded by a factor " + std::to_string(check.worst_ratio);
}

RescalingResult rescaleWith(RescalingMode mode, TrajectoryOptimizer& optimizer,
                            const splines::PiecewiseBezier& initial,
                            const std::vector<double>& durations,
                            const std::vector<double>& max_derivative, const RlssConfig& config,
                            const core::StopCondition& stop) {
  RescalingResult result;
  result.trajectory = initial;
  result.durations = durations;
  result.check = checkDynamicLimits(initial, max_derivative, config.validity_check);
  while (!result.check.ok) {
    if (result.rescalings >= config.max_rescalings) {
      result.status = RescalingStatus::kBudgetSpent;
      std::string pieces;
      for (std::size_t i = 0; i < result.check.piece_violates.size(); ++i) {
        if (result.check.piece_violates[i]) {
          pieces += (pieces.empty() ? "" : " ") + std::to_string(i + 1);
        }
      }
      result.message = violationText(result.check) + " after " +
                       std::to_string(result.rescalings) + " rescalings (pieces " + pieces + " of " +
                       std::to_string(result.durations.size()) + ")";
      return result;
    }
    if (stop.stopRequested()) {
      result.status = RescalingStatus::kStopped;
      result.message = "stop requested during temporal rescaling";
      return result;
    }
    const double factor = config.rescaling_factor;
    for (std::size_t i = 0; i < result.durations.size(); ++i) {
      const bool stretch =
          mode == RescalingMode::kAllPieces || i > 0 || result.durations.size() == 1;
      if (stretch) {
        result.durations[i] *= factor;
      }
    }
    ++result.rescalings;
    result.last_solve = optimizer.solve(result.durations, stop);
    if (!result.last_solve.ok()) {
      result.status = result.last_solve.status == OptimizationStatus::kStopped
                          ? RescalingStatus::kStopped
                          : RescalingStatus::kOptimizationFailed;
      result.message = "re-solve after rescaling " + std::to_string(result.rescalings) +
                       " failed: " + result.last_solve.message;
      return result;
    }
    result.trajectory = result.last_solve.trajectory;
    result.check = checkDynamicLimits(result.trajectory, max_derivative, config.validity_check);
  }
  result.status = RescalingStatus::kFeasible;
  return result;
}

}  // namespace

RescalingResult rescaleUntilFeasible(TrajectoryOptimizer& optimizer,
                                     const splines::PiecewiseBezier& initial,
                                     const std::vector<double>& durations,
                                     const std::vector<double>& max_derivative,
                                     const RlssConfig& config, const core::StopCondition& stop) {
  RescalingResult result = rescaleWith(config.rescaling_mode, optimizer, initial, durations,
                                       max_derivative, config, stop);
  const bool retry = config.retry_keeping_first_piece &&
                     config.rescaling_mode != RescalingMode::kAllButFirst && durations.size() > 1 &&
                     (result.status == RescalingStatus::kBudgetSpent ||
                      result.status == RescalingStatus::kOptimizationFailed);
  if (!retry) {
    return result;
  }
  RescalingResult second = rescaleWith(RescalingMode::kAllButFirst, optimizer, initial, durations,
                                       max_derivative, config, stop);
  second.rescalings += result.rescalings;
  if (!second.ok()) {
    second.message = result.message + "; keeping T1 = s: " + second.message;
  }
  return second;
}

std::vector<double> stretchDurations(std::vector<double> durations, double factor, int k,
                                     std::size_t from) {
  for (std::size_t i = from; i < durations.size(); ++i) {
    for (int step = 0; step < k; ++step) {
      durations[i] *= factor;
    }
  }
  return durations;
}

RescalingResult rescaleWithFirstPieceBound(TrajectoryOptimizer& optimizer,
                                           const std::vector<double>& durations,
                                           const std::vector<double>& max_derivative,
                                           const RlssConfig& config,
                                           const core::StopCondition& stop, int first_k) {
  RescalingResult result;
  result.status = RescalingStatus::kBudgetSpent;
  result.durations = durations;
  if (max_derivative.size() < 2 || !(max_derivative[1] > 0.0)) {
    result.status = RescalingStatus::kOptimizationFailed;
    result.message = "first-piece bound needs an acceleration limit";
    return result;
  }
  const int budget = std::max(config.max_rescalings, 0);
  first_k = std::clamp(first_k, 0, budget);
  optimizer.setFirstPieceAccelerationBound(max_derivative[1]);
  int solved = 0;
  int attempts = 0;
  // Solves for `durations` with the pieces from `from` on multiplied k times by the factor;
  // true when the search is over (feasible or stopped).
  const auto attempt = [&](int k, std::size_t from) {
    if (stop.stopRequested()) {
      result.status = RescalingStatus::kStopped;
      result.message = "stop requested during the first-piece bound rescaling";
      return true;
    }
    result.durations = stretchDurations(durations, config.rescaling_factor, k, from);
    result.rescalings = k;
    const core::Stopwatch watch;
    result.last_solve = optimizer.solve(result.durations, stop);
    if (attempts++ == 0) {
      result.first_solve_seconds = watch.elapsedS();
    }
    if (result.last_solve.status == OptimizationStatus::kStopped) {
      result.status = RescalingStatus::kStopped;
      result.message = "first-piece bound rescaling stopped: " + result.last_solve.message;
      return true;
    }
    const std::string when =
        std::to_string(k) + (from > 0 ? " rescalings keeping T1" : " rescalings");
    if (!result.last_solve.ok()) {
      result.message = "no bounded solve within the budget (last, after " + when +
                       ": " + result.last_solve.message + ")";
      return false;
    }
    ++solved;
    result.trajectory = result.last_solve.trajectory;
    result.check = checkDynamicLimits(result.trajectory, max_derivative, config.validity_check);
    if (result.check.ok) {
      result.status = RescalingStatus::kFeasible;
      result.message.clear();
      return true;
    }
    result.message = violationText(result.check) + " with piece 1 bounded, after " + when;
    return false;
  };
  // The stretch search (docs/rlss.md "First-piece acceleration bound"): k = first_k, then the
  // largest stretch; when that is feasible, bisection for the smallest feasible k between them
  // (which assumes feasibility monotone in k), else the largest stretch with T1 kept.
  const auto feasible = [&]() { return result.status == RescalingStatus::kFeasible; };
  // Tries `high`, then bisects (low, high) when it is feasible; true when the search is over.
  const auto search = [&](int low, int high, std::size_t from) {
    if (!attempt(high, from)) {
      return false;
    }
    if (!feasible()) {
      return true;  // stopped
    }
    RescalingResult best = result;
    while (high - low > 1) {
      const int mid = low + (high - low) / 2;
      if (!attempt(mid, from)) {
        low = mid;
        continue;
      }
      if (!feasible()) {
        return true;  // stopped
      }
      best = result;
      high = mid;
    }
    result = std::move(best);
    return true;
  };
  bool done = attempt(first_k, 0);
  if (!done && first_k < budget) {
    done = search(first_k, budget, 0);
  }
  if (!done && config.retry_keeping_first_piece && durations.size() > 1 && budget > 0) {
    done = search(0, budget, 1);
  }
  if (!done && solved == 0) {
    result.status = RescalingStatus::kOptimizationFailed;  // no bounded solve succeeded at all
  }
  optimizer.setFirstPieceAccelerationBound(0.0);
  return result;
}

}  // namespace mrnav::planning::rlss
