#include "lab/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/stop_condition.hpp"

namespace mrnav::lab {
namespace {

enum class RunState : int { kPending = 0, kActive = 1, kDone = 2 };

}  // namespace

ExperimentResult runExperiment(const scenario::Scenario& scenario, const ExperimentOptions& options,
                               const scenario::PlannerFactory& factory) {
  if (options.runs == 0) {
    throw std::invalid_argument("runExperiment: runs must be >= 1");
  }
  const core::Stopwatch wall;
  unsigned jobs =
      options.jobs != 0 ? options.jobs : std::max(1U, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, options.runs));

  ExperimentResult result;
  result.jobs = jobs;
  result.runs.resize(options.runs);
  std::vector<std::atomic<int>> states(options.runs);
  std::vector<std::atomic<double>> sim_times(options.runs);
  for (std::size_t r = 0; r < options.runs; ++r) {
    states[r].store(static_cast<int>(RunState::kPending));
    sim_times[r].store(0.0);
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t finished_workers = 0;
  std::size_t runs_done = 0;
  std::exception_ptr failure;

  auto worker = [&]() {
    while (!abort.load()) {
      const std::size_t r = next.fetch_add(1);
      if (r >= options.runs) {
        break;
      }
      states[r].store(static_cast<int>(RunState::kActive));
      try {
        RunOptions run_options = options.run;
        run_options.progress = [&sim_times, r](double t) { sim_times[r].store(t); };
        if (options.observer_for_run) {
          run_options.observer = options.observer_for_run(r, options.seed + r);
        }
        RunResult run = simulateRun(scenario, options.seed + r, factory, run_options);
        run.index = r;
        result.runs[r] = std::move(run);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) {
          failure = std::current_exception();
        }
        abort.store(true);
      }
      states[r].store(static_cast<int>(RunState::kDone));
      {
        const std::lock_guard<std::mutex> lock(mutex);
        ++runs_done;
      }
      changed.notify_all();
    }
    {
      const std::lock_guard<std::mutex> lock(mutex);
      ++finished_workers;
    }
    changed.notify_all();
  };

  std::vector<std::thread> threads;
  threads.reserve(jobs);
  for (unsigned j = 0; j < jobs; ++j) {
    threads.emplace_back(worker);
  }

  auto report = [&]() {
    if (!options.on_progress) {
      return;
    }
    Progress p;
    p.runs_total = options.runs;
    for (std::size_t r = 0; r < options.runs; ++r) {
      const auto s = static_cast<RunState>(states[r].load());
      if (s == RunState::kDone) {
        ++p.runs_done;
      } else if (s == RunState::kActive) {
        ++p.runs_active;
        p.active.emplace_back(r, sim_times[r].load());
      }
    }
    p.wall_time_s = wall.elapsedS();
    options.on_progress(p);
  };

  {
    // Wakes up on every finished run and at least every progress interval.
    std::unique_lock<std::mutex> lock(mutex);
    const auto interval = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::duration<double>(std::max(0.05, options.progress_interval_s)));
    std::size_t seen_done = 0;
    while (finished_workers < jobs) {
      changed.wait_for(lock, interval,
                       [&] { return runs_done != seen_done || finished_workers >= jobs; });
      seen_done = runs_done;
      lock.unlock();
      report();
      lock.lock();
    }
  }
  // The last run may finish between the loop's final report and its exit check.
  report();
  for (std::thread& t : threads) {
    t.join();
  }
  if (failure) {
    std::rethrow_exception(failure);
  }
  result.wall_time_s = wall.elapsedS();
  return result;
}

MeanStd meanStd(const std::vector<double>& values) {
  MeanStd m;
  double sum = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++m.count;
    }
  }
  if (m.count == 0) {
    return m;
  }
  m.mean = sum / static_cast<double>(m.count);
  if (m.count >= 2) {
    double sq = 0.0;
    for (double v : values) {
      if (std::isfinite(v)) {
        sq += (v - m.mean) * (v - m.mean);
      }
    }
    m.stddev = std::sqrt(sq / static_cast<double>(m.count - 1));
  }
  return m;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) {
    return metrics::kNotAvailable;
  }
  std::sort(values.begin(), values.end());
  const double rank =
      std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(values.size()));
  const auto index = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return values[std::min(index, values.size() - 1)];
}

