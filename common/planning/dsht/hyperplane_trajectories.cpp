#include "planning/dsht/hyperplane_trajectories.hpp"

#include "core/demand.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace mrnav::planning::dsht {

namespace {

// complete_from of a track whose newest frame is missing: no window is gap-free until the next
// stored frame.
constexpr Frame kNoFrame = std::numeric_limits<Frame>::max();
// Times beyond this are rejected so that frame arithmetic cannot overflow [s].
constexpr double kMaxAbsTime = 1e9;


}  // namespace

const char* toString(SampleOutcome outcome) {
  switch (outcome) {
    case SampleOutcome::kRecorded:
      return "recorded";
    case SampleOutcome::kMerged:
      return "merged";
    case SampleOutcome::kBeforeTail:
      return "before_tail";
    case SampleOutcome::kResetAfterGap:
      return "reset_after_gap";
    case SampleOutcome::kResetAtCapacity:
      return "reset_at_capacity";
    case SampleOutcome::kInvalidGap:
      return "invalid_gap";
    case SampleOutcome::kRejectedOrder:
      return "rejected_order";
    case SampleOutcome::kRejectedInput:
      return "rejected_input";
  }
  return "unknown";
}

const char* toString(SignalOutcome outcome) {
  switch (outcome) {
    case SignalOutcome::kApplied:
      return "applied";
    case SignalOutcome::kStale:
      return "stale";
    case SignalOutcome::kRejected:
      return "rejected";
  }
  return "unknown";
}

const char* toString(ActiveSetStatus status) {
  switch (status) {
    case ActiveSetStatus::kReady:
      return "ready";
    case ActiveSetStatus::kHold:
      return "hold";
  }
  return "unknown";
}

HyperplaneTrajectories::RunRing::RunRing(int capacity)
    : storage_(static_cast<std::size_t>(std::min(capacity, 16))), capacity_(capacity) {}

void HyperplaneTrajectories::RunRing::pushBack(const Run& run) {
  MRNAV_DEMAND(!full(), "RunRing::pushBack on a full ring");
  if (size_ == static_cast<int>(storage_.size())) {
    std::vector<Run> grown(std::min(2 * storage_.size(), static_cast<std::size_t>(capacity_)));
    for (int i = 0; i < size_; ++i) {
      grown[static_cast<std::size_t>(i)] = at(i);
    }
    storage_ = std::move(grown);
    head_ = 0;
  }
  storage_[index(size_)] = run;
  ++size_;
}

void HyperplaneTrajectories::RunRing::popFront() {
  MRNAV_DEMAND(!empty(), "RunRing::popFront on an empty ring");
  head_ = index(1);
  --size_;
}

HyperplaneTrajectories::Track::Track(RobotId teammate, int capacity, Frame start)
    : id(teammate), tail(start), last_input(start - 1), complete_from(start), runs(capacity) {}

HyperplaneTrajectories::HyperplaneTrajectories(RobotId self, DshtConfig config, double start_time)
    : self_(self), config_(core::validated(config)), start_(0), own_stamp_(0), newest_information_(0) {
  if (!std::isfinite(start_time) || std::abs(start_time) > kMaxAbsTime) {
    throw std::invalid_argument(
        "HyperplaneTrajectories: start_time must be finite and within 1e9 s");
  }
  start_ = frameOf(start_time);
  own_stamp_ = start_ - 1;
  newest_information_ = start_;
}

Frame HyperplaneTrajectories::frameOf(double time) const {
  return static_cast<Frame>(std::llround(time * config_.detection_rate));
}

double HyperplaneTrajectories::timeOf(Frame frame) const {
  return static_cast<double>(frame) / config_.detection_rate;
}

bool HyperplaneTrajectories::frameInRange(double time) const {
  return std::isfinite(time) && std::abs(time) <= kMaxAbsTime;
}

