#pragma once
/// Composable termination conditions polled by long-running work (OMPL's
/// PlannerTerminationCondition): a deadline, an external cancel flag, or both.

#include <atomic>
#include <chrono>
#include <memory>

namespace mrnav::core {

/// Cheap-to-copy condition; `stopRequested()` is safe to call from the worker thread at any rate.
class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops.
  StopCondition() = default;

  /// Stops when `deadline` (steady clock) has passed.
  static StopCondition deadline(Clock::time_point deadline);
  /// Stops `budget` after now.
  static StopCondition after(std::chrono::nanoseconds budget);
  /// Stops `seconds` after now; a budget <= 0 never stops (the convention of time-limit keys
  /// such as simulation.planning_time_limit).
  static StopCondition afterSeconds(double seconds);
  /// Stops when `*flag` becomes true; the flag must outlive every copy.
  static StopCondition cancelFlag(std::shared_ptr<const std::atomic<bool>> flag);

  /// Stops when either condition stops.
  [[nodiscard]] StopCondition operator||(const StopCondition& other) const;

  [[nodiscard]] bool stopRequested() const;
  /// Time left before the deadline (max() when there is none).
  [[nodiscard]] std::chrono::nanoseconds remaining() const;

 private:
  Clock::time_point deadline_{Clock::time_point::max()};
  std::shared_ptr<const std::atomic<bool>> flag_a_;
  std::shared_ptr<const std::atomic<bool>> flag_b_;
};

/// Measures wall time of a scope or a section.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  /// Seconds since construction or the last restart().
  [[nodiscard]] double elapsedS() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mrnav::core
