#include "dds/validation.hpp"

namespace mrnav::dds {

const char* toString(RejectReason r) {
  switch (r) {
    case RejectReason::kNonFinite:
      return "non_finite";
    case RejectReason::kBadSize:
      return "bad_size";
    case RejectReason::kUnknownRobot:
      return "unknown_robot";
    case RejectReason::kKeyMismatch:
      return "key_mismatch";
    case RejectReason::kBadDuration:
      return "bad_duration";
    case RejectReason::kBadTime:
      return "bad_time";
    case RejectReason::kBadFrame:
      return "bad_frame";
    case RejectReason::kOutOfRange:
      return "out_of_range";
    case RejectReason::kInvalidGeometry:
      return "invalid_geometry";
    case RejectReason::kQueueOverflow:
      return "queue_overflow";
    case RejectReason::kForeignRobot:
      return "foreign_robot";
  }
  return "?";
}

void RejectionCounters::add(RejectReason r, const std::string& detail) {
  ++by_reason[static_cast<std::size_t>(r)];
  last_detail = detail;
}

std::uint64_t RejectionCounters::count(RejectReason r) const {
  return by_reason[static_cast<std::size_t>(r)];
}

std::uint64_t RejectionCounters::total() const {
  std::uint64_t sum = 0;
  for (const auto n : by_reason) {
    sum += n;
  }
  return sum;
}

RobotRegistry RobotRegistry::firstN(std::uint32_t count) {
  RobotRegistry r;
  for (std::uint32_t i = 0; i < count; ++i) {
    r.add(RobotId{i});
  }
  return r;
}

bool RobotRegistry::contains(RobotId id) const {
  if (id.value == 0xFFFFFFFFu) {
    return false;
  }
  return ids_.empty() || ids_.count(id.value) != 0;
}

}  // namespace mrnav::dds
