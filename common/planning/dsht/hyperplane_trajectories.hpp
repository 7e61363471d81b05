#pragma once
/// Mutually computable separating hyperplane trajectories with overconstraining and
/// constraint-discarding (Sec. 5.5.2-5.5.3; discretised as in Sec. 5.6.2): the per-robot
/// bookkeeping that makes a hyperplane-based planner safe under asynchronous planning and a
/// best-effort network. Reference: docs/dsht.md.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "planning/dsht/dsht_config.hpp"
#include "planning/dsht/mutual_separation.hpp"
#include "planning/planner.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace mrnav::planning::dsht {

/// Index of a frame of the shared detection clock: time = frame / detection_rate.
using Frame = std::int64_t;

/// One constraint of the active set: the ego robot must keep its (buffered) shape in the
/// negative half-space of `plane` (normal.x + offset <= 0) against `teammate`. Same fields as
/// planning::TeammateConstraint.
struct TeammatePlane {
  RobotId teammate{};
  geometry::Hyperplane plane;
};

/// The planning success signal (j, tau) of Sec. 5.5.3: robot `robot` planned successfully using
/// the information at time `stamp` [s] (a frame time of the shared clock).
struct SuccessSignal {
  RobotId robot{};
  double stamp{0.0};
};

/// A stored run: the same plane H_ij(t) at every frame of [first_time, last_time] [s].
struct PlaneRun {
  double first_time{0.0};
  double last_time{0.0};
  geometry::Hyperplane plane;
};

/// What addSample()/addPlane() did with a sample.
enum class SampleOutcome {
  kRecorded,          ///< stored as a new run
  kMerged,            ///< bit-identical to the newest run's plane: that run was extended
  kBeforeTail,        ///< frame older than T_ij: not needed, discarded
  kResetAfterGap,     ///< frames after T_ij were missing: track reset, stored, robot holds
  kResetAtCapacity,   ///< track full: track reset, stored, robot holds (docs/dsht.md "Capacity")
  kInvalidGap,        ///< Omega failed (or non-finite plane): frame missing, track reset, hold
  kRejectedOrder,     ///< frame not after the teammate's previous sample: ignored
  kRejectedInput,     ///< teammate id is the ego id, or time not finite / out of range: ignored
};
[[nodiscard]] const char* toString(SampleOutcome outcome);

/// What onSuccessSignal() did with a signal.
enum class SignalOutcome {
  kApplied,   ///< T_ij advanced to the stamp; older hyperplanes discarded
  kStale,     ///< stamp <= T_ij (re-ordered or duplicate): T_ij = max(T_ij, tau) keeps T_ij
  kRejected,  ///< signal from the ego robot itself, or non-finite / out-of-range stamp
};
[[nodiscard]] const char* toString(SignalOutcome outcome);

/// Whether the ego robot may start a plan with the active set.
enum class ActiveSetStatus {
  kReady,  ///< plan with `constraints`; on success broadcast `information_time`
  kHold,   ///< do not plan: keep executing the current plan (docs/dsht.md "Holding")
};
[[nodiscard]] const char* toString(ActiveSetStatus status);

/// What a planner must satisfy now (Sec. 5.6.2: H_ij(t) for all j != i, t in [T_ij, T~]).
struct ActiveSet {
  ActiveSetStatus status{ActiveSetStatus::kHold};
  /// The stamp tau of the success signal for a plan made with this set [s]: the newest frame
  /// present in every teammate's trajectory (Lemma 4 needs H_ij(tau) in the plan for every j).
  double information_time{0.0};
  /// kReady: every stored hyperplane of every teammate, ordered by teammate id then time.
  /// kHold: empty.
  std::vector<TeammatePlane> constraints;
  /// kHold: the teammates whose trajectory cannot provide a gap-free window [T_ij, tau].
  std::vector<RobotId> holding_on;
  [[nodiscard]] bool ready() const { return status == ActiveSetStatus::kReady; }
};

/// Result of onOwnPlanSuccess().
struct OwnSuccess {
  /// False when the stamp is older than the previous one (Remark 3) or was never handed out as
  /// an information_time; nothing is to be broadcast then. A stamp equal to the previous one is
  /// accepted (two plans started within one frame); its signal is stale at the receivers.
  bool accepted{false};
  SuccessSignal signal;  ///< to broadcast to every teammate when accepted
  /// The plan completed more than U after the previous successful plan's stamp: the ego broke
  /// the bound its teammates rely on (docs/dsht.md "Upper bound U").
  bool bound_violated{false};
};

