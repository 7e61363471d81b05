#pragma once
// Deterministic stand-in planners for the lab's tests: they exercise the synchronized
// simulation and the metrics without depending on RLSS or eBVC.

#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "scenario/planner_setup.hpp"
#include "planning/planner.hpp"

namespace mrnav::lab::testing {

/// Flies straight at the maximum speed to the end of its desired trajectory, ignoring everyone
/// (continuity 0 tasks only: the plan starts at the current position).
class StraightPlanner : public planning::Planner {
 public:
  explicit StraightPlanner(planning::RobotTask task) : Planner(std::move(task)) {}
  [[nodiscard]] const char* name() const override { return "straight"; }

 protected:
  planning::PlanResult straight(const planning::Snapshot& snapshot) const {
    planning::PlanResult r;
    const Vector3 p = snapshot.state.at(0);
    const Vector3 goal = task().desired.eval(task().desired.duration());
    const double distance = (goal - p).norm();
    r.status = planning::PlanStatus::kSuccess;
    r.trajectory = distance < 1e-9 ? splines::PiecewiseBezier({splines::Bezier(Points{p}, 1.0)})
                                   : splines::PiecewiseBezier({splines::Bezier(
                                         Points{p, goal}, distance / task().max_derivative.at(0))});
    r.stages = {planning::StageTiming{"think", 1e-6}, planning::StageTiming{"act", 2e-6}};
    return r;
  }

 private:
  planning::PlanResult doPlan(const planning::Snapshot& snapshot,
                              const core::StopCondition&) override {
    return straight(snapshot);
  }
};

/// Always fails (search failed).
class FailingPlanner final : public planning::Planner {
 public:
  explicit FailingPlanner(planning::RobotTask task) : Planner(std::move(task)) {}
  [[nodiscard]] const char* name() const override { return "failing"; }

 private:
  planning::PlanResult doPlan(const planning::Snapshot&, const core::StopCondition&) override {
    planning::PlanResult r;
    r.status = planning::PlanStatus::kSearchFailed;
    r.message = "always fails";
    return r;
  }
};

/// Succeeds with a straight plan at its first call, fails afterwards.
class SucceedOncePlanner final : public StraightPlanner {
 public:
  using StraightPlanner::StraightPlanner;

 private:
  planning::PlanResult doPlan(const planning::Snapshot& snapshot,
                              const core::StopCondition&) override {
    if (calls_++ == 0) {
      return straight(snapshot);
    }
    planning::PlanResult r;
    r.status = planning::PlanStatus::kOptimizationFailed;
    return r;
  }
  int calls_{0};
};

/// What a recording planner saw at one call.
struct SeenSnapshot {
  double time{0.0};
  Vector3 own{Vector3::Zero()};
  std::map<std::uint32_t, Vector3> others;
  bool has_previous{false};
  Vector3 previous_start{Vector3::Zero()};
};

/// Shared log of every recording planner's calls, by robot id.
struct SnapshotLog {
  std::mutex mutex;
  std::map<std::uint32_t, std::vector<SeenSnapshot>> calls;
};

/// A straight planner that logs its snapshots.
class RecordingPlanner final : public StraightPlanner {
 public:
  RecordingPlanner(planning::RobotTask task, std::shared_ptr<SnapshotLog> log)
      : StraightPlanner(std::move(task)), log_(std::move(log)) {}

 private:
  planning::PlanResult doPlan(const planning::Snapshot& snapshot,
                              const core::StopCondition&) override {
    SeenSnapshot seen;
    seen.time = snapshot.time;
    seen.own = snapshot.state.at(0);
    for (const planning::SensedRobot& r : snapshot.robots) {
      seen.others[r.id.value] = r.position;
    }
    seen.has_previous = !snapshot.previous.empty();
    if (seen.has_previous) {
      seen.previous_start = snapshot.previous.eval(0.0);
    }
    {
      const std::lock_guard<std::mutex> lock(log_->mutex);
      log_->calls[task().id.value].push_back(seen);
    }
    return straight(snapshot);
  }
  std::shared_ptr<SnapshotLog> log_;
};

template <class P>
scenario::PlannerFactory factoryOf() {
  return [](const planning::RobotTask& task) { return std::make_unique<P>(task); };
}

}  // namespace mrnav::lab::testing
