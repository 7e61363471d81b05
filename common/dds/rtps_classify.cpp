#include "dds/rtps_classify.hpp"

namespace mrnav::dds {
namespace {

constexpr std::size_t kRtpsHeaderSize = 20;
constexpr std::size_t kSubmessageHeaderSize = 4;

// RTPS 2.x submessage ids (OMG DDSI-RTPS 2.5, Table 8.13).
constexpr std::uint8_t kAckNack = 0x06;
constexpr std::uint8_t kHeartbeat = 0x07;
constexpr std::uint8_t kGap = 0x08;
constexpr std::uint8_t kNackFrag = 0x12;
constexpr std::uint8_t kHeartbeatFrag = 0x13;
constexpr std::uint8_t kData = 0x15;
constexpr std::uint8_t kDataFrag = 0x16;
constexpr std::uint8_t kFirstSecurityId = 0x30;
constexpr std::uint8_t kLastSecurityId = 0x34;

/// Offset of writerId inside the submessage body, or 0 when the submessage names no writer.
std::size_t writerIdOffset(std::uint8_t id) {
  switch (id) {
    case kData:
    case kDataFrag:
      return 8;  // extraFlags(2) octetsToInlineQos(2) readerId(4)
    case kAckNack:
    case kHeartbeat:
    case kGap:
    case kNackFrag:
    case kHeartbeatFrag:
      return 4;  // readerId(4)
    default:
      return 0;
  }
}

}  // namespace

const char* toString(TrafficKind k) {
  switch (k) {
    case TrafficKind::kDiscovery:
      return "discovery";
    case TrafficKind::kUser:
      return "user";
    case TrafficKind::kOpaque:
      return "opaque";
  }
  return "?";
}

TrafficKind classifyDatagram(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size < kRtpsHeaderSize || data[0] != 'R' || data[1] != 'T' ||
      data[2] != 'P' || data[3] != 'S') {
    return TrafficKind::kOpaque;
  }
  std::size_t pos = kRtpsHeaderSize;
  while (pos + kSubmessageHeaderSize <= size) {
    const std::uint8_t id = data[pos];
    const bool little_endian = (data[pos + 1] & 0x01) != 0;
    const std::size_t length = little_endian
                                   ? static_cast<std::size_t>(data[pos + 2] | (data[pos + 3] << 8))
                                   : static_cast<std::size_t>((data[pos + 2] << 8) | data[pos + 3]);
    const std::size_t body = pos + kSubmessageHeaderSize;
    if (id >= kFirstSecurityId && id <= kLastSecurityId) {
      return TrafficKind::kOpaque;
    }
    const std::size_t offset = writerIdOffset(id);
    if (offset != 0) {
      if (body + offset + 4 > size) {
        return TrafficKind::kOpaque;
      }
      // EntityId = 3 key octets + 1 kind octet; kinds 0xC0..0xFF are builtin (DDSI-RTPS 9.3.1.2).
      const std::uint8_t entity_kind = data[body + offset + 3];
      return (entity_kind & 0xC0) == 0xC0 ? TrafficKind::kDiscovery : TrafficKind::kUser;
    }
    if (length == 0) {
      break;  // "extends to the end of the message" and names no writer
    }
    pos = body + length;
  }
  return TrafficKind::kDiscovery;
}

}  // namespace mrnav::dds
