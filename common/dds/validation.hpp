#pragma once
/// Validation of inbound samples: every reason a sample is rejected, per-reader counters, and
/// the context (known robots, plausibility limits) validation runs against. Conventions,
/// "Errors": a malformed inbound message is rejected and counted, never a crash.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "core/types.hpp"

namespace mrnav::dds {

/// Why a sample was rejected.
enum class RejectReason {
  kNonFinite,        ///< a NaN or infinite number
  kBadSize,          ///< inconsistent or excessive sizes (control points vs degree, counts)
  kUnknownRobot,     ///< robot id not in the registry
  kKeyMismatch,      ///< top-level key robot_id differs from header.robot_id
  kBadDuration,      ///< piece duration <= 0 or absurdly long
  kBadTime,          ///< negative time or nanosec >= 1e9
  kBadFrame,         ///< frame_id not the one the message family requires
  kOutOfRange,       ///< a value outside its physical range (probability, speed, coordinate)
  kInvalidGeometry,  ///< box with min > max, zero normal, non-unit quaternion, ...
  kQueueOverflow,    ///< the reader's queue was full (owner thread too slow)
  /// Secure stack: a writer in robot k's partition sent a sample about another robot (its
  /// permissions cover robot k only, docs/security.md).
  kForeignRobot,
};
inline constexpr std::size_t kRejectReasonCount = 11;
[[nodiscard]] const char* toString(RejectReason r);

/// Rejection counts of one reader, by reason, with the detail of the last rejection.
struct RejectionCounters {
  std::array<std::uint64_t, kRejectReasonCount> by_reason{};
  std::string last_detail;
  void add(RejectReason r, const std::string& detail);
  [[nodiscard]] std::uint64_t count(RejectReason r) const;
  [[nodiscard]] std::uint64_t total() const;
};

/// The robots a deployment knows. An empty registry accepts every id except kNoRobot (useful
/// for tools); otherwise only the listed ids are robots.
class RobotRegistry {
 public:
  RobotRegistry() = default;
  /// Ids 0 .. count-1.
  static RobotRegistry firstN(std::uint32_t count);
  void add(RobotId id) { ids_.insert(id.value); }
  [[nodiscard]] bool acceptsAny() const { return ids_.empty(); }
  [[nodiscard]] bool contains(RobotId id) const;

 private:
  std::set<std::uint32_t> ids_;
};

/// Plausibility limits: values beyond these are treated as corrupt, not as physics.
struct ValidationLimits {
  double max_abs_coordinate_m{1.0e5};       ///< positions, corners, control points [m]
  double max_speed_mps{1.0e3};              ///< velocities [m/s]
  double max_acceleration_mps2{1.0e4};      ///< [m/s^2]
  double max_angular_speed_radps{1.0e3};    ///< [rad/s]
  double max_motor_speed_radps{1.0e4};      ///< [rad/s]
  double max_piece_duration_s{3600.0};      ///< one Bezier piece [s]
  double max_time_s{1.0e10};                ///< any stamp [s] (about year 2286 in wall time)
  int max_degree{31};                       ///< Bezier degree
  std::size_t max_pieces{10000};            ///< pieces per trajectory
  std::size_t max_elements{2000000};        ///< obstacles, predictions, hyperplanes per sample
  std::size_t max_models_per_obstacle{64};  ///< behaviour models per obstacle
  double probability_tolerance{1.0e-6};     ///< slack on sum of probabilities <= 1
  double unit_norm_tolerance{1.0e-3};       ///< | |q| - 1 | and | |n| - 1 |
};

/// What inbound validation checks against.
struct ValidationContext {
  RobotRegistry robots;
  ValidationLimits limits;
};

/// Result of decoding one inbound message: a value, or the reason it was rejected.
template <class T>
struct Decoded {
  std::optional<T> value;
  RejectReason reason{RejectReason::kNonFinite};
  std::string detail;
  [[nodiscard]] bool ok() const { return value.has_value(); }
  static Decoded accept(T v) {
    Decoded d;
    d.value = std::move(v);
    return d;
  }
  static Decoded reject(RejectReason r, const std::string& why) {
    Decoded d;
    d.reason = r;
    d.detail = why;
    return d;
  }
};

}  // namespace mrnav::dds
