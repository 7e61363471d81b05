#pragma once
/// Pieces the synchronized and the asynchronous simulation share (internal to the lab): what a
/// robot executes, the planning counters of a run, collision sampling and trajectory output.

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lab/obstacle_world.hpp"
#include "lab/simulation.hpp"
#include "metrics/metrics.hpp"
#include "planning/planner.hpp"
#include "scenario/planner_setup.hpp"
#include "scenario/run_setup.hpp"
#include "scenario/scenario.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::lab::detail {

inline constexpr double kTimeEpsilon = 1e-9;

/// What a robot executes: a planned trajectory started at `base` (absolute time), or holding a
/// position at rest before its first successful plan. After the end of its trajectory a robot
/// holds the final position at rest.
class Motion {
 public:
  explicit Motion(const Vector3& hold) : hold_(hold) {}
  Motion(splines::PiecewiseBezier trajectory, double base);

  [[nodiscard]] Vector3 position(double t) const {
    return trajectory_.empty() ? hold_ : trajectory_.eval(t - base_);
  }
  /// Derivatives 0..continuity at time t.
  [[nodiscard]] std::vector<Vector3> state(double t, int continuity) const;
  /// The executed trajectory re-based to start at t (empty before the first plan or after the end).
  [[nodiscard]] splines::PiecewiseBezier previous(double t) const;
  [[nodiscard]] double speedBound() const { return speed_bound_; }

 private:
  splines::PiecewiseBezier trajectory_;
  double base_{0.0};
  Vector3 hold_{Vector3::Zero()};
  double speed_bound_{0.0};
};

/// Per-robot planning counters of one run and the RunResult fields they fill.
class PlanBook {
 public:
  explicit PlanBook(std::size_t robots);
  /// Counts one plan() call of `robot` made at simulated time `t` (timings, status, failures
  /// into `result`); returns whether the robot executes plan.trajectory (success or fallback).
  bool record(RunResult& result, std::size_t robot, double t, planning::PlanResult& plan);
  /// Counts a planning instant skipped because the DSHT active set said hold.
  void hold(std::size_t robot) { ++holds_[robot]; }
  /// Fills the planning fields of result.robots (already the recorder's outcomes) and the
  /// status counts.
  void finish(RunResult& result, const scenario::RunSetup& world) const;

 private:
  std::vector<std::size_t> iterations_;
  std::vector<std::size_t> failures_;
  std::vector<std::size_t> fallbacks_;
  std::vector<std::size_t> holds_;
  std::vector<double> planning_seconds_;
  /// The robot's calls have failed with start_infeasible since its last other call.
  std::vector<bool> start_infeasible_streak_;
  std::map<std::string, std::size_t> status_counts_;
};

/// The robots of a run: one planner per robot from `factory`, each at rest at its start.
struct Team {
  Team(const scenario::RunSetup& world, const scenario::PlannerFactory& factory);
  std::vector<std::unique_ptr<planning::Planner>> planners;
  std::vector<Motion> motions;
  std::vector<metrics::RobotBody> bodies;
  /// Every robot's executed position at time t (one buffer, overwritten by the next call).
  [[nodiscard]] const Points& positionsAt(double t);
  /// Every robot's executed velocity at time t (a buffer of its own, overwritten by the next call).
  [[nodiscard]] const Points& velocitiesAt(double t);

 private:
  Points positions_;
  Points velocities_;
};

/// Records the map boxes and the desired-trajectory waypoints of `world` into `result`.
void recordWorld(const scenario::RunSetup& world, const RunOptions& options, RunResult& result);

/// Collision samples over (t, t + length]: n = ceil(v_max * length / collision_sample_distance)
/// equal substeps (1 <= n <= max_samples_per_period), the last one exactly at `t_end`; each
/// sample is also handed to `observer` when one is given. With `obstacles`, the dynamic
/// obstacles are advanced to every sample (with the robots' positions and `velocities_at`),
/// their true boxes are recorded and v_max grows by their speed cap (relative motion).
void sampleInterval(metrics::MetricsRecorder& recorder, const scenario::SimulationConfig& sim,
                    double t, double length, double t_end, double v_max,
                    const std::function<const Points&(double)>& positions_at,
                    RunObserver* observer = nullptr, ObstacleWorld* obstacles = nullptr,
                    const std::function<const Points&(double)>& velocities_at = {});

/// The executed positions every output period.
class TrajectoryOutput {
 public:
  TrajectoryOutput(bool enabled, double period, std::size_t robots);
  /// Outputs every sample time before `t_end` (up to and including it when `inclusive`).
  void until(double t_end, bool inclusive, const std::function<const Points&(double)>& positions_at,
             RunResult& result);
  /// The last samples of a run that ended at `t`: every output time up to t, and t itself.
  void finish(double t, const std::function<const Points&(double)>& positions_at,
              RunResult& result);

 private:
  bool enabled_;
  double period_;
  std::size_t robots_;
  std::size_t next_{0};
};

}  // namespace mrnav::lab::detail
