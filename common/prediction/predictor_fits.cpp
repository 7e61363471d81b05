#include "prediction/predictor_fits.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "prediction/behavior_models.hpp"

namespace mrnav::prediction {
namespace {

// The model classes' degenerate-distance threshold (behavior_models.cpp).
constexpr double kDegenerate = 1e-9;

Vector3 clampToBox(const Vector3& p, const Vector3& lo, const Vector3& hi) { return p.cwiseMax(lo).cwiseMin(hi); }

ceres::Solver::Options solverOptions(const PredictorConfig& config) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;  // the only minimiser with parameter bounds
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = config.fit_max_iterations;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = 1e-10;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-10;
  return options;
}

ceres::Problem::Options problemOptions() {
  ceres::Problem::Options options;
  options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.enable_fast_removal = false;
  return options;
}

// Goal estimation with the ray parameters eliminated: for a fixed g the optimal t_k >= 0 is
// max(0, u_k . (g - p_k)) |v_k|^-1 with u_k = v_k / |v_k|, so residual k is g minus its projection
// onto ray k, (I - [t_k > 0] u_k u_k^T)(g - p_k). The cost is the squared distance to convex sets:
// convex and continuously differentiable, and equal to the text's problem minimised over t_k.
class RayDistanceCost final : public ceres::CostFunction {
 public:
  RayDistanceCost(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xd& directions)
      : positions_(positions), directions_(directions) {
    set_num_residuals(static_cast<int>(3 * positions.cols()));
    mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> g(parameters[0]);
    const Eigen::Index n = positions_.cols();
    for (Eigen::Index k = 0; k < n; ++k) {
      const Vector3 d = g - positions_.col(k);
      const Vector3 u = directions_.col(k);
      const double along = u.dot(d);
      const bool on_ray = along > 0.0;
      Eigen::Map<Eigen::Vector3d>(residuals + 3 * k) = on_ray ? Vector3(d - along * u) : d;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(jacobians[0] + 9 * k);
        j.setIdentity();
        if (on_ray) {
          j.noalias() -= u * u.transpose();
        }
      }
    }
    return true;
  }

 private:
  const Eigen::Matrix3Xd& positions_;
  const Eigen::Matrix3Xd& directions_;
};

// L1 rotation centre fit: residual r_k = v_k . (p_k - c) (horizontal components), replaced by the
// smoothed r~_k = r_k sqrt(2a / (h_k + a)), h_k = sqrt(a^2 + r_k^2), so that 1/2 sum r~_k^2 =
// sum a (h_k - a): the pseudo-Huber function, |r| a - a^2 + O(a^2/|r|) for |r| >> a and r^2/2 near 0.
// One residual block with an analytic Jacobian (docs/prediction.md "L1 fit").
class SmoothedAbsoluteDotCost final : public ceres::CostFunction {
 public:
  SmoothedAbsoluteDotCost(const Eigen::Matrix2Xd& positions, const Eigen::Matrix2Xd& velocities, double smoothing)
      : positions_(positions), velocities_(velocities), a_(smoothing) {
    set_num_residuals(static_cast<int>(positions.cols()));
    mutable_parameter_block_sizes()->push_back(2);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector2d> c(parameters[0]);
    const Eigen::Index n = positions_.cols();
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector2d v = velocities_.col(k);
      const double r = v.dot(positions_.col(k) - c);
      const double h = std::sqrt(a_ * a_ + r * r);
      const double w = std::sqrt(2.0 * a_ / (h + a_));
      residuals[k] = r * w;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        const double dr = w * (1.0 - r * r / (2.0 * h * (h + a_)));  // d r~ / d r
        jacobians[0][2 * k] = -dr * v.x();
        jacobians[0][2 * k + 1] = -dr * v.y();
      }
    }
    return true;
  }

 private:
  const Eigen::Matrix2Xd& positions_;
  const Eigen::Matrix2Xd& velocities_;
  double a_;
};