/// Counters over the lifetime of one instance (for logs and reports).
struct DshtStats {
  std::uint64_t samples_recorded{0};          ///< kRecorded + resets that stored the sample
  std::uint64_t samples_merged{0};            ///< kMerged
  std::uint64_t samples_before_tail{0};       ///< kBeforeTail
  std::uint64_t samples_overlapping{0};       ///< stored planes whose shapes overlapped
  std::uint64_t gaps{0};                      ///< kResetAfterGap + kInvalidGap
  std::uint64_t capacity_resets{0};           ///< kResetAtCapacity
  std::uint64_t samples_rejected{0};          ///< kRejectedOrder + kRejectedInput
  std::uint64_t signals_applied{0};           ///< kApplied
  std::uint64_t signals_stale{0};             ///< kStale (max() rule)
  std::uint64_t signals_rejected{0};          ///< kRejected
  std::uint64_t planes_pruned_by_signal{0};   ///< frames discarded by success signals
  std::uint64_t planes_pruned_by_bound{0};    ///< frames discarded by T~ - U
  std::uint64_t own_successes{0};             ///< accepted onOwnPlanSuccess() calls
  std::uint64_t own_rejected{0};              ///< rejected onOwnPlanSuccess() calls
  std::uint64_t own_bound_violations{0};      ///< OwnSuccess::bound_violated
  std::uint64_t holds{0};                     ///< activeSet() calls that returned kHold
};

/// The hyperplane trajectories H_ij of ego robot i against every teammate j with their tail time
/// points T_ij (Sec. 5.5.3), sampled on the shared frame clock (Sec. 5.6.2). Inputs: samples
/// (time, teammate, shapes) at the detection rate, success signals (j, tau) from teammates, and
/// the ego's own plan successes; output: the active set. Frames are stored as runs of identical
/// planes in a ring per teammate that never holds more than capacity_per_teammate runs (48 bytes
/// each). Pure bookkeeping: no I/O, no clock, no threads; one
/// instance per robot, used by the lab's asynchronous simulation and the planner service alike.
/// Not thread-safe. Throws core::ConfigError for an invalid config and std::invalid_argument for
/// a non-finite start time.
class HyperplaneTrajectories {
 public:
  /// `start_time` [s] is when navigation starts (T_ij = start for every j initially, Sec. 5.5.3):
  /// every robot is stationary there and records its teammates from that frame on.
  HyperplaneTrajectories(RobotId self, DshtConfig config, double start_time = 0.0);

  /// Records H_ij(time) = Omega(R_i, R_j) from the sensed world-frame shapes (Sec. 5.6.2:
  /// "whenever robot i detects ... robot j"); first applies T_ij = max(T_ij, time - U).
  SampleOutcome addSample(double time, RobotId teammate, const geometry::AlignedBox& self_shape,
                          const geometry::AlignedBox& teammate_shape);
  /// addSample() for a plane already computed with mutualSeparation() (ego on the negative side).
  SampleOutcome addPlane(double time, RobotId teammate, const geometry::Hyperplane& plane);
  /// addSample() for every sensed robot of one detection frame (entries with the ego id are
  /// skipped); returns how many samples were rejected or reset their trajectory.
  int addFrame(double time, const geometry::AlignedBox& self_shape,
               const std::vector<SensedRobot>& robots);

  /// Planning success signal (j, tau) received (Sec. 5.5.3): T_ij = max(T_ij, tau) and the
  /// hyperplanes generated before T_ij are discarded.
  SignalOutcome onSuccessSignal(const SuccessSignal& signal);

  /// The ego planned successfully with an active set whose information_time was `stamp` and the
  /// plan took effect at `now` [s]; returns the signal to broadcast.
  [[nodiscard]] OwnSuccess onOwnPlanSuccess(double stamp, double now);

  /// The signal (self, a_i) of the plan the ego executes: its newest accepted stamp; nullopt
  /// before the first accepted success. Broadcast again in every planning period that sends no
  /// new signal (docs/dsht.md "Repeated signals"): Sec. 5.5.3's liveness needs the newest stamp
  /// to arrive eventually, which a best-effort medium does not give a signal sent once. Safe to
  /// repeat any number of times: a_i is the stamp of a plan that has taken effect, and a
  /// receiver that has it already counts the repeat as stale (max() rule).
  [[nodiscard]] std::optional<SuccessSignal> currentSignal() const;

