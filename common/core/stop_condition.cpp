#include "core/stop_condition.hpp"

#include "core/demand.hpp"

#include <algorithm>

namespace mrnav::core {

StopCondition StopCondition::deadline(Clock::time_point deadline) {
  StopCondition c;
  c.deadline_ = deadline;
  return c;
}

StopCondition StopCondition::after(std::chrono::nanoseconds budget) {
  return deadline(Clock::now() + budget);
}

StopCondition StopCondition::afterSeconds(double seconds) {
  if (!(seconds > 0.0)) {
    return StopCondition();
  }
  return after(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(seconds)));
}

StopCondition StopCondition::cancelFlag(std::shared_ptr<const std::atomic<bool>> flag) {
  MRNAV_DEMAND(flag != nullptr, "cancel flag must not be null");
  StopCondition c;
  c.flag_a_ = std::move(flag);
  return c;
}

StopCondition StopCondition::operator||(const StopCondition& other) const {
  StopCondition c;
  c.deadline_ = std::min(deadline_, other.deadline_);
  // At most two flags are composed; a third composition folds into a deadline-free chain.
  c.flag_a_ = flag_a_ ? flag_a_ : other.flag_a_;
  c.flag_b_ = flag_a_ ? (other.flag_a_ ? other.flag_a_ : flag_b_) : other.flag_b_;
  MRNAV_DEMAND(!(flag_a_ && flag_b_ && other.flag_a_), "at most two cancel flags can be composed");
  return c;
}

bool StopCondition::stopRequested() const {
  if ((flag_a_ && flag_a_->load(std::memory_order_relaxed)) ||
      (flag_b_ && flag_b_->load(std::memory_order_relaxed))) {
    return true;
  }
  return deadline_ != Clock::time_point::max() && Clock::now() >= deadline_;
}

std::chrono::nanoseconds StopCondition::remaining() const {
  if (deadline_ == Clock::time_point::max()) {
    return std::chrono::nanoseconds::max();
  }
  return std::max(std::chrono::nanoseconds(0), deadline_ - Clock::now());
}

}  // namespace mrnav::core