// The s, f fit shared by the goal attractive and rotating predictors: v_k ~ s d_k + f u_k with
// unit (or zero) directions d_k, s in [0, s_max], f in [f_min, f_max].
BoxedLeastSquares2 fitSpeedAndRepulsion(const Eigen::Matrix3Xd& directions, const FitInput& input,
                                        const PredictorConfig& config) {
  const Eigen::Matrix3Xd& u = input.repulsion;
  const Eigen::Matrix3Xd& v = input.obstacle_velocities;
  const double aa = directions.squaredNorm();
  const double ab = directions.cwiseProduct(u).sum();
  const double bb = u.squaredNorm();
  const double ar = directions.cwiseProduct(v).sum();
  const double br = u.cwiseProduct(v).sum();
  return solveBoxedLeastSquares2(aa, ab, bb, ar, br, 0.0, config.max_desired_speed, config.min_repulsion_strength,
                                 config.max_repulsion_strength);
}

Eigen::Matrix3Xd unitDirections(const Eigen::Matrix3Xd& vectors) {
  Eigen::Matrix3Xd out(3, vectors.cols());
  for (Eigen::Index k = 0; k < vectors.cols(); ++k) {
    const double n = vectors.col(k).norm();
    out.col(k) = n < kDegenerate ? Vector3::Zero() : Vector3(vectors.col(k) / n);
  }
  return out;
}

// Starting point of the goal fit: where the latest ray leaves the goal box. When the rays are
// parallel (an obstacle heading straight for its goal, or a constant velocity one) every point of
// the latest ray ahead of all samples is a minimiser; the fit then keeps this one, which predicts
// that the obstacle goes on (docs/prediction.md "Goal estimation"). Otherwise the problem has a
// unique minimiser (convex) and the start only affects the iteration count.
// Where the ray from `p` along the unit (or zero) direction `u` leaves the goal box; `p` clamped
// into the box for a zero direction.
Vector3 boxExit(const Vector3& from, const Vector3& u, const PredictorConfig& config) {
  const Vector3 p = clampToBox(from, config.goal_box_min, config.goal_box_max);
  double exit = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (u[i] > kDegenerate) {
      exit = std::min(exit, (config.goal_box_max[i] - p[i]) / u[i]);
    } else if (u[i] < -kDegenerate) {
      exit = std::min(exit, (config.goal_box_min[i] - p[i]) / u[i]);
    }
  }
  return std::isfinite(exit) ? clampToBox(p + exit * u, config.goal_box_min, config.goal_box_max) : p;
}

Vector3 goalStart(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xd& directions, const PredictorConfig& config) {
  const Eigen::Index last = positions.cols() - 1;
  return boxExit(positions.col(last), directions.col(last), config);
}

// The heading candidate: where the mean direction of travel, from the latest position, leaves the
// goal box (docs/prediction.md "Heading candidate").
Vector3 headingGoal(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xd& velocities,
                    const PredictorConfig& config) {
  const Vector3 mean = unitDirections(velocities).rowwise().mean();
  const double n = mean.norm();
  return boxExit(positions.col(positions.cols() - 1), n < kDegenerate ? Vector3::Zero() : Vector3(mean / n), config);
}