HyperplaneTrajectories::Track& HyperplaneTrajectories::track(RobotId teammate) {
  auto it = std::lower_bound(tracks_.begin(), tracks_.end(), teammate,
                             [](const Track& t, RobotId id) { return t.id < id; });
  if (it == tracks_.end() || it->id != teammate) {
    it = tracks_.insert(it, Track(teammate, config_.capacity_per_teammate, start_));
  }
  return *it;
}

const HyperplaneTrajectories::Track* HyperplaneTrajectories::findTrack(RobotId teammate) const {
  const auto it = std::lower_bound(tracks_.begin(), tracks_.end(), teammate,
                                   [](const Track& t, RobotId id) { return t.id < id; });
  return it == tracks_.end() || it->id != teammate ? nullptr : &*it;
}

std::uint64_t HyperplaneTrajectories::raiseTail(Track& t, Frame tail) {
  std::uint64_t discarded = 0;
  t.tail = tail;
  while (!t.runs.empty() && t.runs.front().last < tail) {
    discarded += static_cast<std::uint64_t>(t.runs.front().last - t.runs.front().first + 1);
    t.runs.popFront();
  }
  if (!t.runs.empty() && t.runs.front().first < tail) {
    discarded += static_cast<std::uint64_t>(tail - t.runs.front().first);
    t.runs.front().first = tail;
  }
  return discarded;
}

void HyperplaneTrajectories::applyBound(Track& t, double now) {
  if (config_.max_success_interval <= 0.0) {
    return;
  }
  // Sec. 5.5.3: T_ij = max(T_ij, T~ - U). Rounding down keeps the frame at T~ - U itself.
  const auto bound = static_cast<Frame>(
      std::floor((now - config_.max_success_interval) * config_.detection_rate));
  if (bound > t.tail) {
    stats_.planes_pruned_by_bound += raiseTail(t, bound);
  }
}

SampleOutcome HyperplaneTrajectories::addSample(double time, RobotId teammate,
                                                const geometry::AlignedBox& self_shape,
                                                const geometry::AlignedBox& teammate_shape) {
  if (teammate == self_ || !frameInRange(time)) {
    ++stats_.samples_rejected;
    return SampleOutcome::kRejectedInput;
  }
  const MutualSeparation separation =
      mutualSeparation(config_.separator, self_, self_shape, teammate, teammate_shape);
  const SampleOutcome outcome =
      admit(time, teammate, separation.ok() ? &separation.plane : nullptr);
  if (separation.status == collision::SeparationStatus::kOverlapping &&
      (outcome == SampleOutcome::kRecorded || outcome == SampleOutcome::kMerged ||
       outcome == SampleOutcome::kResetAfterGap || outcome == SampleOutcome::kResetAtCapacity)) {
    ++stats_.samples_overlapping;
  }
  return outcome;
}

SampleOutcome HyperplaneTrajectories::addPlane(double time, RobotId teammate,
                                               const geometry::Hyperplane& plane) {
  return admit(time, teammate, &plane);
}

SampleOutcome HyperplaneTrajectories::admit(double time, RobotId teammate,
                                            const geometry::Hyperplane* plane) {
  if (teammate == self_ || !frameInRange(time)) {
    ++stats_.samples_rejected;
    return SampleOutcome::kRejectedInput;
  }
  Track& t = track(teammate);
  applyBound(t, time);
  const Frame frame = frameOf(time);
  if (frame < t.tail) {
    t.last_input = std::max(t.last_input, frame);
    t.sampled = true;
    ++stats_.samples_before_tail;
    return SampleOutcome::kBeforeTail;
  }
  if (frame <= t.last_input) {
    ++stats_.samples_rejected;
    return SampleOutcome::kRejectedOrder;
  }
  t.sampled = true;
  return record(t, frame, plane);
}

