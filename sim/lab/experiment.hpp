#pragma once
/// Batches of independent runs (run r draws everything random from seed S + r) on a thread
/// pool, and their aggregation into the metrics of Table 4.2, Table 4.3 and Sec. 6.4.1.3.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "metrics/metrics.hpp"
#include "scenario/planner_setup.hpp"
#include "lab/simulation.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::lab {

/// Progress of a running experiment, reported periodically from a monitor thread.
struct Progress {
  std::size_t runs_total{0};   ///< runs requested
  std::size_t runs_done{0};    ///< runs finished
  std::size_t runs_active{0};  ///< runs being simulated
  /// Simulated time reached by each active run [s], by run index.
  std::vector<std::pair<std::size_t, double>> active;
  double wall_time_s{0.0};  ///< since the experiment started [s]
};

/// How to run an experiment.
struct ExperimentOptions {
  std::size_t runs{1};    ///< number of runs N >= 1
  std::uint64_t seed{0};  ///< run r uses seed + r
  unsigned jobs{0};       ///< worker threads; 0 = hardware concurrency (at most `runs`)
  RunOptions run;         ///< what every run records (its progress callback is replaced)
  /// Called about every `progress_interval_s` and once after every finished run.
  std::function<void(const Progress&)> on_progress;
  double progress_interval_s{2.0};  ///< seconds between periodic progress reports
  /// When set, gives run r (index, seed) its observer (not owned; it must outlive the run, and
  /// the call may come from any worker thread); null for none.
  std::function<RunObserver*(std::size_t run, std::uint64_t seed)> observer_for_run;
};

/// What an experiment produced.
struct ExperimentResult {
  std::vector<RunResult> runs;  ///< by run index, whatever the thread count
  double wall_time_s{0.0};      ///< of the whole experiment [s]
  unsigned jobs{1};             ///< threads actually used
};

/// Runs `options.runs` independent runs of `scenario` with planners from `factory` on
/// `options.jobs` threads. Results do not depend on the thread count (except wall times) as long
/// as the planners are deterministic. The first exception thrown by a run is rethrown after all
/// threads have stopped.
[[nodiscard]] ExperimentResult runExperiment(const scenario::Scenario& scenario,
                                             const ExperimentOptions& options,
                                             const scenario::PlannerFactory& factory);

/// Mean and sample standard deviation of a per-run quantity over the runs where it is defined.
struct MeanStd {
  double mean{metrics::kNotAvailable};    ///< mean over the runs where defined
  double stddev{metrics::kNotAvailable};  ///< NaN with fewer than two values
  std::size_t count{0};          ///< runs where the quantity was defined
};
[[nodiscard]] MeanStd meanStd(const std::vector<double>& values);

/// Aggregate over all runs. Rates are over all robots of all runs; averages pool robots of all
/// runs; `*_per_run` give Table 4.2's mean (std) over runs.
struct Summary {
  std::size_t runs{0};        ///< number of runs
  std::size_t robots{0};      ///< robots per run
  std::size_t robot_runs{0};  ///< robots x runs
  // Sec. 6.4.1.3 rates.
  double success_rate{metrics::kNotAvailable};           ///< successful robots / robot runs
  double collision_rate{metrics::kNotAvailable};         ///< robots that collided / robot runs
  double deadlock_rate{metrics::kNotAvailable};          ///< deadlocked robots / robot runs
  double static_collision_rate{metrics::kNotAvailable};  ///< robots that hit a static obstacle / robot runs
  double dynamic_collision_rate{
      metrics::kNotAvailable};  ///< robots that hit a dynamic obstacle / robot runs
  double teammate_collision_rate{metrics::kNotAvailable};  ///< robots that hit a teammate / robot runs
  // Counts summed over runs.
  std::size_t successes{0};                        ///< reached and never collided
  std::size_t colliding_robots{0};                 ///< collided at least once
  std::size_t colliding_not_deadlocked_robots{0};  ///< Table 4.3 "# Coll. Robots"
  std::size_t deadlocked_robots{0};                ///< did not reach the goal
  std::size_t stalled_robots{0};                   ///< deadlocked and stationary (Sec. 4.6)
  std::size_t sync_deadlocked_robots{0};  ///< synchronization-induced deadlocks (Sec. 5.6.4)
  std::size_t reached_robots{0};          ///< reached their goal (Table 5.1 "# Goal Reaching")
  std::size_t desired_fallbacks{0};  ///< robots whose shortest path fell back to a straight line
  // Durations pooled over robots of all runs.
  double avg_collision_duration_s{metrics::kNotAvailable};                 ///< colliding robots
  double avg_collision_duration_not_deadlocked_s{metrics::kNotAvailable};  ///< Table 4.3 column
  double avg_navigation_duration_s{metrics::kNotAvailable};          ///< successful robots (Sec. 6.4.1.3)
  double avg_navigation_duration_reached_s{metrics::kNotAvailable};  ///< non-deadlocked (Table 4.3)
  double makespan_s{metrics::kNotAvailable};  ///< mean over runs of the per-run makespan
  // Planning.
  std::size_t planning_iterations{0};        ///< plan() calls of all robots and runs
  std::size_t planning_failures{0};          ///< calls whose nominal plan failed
  std::size_t planning_fallbacks{0};         ///< of which a fallback plan was executed
  std::size_t planning_holds{0};             ///< planning instants skipped by a DSHT hold
  DshtRunStats dsht;  ///< summed over runs (max_constraints: the largest of any run)
  double planning_fail_rate{metrics::kNotAvailable};  ///< failures / iterations
  double avg_planning_ms{metrics::kNotAvailable};     ///< mean wall time per call [ms]
  double p50_planning_ms{metrics::kNotAvailable};     ///< median wall time per call [ms]
  double p99_planning_ms{metrics::kNotAvailable};     ///< 99th percentile wall time per call [ms]
  double max_planning_ms{metrics::kNotAvailable};     ///< largest wall time of a call [ms]
  std::vector<StageStats> stages;            ///< summed over runs, in first-appearance order
  std::vector<std::pair<std::string, std::size_t>> status_counts;
  // Per-run mean (std), Table 4.2 style.
  MeanStd deadlocks_per_run;
  MeanStd sync_deadlocks_per_run;            ///< synchronization-induced deadlocks (Sec. 5.6.4)
  MeanStd reached_per_run;                   ///< robots at their goal (Table 5.1)
  MeanStd makespan_per_run;                  ///< per-run makespan (Table 5.2)
  MeanStd colliding_per_run;                 ///< all colliding robots
  MeanStd colliding_not_deadlocked_per_run;  ///< Table 4.3 "# Coll. Robots"
  MeanStd failures_per_run;
  MeanStd iterations_per_run;
  MeanStd navigation_duration_per_run;  ///< per-run mean over non-deadlocked robots
  MeanStd collision_duration_per_run;   ///< per-run mean over colliding non-deadlocked robots
  MeanStd planning_ms_per_run;          ///< per-run mean planning time
  /// Observations fed to behaviour predictors, summed over robots and runs.
  std::uint64_t predictor_observations{0};
  double simulated_time_s{0.0};         ///< summed over runs
  double wall_time_s{0.0};              ///< of the whole experiment
};

[[nodiscard]] Summary summarize(const ExperimentResult& result);

/// Nearest-rank percentile (p in [0, 100]) of unsorted values; NaN for none.
[[nodiscard]] double percentile(std::vector<double> values, double p);

}  // namespace mrnav::lab