// The text's goal estimation (Sec. 6.4.1.2) for the rays p_k + t v_k, t >= 0, with v_k the given
// velocities, bounded to the goal box (Ceres, bounded trust region).
Vector3 estimateGoal(const Eigen::Matrix3Xd& positions, const Eigen::Matrix3Xd& velocities,
                     const PredictorConfig& config) {
  const Eigen::Matrix3Xd directions = unitDirections(velocities);
  const Vector3 start = goalStart(positions, directions, config);
  double g[3] = {start.x(), start.y(), start.z()};
  RayDistanceCost cost(positions, directions);
  ceres::Problem problem(problemOptions());
  problem.AddResidualBlock(&cost, nullptr, g);
  for (int i = 0; i < 3; ++i) {
    problem.SetParameterLowerBound(g, i, config.goal_box_min[i]);
    problem.SetParameterUpperBound(g, i, config.goal_box_max[i]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solverOptions(config), &problem, &summary);
  // On a solver failure g keeps the best iterate Ceres accepted (at worst the feasible start).
  return {g[0], g[1], g[2]};
}

// The text's rotation centre estimation (Sec. 6.4.1.2), horizontal components, bounded to the
// centre box, with the L1 objective smoothed (Ceres, bounded trust region).
Eigen::Vector2d estimateRotationCenter(const Eigen::Matrix2Xd& p, const Eigen::Matrix2Xd& v,
                                       const PredictorConfig& config) {
  const Eigen::Vector2d lo = config.rotation_center_box_min.head<2>();
  const Eigen::Vector2d hi = config.rotation_center_box_max.head<2>();
  // Start: the L2 solution of v_k . c = v_k . p_k with a small ridge towards the mean position.
  const Eigen::Vector2d centroid = p.rowwise().mean();
  Eigen::Matrix2d a = v * v.transpose();
  const double ridge = 1e-6 * (a.trace() + 1.0);
  a.diagonal().array() += ridge;
  const Eigen::Vector2d b = v * (v.cwiseProduct(p).colwise().sum().transpose()) + ridge * centroid;
  Eigen::Vector2d start = a.ldlt().solve(b);
  if (!start.allFinite()) {
    start = centroid;
  }
  double c[2] = {std::clamp(start.x(), lo.x(), hi.x()), std::clamp(start.y(), lo.y(), hi.y())};
  SmoothedAbsoluteDotCost cost(p, v, config.rotation_fit_smoothing);
  ceres::Problem problem(problemOptions());
  problem.AddResidualBlock(&cost, nullptr, c);
  for (int i = 0; i < 2; ++i) {
    problem.SetParameterLowerBound(c, i, lo[i]);
    problem.SetParameterUpperBound(c, i, hi[i]);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solverOptions(config), &problem, &summary);
  return {c[0], c[1]};
}

// The (s, f) fit along the directions of `vectors` (normalised; zero stays zero) with its sum of
// squared velocity errors |v_k - s d_k - f u_k|^2.
struct AlongFit {
  double speed{0.0};
  double repulsion{0.0};
  double cost{0.0};
};
AlongFit fitAlong(const Eigen::Matrix3Xd& vectors, const FitInput& input, const PredictorConfig& config) {
  const Eigen::Matrix3Xd directions = unitDirections(vectors);
  const BoxedLeastSquares2 sf = fitSpeedAndRepulsion(directions, input, config);
  const double cost = (input.obstacle_velocities - sf.x * directions - sf.y * input.repulsion).squaredNorm();
  return {sf.x, sf.y, cost};
}

}  // namespace

Vector3 repulsionFeature(const Vector3& obstacle_position, const Vector3& robot_position) {
  const Vector3 away = obstacle_position - robot_position;
  const double d = away.norm();
  return d < kDegenerate ? Vector3::Zero() : Vector3(away / (d * d * d));
}

BoxedLeastSquares2 solveBoxedLeastSquares2(double aa, double ab, double bb, double ar, double br, double x_lo,
                                           double x_hi, double y_lo, double y_hi) {
  const auto cost = [&](double x, double y) {
    return x * x * aa + 2.0 * x * y * ab + y * y * bb - 2.0 * x * ar - 2.0 * y * br;
  };
  const auto best_x = [&](double y) { return aa > 0.0 ? std::clamp((ar - y * ab) / aa, x_lo, x_hi) : x_lo; };
  const auto best_y = [&](double x) { return bb > 0.0 ? std::clamp((br - x * ab) / bb, y_lo, y_hi) : y_lo; };
  const double det = aa * bb - ab * ab;
  if (aa > 0.0 && bb > 0.0 && det > 1e-12 * aa * bb) {
    const double x = (ar * bb - br * ab) / det;
    const double y = (aa * br - ab * ar) / det;
    if (x >= x_lo && x <= x_hi && y >= y_lo && y <= y_hi) {
      return {x, y};
    }
  }
  // The optimum lies on an edge of the box; on each edge it is the clamped 1-D minimiser.
  const BoxedLeastSquares2 candidates[4] = {
      {best_x(y_lo), y_lo}, {best_x(y_hi), y_hi}, {x_lo, best_y(x_lo)}, {x_hi, best_y(x_hi)}};
  BoxedLeastSquares2 best = candidates[0];
  double best_cost = cost(best.x, best.y);
  for (const BoxedLeastSquares2& c : candidates) {
    const double value = cost(c.x, c.y);
    if (value < best_cost) {
      best_cost = value;
      best = c;
    }
  }
  return best;
}