SampleOutcome HyperplaneTrajectories::record(Track& t, Frame frame,
                                             const geometry::Hyperplane* plane) {
  // Frames in [max(last_input + 1, T_ij), frame) were never stored: a teammate may have planned
  // with one of them, so no window reaching below `frame` is complete any more.
  const Frame first_missing = std::max(t.last_input + 1, t.tail);
  const bool gap = frame > first_missing;
  t.last_input = frame;
  if (plane == nullptr) {
    t.runs.clear();
    t.complete_from = kNoFrame;
    ++stats_.gaps;
    return SampleOutcome::kInvalidGap;
  }
  const Run run{frame, frame, *plane};
  if (gap) {
    t.runs.clear();
    t.runs.pushBack(run);
    t.complete_from = frame;
    ++stats_.gaps;
    ++stats_.samples_recorded;
    return SampleOutcome::kResetAfterGap;
  }
  if (t.complete_from == kNoFrame) {
    t.complete_from = frame;
  }
  if (!t.runs.empty() && t.runs.back().last == frame - 1 && t.runs.back().plane == *plane) {
    t.runs.back().last = frame;
    ++stats_.samples_merged;
    return SampleOutcome::kMerged;
  }
  if (t.runs.full()) {
    // Safety first (docs/dsht.md "Capacity"): every stored frame may be the stamp of the plan the
    // teammate executes, so none can be dropped while the ego may still plan with the rest. The
    // whole trajectory is dropped instead and the ego holds until T_ij reaches `frame`.
    t.runs.clear();
    t.runs.pushBack(run);
    t.complete_from = frame;
    ++stats_.capacity_resets;
    ++stats_.samples_recorded;
    return SampleOutcome::kResetAtCapacity;
  }
  t.runs.pushBack(run);
  ++stats_.samples_recorded;
  return SampleOutcome::kRecorded;
}

int HyperplaneTrajectories::addFrame(double time, const geometry::AlignedBox& self_shape,
                                     const std::vector<SensedRobot>& robots) {
  int troubles = 0;
  for (const SensedRobot& robot : robots) {
    if (robot.id == self_) {
      continue;
    }
    switch (addSample(time, robot.id, self_shape, robot.shape)) {
      case SampleOutcome::kRecorded:
      case SampleOutcome::kMerged:
      case SampleOutcome::kBeforeTail:
        break;
      case SampleOutcome::kResetAfterGap:
      case SampleOutcome::kResetAtCapacity:
      case SampleOutcome::kInvalidGap:
      case SampleOutcome::kRejectedOrder:
      case SampleOutcome::kRejectedInput:
        ++troubles;
        break;
    }
  }
  return troubles;
}

SignalOutcome HyperplaneTrajectories::onSuccessSignal(const SuccessSignal& signal) {
  if (signal.robot == self_ || !frameInRange(signal.stamp)) {
    ++stats_.signals_rejected;
    return SignalOutcome::kRejected;
  }
  Track& t = track(signal.robot);
  const Frame stamp = frameOf(signal.stamp);
  // Sec. 5.5.3 with re-ordering: T_ij = max(T_ij, tau).
  if (stamp <= t.tail) {
    ++stats_.signals_stale;
    return SignalOutcome::kStale;
  }
  stats_.planes_pruned_by_signal += raiseTail(t, stamp);
  ++stats_.signals_applied;
  return SignalOutcome::kApplied;
}

OwnSuccess HyperplaneTrajectories::onOwnPlanSuccess(double stamp, double now) {
  OwnSuccess out;
  if (!frameInRange(stamp) || !frameInRange(now)) {
    ++stats_.own_rejected;
    return out;
  }
  const Frame frame = frameOf(stamp);
  // Remark 3: planning start times strictly increase, so their information frames never
  // decrease (two plans started within one frame share it); a stamp beyond every information
  // frame handed out would let teammates discard planes this plan never saw.
  if (frame < own_stamp_ || !any_information_ || frame > newest_information_) {
    ++stats_.own_rejected;
    return out;
  }
  const Frame previous = std::max(own_stamp_, start_);
  out.bound_violated =
      config_.max_success_interval > 0.0 && now - timeOf(previous) > config_.max_success_interval;
  if (out.bound_violated) {
    ++stats_.own_bound_violations;
  }
  own_stamp_ = frame;
  out.accepted = true;
  out.signal = SuccessSignal{self_, timeOf(frame)};
  ++stats_.own_successes;
  return out;
}