Summary summarize(const ExperimentResult& result) {
  Summary s;
  s.runs = result.runs.size();
  s.wall_time_s = result.wall_time_s;
  double collision_sum = 0.0;
  double collision_nd_sum = 0.0;
  double nav_success_sum = 0.0;
  double nav_reached_sum = 0.0;
  std::size_t reached = 0;
  std::size_t static_colliding = 0;
  std::size_t dynamic_colliding = 0;
  std::size_t teammate_colliding = 0;
  std::vector<double> makespans;
  std::vector<double> deadlocks;
  std::vector<double> sync_deadlocks;
  std::vector<double> reached_counts;
  std::vector<double> colliding;
  std::vector<double> colliding_nd;
  std::vector<double> failures;
  std::vector<double> iterations;
  std::vector<double> navigation;
  std::vector<double> collision_durations;
  std::vector<double> planning_ms;
  std::vector<double> calls;
  std::map<std::string, std::size_t> statuses;
  for (const RunResult& run : result.runs) {
    const metrics::RunMetrics m = metrics::computeRunMetrics(run.robots);
    s.robots = std::max(s.robots, m.robots);
    s.robot_runs += m.robots;
    s.successes += m.successes;
    s.colliding_robots += m.colliding;
    s.colliding_not_deadlocked_robots += m.colliding_not_deadlocked;
    s.deadlocked_robots += m.deadlocked;
    s.stalled_robots += m.stalled;
    s.sync_deadlocked_robots += m.sync_deadlocked;
    reached += m.reached;
    static_colliding += m.static_colliding;
    dynamic_colliding += m.dynamic_colliding;
    teammate_colliding += m.teammate_colliding;
    s.planning_iterations += m.planning_iterations;
    s.planning_failures += m.planning_failures;
    s.planning_fallbacks += m.planning_fallbacks;
    s.simulated_time_s += run.end_time_s;
    s.predictor_observations += run.predictor_observations;
    s.dsht.used = s.dsht.used || run.dsht.used;
    s.dsht.signals_broadcast += run.dsht.signals_broadcast;
    s.dsht.signals_repeated += run.dsht.signals_repeated;
    s.dsht.signals_dropped += run.dsht.signals_dropped;
    s.dsht.signal_deliveries += run.dsht.signal_deliveries;
    s.dsht.signals_stale += run.dsht.signals_stale;
    s.dsht.holds += run.dsht.holds;
    s.dsht.gaps += run.dsht.gaps;
    s.dsht.capacity_resets += run.dsht.capacity_resets;
    s.dsht.bound_violations += run.dsht.bound_violations;
    s.dsht.active_sets += run.dsht.active_sets;
    s.dsht.max_constraints = std::max(s.dsht.max_constraints, run.dsht.max_constraints);
    s.dsht.constraints_sum += run.dsht.constraints_sum;
    sync_deadlocks.push_back(static_cast<double>(m.sync_deadlocked));
    reached_counts.push_back(static_cast<double>(m.reached));
    for (const metrics::RobotOutcome& o : run.robots) {
      s.desired_fallbacks += o.desired_fallback ? 1 : 0;
      s.planning_holds += o.planning_holds;
      if (o.collided) {
        collision_sum += o.collision_duration_s;
        if (!o.deadlocked) {
          collision_nd_sum += o.collision_duration_s;
        }
      }
      if (o.success) {
        nav_success_sum += o.navigation_duration_s;
      }
      if (o.reached_goal) {
        nav_reached_sum += o.navigation_duration_s;
      }
    }
    makespans.push_back(m.makespan_s);
    deadlocks.push_back(static_cast<double>(m.deadlocked));
    colliding.push_back(static_cast<double>(m.colliding));
    colliding_nd.push_back(static_cast<double>(m.colliding_not_deadlocked));
    failures.push_back(static_cast<double>(m.planning_failures));
    iterations.push_back(static_cast<double>(m.planning_iterations));
    navigation.push_back(m.avg_navigation_duration_reached_s);
    collision_durations.push_back(m.avg_collision_duration_not_deadlocked_s);
    planning_ms.push_back(run.planning.call_seconds.empty()
                              ? metrics::kNotAvailable
                              : 1e3 * m.planning_seconds /
                                    static_cast<double>(run.planning.call_seconds.size()));
    calls.insert(calls.end(), run.planning.call_seconds.begin(), run.planning.call_seconds.end());
    for (const StageStats& stage : run.planning.stages) {
      auto it = std::find_if(s.stages.begin(), s.stages.end(),
                             [&](const StageStats& x) { return x.stage == stage.stage; });
      if (it == s.stages.end()) {
        s.stages.push_back(StageStats{stage.stage, 0, 0.0, 0.0});
        it = std::prev(s.stages.end());
      }
      it->calls += stage.calls;
      it->total_s += stage.total_s;
      it->max_s = std::max(it->max_s, stage.max_s);
    }
    for (const auto& [name, count] : run.planning.status_counts) {
      statuses[name] += count;
    }
  }
  auto ratio = [](double num, std::size_t den) {
    return den == 0 ? metrics::kNotAvailable : num / static_cast<double>(den);
  };
  s.success_rate = ratio(static_cast<double>(s.successes), s.robot_runs);
  s.collision_rate = ratio(static_cast<double>(s.colliding_robots), s.robot_runs);
  s.deadlock_rate = ratio(static_cast<double>(s.deadlocked_robots), s.robot_runs);
  s.static_collision_rate = ratio(static_cast<double>(static_colliding), s.robot_runs);
  s.dynamic_collision_rate = ratio(static_cast<double>(dynamic_colliding), s.robot_runs);
  s.teammate_collision_rate = ratio(static_cast<double>(teammate_colliding), s.robot_runs);
  s.avg_collision_duration_s = ratio(collision_sum, s.colliding_robots);
  s.avg_collision_duration_not_deadlocked_s =
      ratio(collision_nd_sum, s.colliding_not_deadlocked_robots);
  s.avg_navigation_duration_s = ratio(nav_success_sum, s.successes);
  s.avg_navigation_duration_reached_s = ratio(nav_reached_sum, reached);
  s.makespan_s = meanStd(makespans).mean;
  s.planning_fail_rate = ratio(static_cast<double>(s.planning_failures), s.planning_iterations);
  if (!calls.empty()) {
    double sum = 0.0;
    for (double c : calls) {
      sum += c;
    }
    s.avg_planning_ms = 1e3 * sum / static_cast<double>(calls.size());
    s.p50_planning_ms = 1e3 * percentile(calls, 50.0);
    s.p99_planning_ms = 1e3 * percentile(calls, 99.0);
    s.max_planning_ms = 1e3 * *std::max_element(calls.begin(), calls.end());
  }
  s.status_counts.assign(statuses.begin(), statuses.end());
  s.reached_robots = reached;
  s.deadlocks_per_run = meanStd(deadlocks);
  s.sync_deadlocks_per_run = meanStd(sync_deadlocks);
  s.reached_per_run = meanStd(reached_counts);
  s.makespan_per_run = meanStd(makespans);
  s.colliding_per_run = meanStd(colliding);
  s.colliding_not_deadlocked_per_run = meanStd(colliding_nd);
  s.failures_per_run = meanStd(failures);
  s.iterations_per_run = meanStd(iterations);
  s.navigation_duration_per_run = meanStd(navigation);
  s.collision_duration_per_run = meanStd(collision_durations);
  s.planning_ms_per_run = meanStd(planning_ms);
  return s;
}

}  // namespace mrnav::lab