GoalAttractiveFit fitGoalAttractiveRepulsive(const FitInput& input, const PredictorConfig& config) {
  GoalAttractiveFit best;
  double best_cost = std::numeric_limits<double>::infinity();
  // Fits s, f for `goal`, keeps the best goal so far and returns the fitted f.
  const auto consider = [&](const Vector3& goal) {
    const AlongFit a = fitAlong((-input.obstacle_positions).colwise() + goal, input, config);
    if (a.cost < best_cost) {
      best_cost = a.cost;
      best = {goal, a.speed, a.repulsion};
    }
    return a.repulsion;
  };
  Eigen::Matrix3Xd desired = input.obstacle_velocities;
  for (int round = 0; round <= config.refinement_rounds; ++round) {
    const double repulsion = consider(estimateGoal(input.obstacle_positions, desired, config));
    if (config.heading_goal_candidate) {
      consider(headingGoal(input.obstacle_positions, desired, config));
    }
    desired = input.obstacle_velocities - repulsion * input.repulsion;
  }
  return best;
}

ConstantVelocityFit fitConstantVelocityRepulsive(const FitInput& input, const PredictorConfig& config) {
  // For a fixed f the best v is mean(v_k - f u_k); the remaining problem in f is a 1-D convex
  // quadratic, so the bounded optimum is its clamped minimiser (exact, no iterative solver).
  const Vector3 v_mean = input.obstacle_velocities.rowwise().mean();
  const Vector3 u_mean = input.repulsion.rowwise().mean();
  const Eigen::Matrix3Xd dv = input.obstacle_velocities.colwise() - v_mean;
  const Eigen::Matrix3Xd du = input.repulsion.colwise() - u_mean;
  const double den = du.squaredNorm();
  ConstantVelocityFit fit;
  fit.repulsion = den > 0.0 ? std::clamp(du.cwiseProduct(dv).sum() / den, config.min_repulsion_strength,
                                                  config.max_repulsion_strength)
                                     : std::clamp(0.0, config.min_repulsion_strength, config.max_repulsion_strength);
  fit.velocity = v_mean - fit.repulsion * u_mean;
  return fit;
}

RotatingFit fitRotatingRepulsive(const FitInput& input, const PredictorConfig& config) {
  RotatingFit best;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Matrix3Xd desired = input.obstacle_velocities;
  const double height = std::clamp(input.obstacle_positions.row(2).mean(), config.rotation_center_box_min.z(),
                                   config.rotation_center_box_max.z());
  for (int round = 0; round <= config.refinement_rounds; ++round) {
    const Eigen::Vector2d c = estimateRotationCenter(input.obstacle_positions.topRows<2>(), desired.topRows<2>(), config);
    const Vector3 center(c.x(), c.y(), height);
    Eigen::Matrix3Xd tangents(3, input.obstacle_positions.cols());
    for (Eigen::Index k = 0; k < tangents.cols(); ++k) {
      tangents.col(k) = Vector3::UnitZ().cross(Vector3(input.obstacle_positions.col(k) - center));
    }
    const AlongFit a = fitAlong(tangents, input, config);
    if (a.cost < best_cost) {
      best_cost = a.cost;
      best = {center, a.speed, a.repulsion};
    }
    desired = input.obstacle_velocities - a.repulsion * input.repulsion;
  }
  return best;
}

double averageVelocityError(const planning::BehaviorHypothesis& hypothesis, const FitInput& input) {
  const Eigen::Index n = input.obstacle_positions.cols();
  if (n == 0) {
    return 0.0;
  }
  double sum = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Vector3 p = input.obstacle_positions.col(k);
    const Vector3 desired = hypothesis.movement->desiredVelocity(p);
    const Vector3 predicted =
        hypothesis.interaction == nullptr
            ? desired
            : hypothesis.interaction->velocity(p, desired, input.robot_positions.col(k), input.robot_velocities.col(k));
    sum += (input.obstacle_velocities.col(k) - predicted).norm();
  }
  return sum / static_cast<double>(n);
}

std::vector<double> softmaxProbabilities(const std::vector<double>& errors, double base) {
  std::vector<double> out(errors.size(), 0.0);
  if (errors.empty()) {
    return out;
  }
  const double smallest = *std::min_element(errors.begin(), errors.end());
  const double log_base = std::log(base);
  double sum = 0.0;
  for (std::size_t j = 0; j < errors.size(); ++j) {
    out[j] = std::exp((errors[j] - smallest) * log_base);
    sum += out[j];
  }
  for (double& p : out) {
    p /= sum;
  }
  return out;
}

}  // namespace mrnav::prediction