std::optional<SuccessSignal> HyperplaneTrajectories::currentSignal() const {
  if (stats_.own_successes == 0) {
    return std::nullopt;
  }
  return SuccessSignal{self_, timeOf(own_stamp_)};
}

double HyperplaneTrajectories::ownStampAge(double now) const {
  return now - timeOf(std::max(own_stamp_, start_));
}

bool HyperplaneTrajectories::usable(const Track& t, Frame information) {
  return t.complete_from != kNoFrame && t.tail >= t.complete_from && !t.runs.empty() &&
         t.runs.front().first <= information && information <= t.runs.back().last;
}

ActiveSet HyperplaneTrajectories::activeSet(double now) {
  ActiveSet out;
  activeSet(now, out);
  return out;
}

void HyperplaneTrajectories::activeSet(double now, ActiveSet& out) {
  out.constraints.clear();
  out.holding_on.clear();
  const bool now_ok = frameInRange(now);
  Frame information = std::numeric_limits<Frame>::max();
  bool any_track = false;
  for (Track& t : tracks_) {
    if (now_ok) {
      applyBound(t, now);
    }
    if (!t.sampled) {
      continue;
    }
    any_track = true;
    if (!t.runs.empty()) {
      information = std::min(information, t.runs.back().last);
    }
  }
  if (!any_track) {
    information = now_ok ? frameOf(now) : newest_information_;
  }
  for (const Track& t : tracks_) {
    if (t.sampled && !usable(t, information)) {
      out.holding_on.push_back(t.id);
    }
  }
  // A non-finite or absurd clock cannot apply U: refuse to plan rather than trust old tails.
  if (!now_ok || !out.holding_on.empty()) {
    out.status = ActiveSetStatus::kHold;
    out.information_time = information == std::numeric_limits<Frame>::max()
                               ? timeOf(newest_information_)
                               : timeOf(information);
    ++stats_.holds;
    return;
  }
  out.status = ActiveSetStatus::kReady;
  out.information_time = timeOf(information);
  newest_information_ = any_information_ ? std::max(newest_information_, information) : information;
  any_information_ = true;
  for (const Track& t : tracks_) {
    if (!t.sampled) {
      continue;
    }
    for (int i = 0; i < t.runs.size(); ++i) {
      out.constraints.push_back(TeammatePlane{t.id, t.runs.at(i).plane});
    }
  }
}

bool HyperplaneTrajectories::removeTeammate(RobotId teammate) {
  const auto it = std::lower_bound(tracks_.begin(), tracks_.end(), teammate,
                                   [](const Track& t, RobotId id) { return t.id < id; });
  if (it == tracks_.end() || it->id != teammate) {
    return false;
  }
  tracks_.erase(it);
  return true;
}

std::vector<RobotId> HyperplaneTrajectories::teammates() const {
  std::vector<RobotId> ids;
  ids.reserve(tracks_.size());
  for (const Track& t : tracks_) {
    ids.push_back(t.id);
  }
  return ids;
}

std::optional<double> HyperplaneTrajectories::tailTime(RobotId teammate) const {
  const Track* t = findTrack(teammate);
  if (t == nullptr) {
    return std::nullopt;
  }
  return timeOf(t->tail);
}

std::vector<PlaneRun> HyperplaneTrajectories::runs(RobotId teammate) const {
  std::vector<PlaneRun> out;
  const Track* t = findTrack(teammate);
  if (t == nullptr) {
    return out;
  }
  out.reserve(static_cast<std::size_t>(t->runs.size()));
  for (int i = 0; i < t->runs.size(); ++i) {
    const Run& run = t->runs.at(i);
    out.push_back(PlaneRun{timeOf(run.first), timeOf(run.last), run.plane});
  }
  return out;
}

int HyperplaneTrajectories::runCount(RobotId teammate) const {
  const Track* t = findTrack(teammate);
  return t == nullptr ? 0 : t->runs.size();
}

}  // namespace mrnav::planning::dsht