  /// The constraints a plan started at `now` [s] must satisfy; first applies
  /// T_ij = max(T_ij, now - U) when U is set.
  [[nodiscard]] ActiveSet activeSet(double now);
  /// activeSet() into `out`, reusing its storage (no allocation once warmed up).
  void activeSet(double now, ActiveSet& out);

  /// Forgets a teammate that left the team for good (landed, out of the mission). Unsafe if the
  /// teammate still navigates: its constraints disappear. False when it was unknown.
  bool removeTeammate(RobotId teammate);

  [[nodiscard]] RobotId self() const { return self_; }
  [[nodiscard]] const DshtConfig& config() const { return config_; }
  [[nodiscard]] const DshtStats& stats() const { return stats_; }
  /// Teammates with a trajectory (sampled or signalled), by increasing id.
  [[nodiscard]] std::vector<RobotId> teammates() const;
  /// T_ij [s]; nullopt for an unknown teammate.
  [[nodiscard]] std::optional<double> tailTime(RobotId teammate) const;
  /// The stored runs of H_ij, oldest first (empty for an unknown teammate).
  [[nodiscard]] std::vector<PlaneRun> runs(RobotId teammate) const;
  /// Number of stored runs of H_ij.
  [[nodiscard]] int runCount(RobotId teammate) const;
  /// Time since the ego's newest accepted success stamp (the start time before the first) [s].
  [[nodiscard]] double ownStampAge(double now) const;

  /// Frame of the shared clock nearest to `time` [s] (no range check).
  [[nodiscard]] Frame frameOf(double time) const;
  /// Time of `frame` [s].
  [[nodiscard]] double timeOf(Frame frame) const;

 private:
  struct Run {
    Frame first{0};
    Frame last{0};
    geometry::Hyperplane plane;
  };
  // Ring of at most `capacity` runs, oldest at head_; storage grows by doubling up to the
  // capacity, so short trajectories use little memory and a full one exactly `capacity` runs.
  class RunRing {
   public:
    explicit RunRing(int capacity);
    [[nodiscard]] int size() const { return size_; }
    [[nodiscard]] bool empty() const { return size_ == 0; }
    [[nodiscard]] bool full() const { return size_ == capacity_; }
    [[nodiscard]] Run& at(int i) { return storage_[index(i)]; }
    [[nodiscard]] const Run& at(int i) const { return storage_[index(i)]; }
    [[nodiscard]] Run& front() { return at(0); }
    [[nodiscard]] Run& back() { return at(size_ - 1); }
    [[nodiscard]] const Run& front() const { return at(0); }
    [[nodiscard]] const Run& back() const { return at(size_ - 1); }
    void pushBack(const Run& run);
    void popFront();
    void clear() { head_ = 0; size_ = 0; }

   private:
    [[nodiscard]] std::size_t index(int i) const {
      const std::size_t k = head_ + static_cast<std::size_t>(i);
      return k < storage_.size() ? k : k - storage_.size();
    }
    std::vector<Run> storage_;
    int capacity_{0};
    std::size_t head_{0};
    int size_{0};
  };
  struct Track {
    Track(RobotId teammate, int capacity, Frame start);
    RobotId id{};
    Frame tail{0};            // T_ij
    Frame last_input{0};      // newest frame passed to addPlane (recorded or not)
    Frame complete_from{0};   // every frame in [complete_from, newest stored] is stored
    bool sampled{false};      // received at least one sample: takes part in activeSet()
    RunRing runs;
  };

  Track& track(RobotId teammate);
  [[nodiscard]] const Track* findTrack(RobotId teammate) const;
  // Checks and stores one sample; `plane` null when Omega failed (the frame is missing).
  SampleOutcome admit(double time, RobotId teammate, const geometry::Hyperplane* plane);
  SampleOutcome record(Track& t, Frame frame, const geometry::Hyperplane* plane);
  // Raises T_ij to `tail` and discards the frames before it; returns the frames discarded.
  static std::uint64_t raiseTail(Track& t, Frame tail);
  void applyBound(Track& t, double now);
  [[nodiscard]] static bool usable(const Track& t, Frame information);
  [[nodiscard]] bool frameInRange(double time) const;

  RobotId self_;
  DshtConfig config_;
  Frame start_;
  Frame own_stamp_;               // newest accepted own success stamp (start_ - 1 before any)
  Frame newest_information_;      // largest information frame handed out by activeSet()
  bool any_information_{false};   // activeSet() has returned kReady at least once
  std::vector<Track> tracks_;     // sorted by teammate id
  DshtStats stats_;
};

}  // namespace mrnav::planning::dsht
