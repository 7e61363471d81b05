#include "dds/rtps_classify.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mrnav::dds {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes rtpsHeader() {
  Bytes b = {'R', 'T', 'P', 'S', 2, 3, 0x01, 0x0f};
  b.resize(20, 0x11);  // GUID prefix
  return b;
}

/// Appends a submessage with `body`, little- or big-endian length.
void submessage(Bytes& b, std::uint8_t id, const Bytes& body, bool little_endian = true) {
  b.push_back(id);
  b.push_back(little_endian ? 0x01 : 0x00);
  const auto n = static_cast<std::uint16_t>(body.size());
  if (little_endian) {
    b.push_back(static_cast<std::uint8_t>(n & 0xff));
    b.push_back(static_cast<std::uint8_t>(n >> 8));
  } else {
    b.push_back(static_cast<std::uint8_t>(n >> 8));
    b.push_back(static_cast<std::uint8_t>(n & 0xff));
  }
  b.insert(b.end(), body.begin(), body.end());
}

/// DATA body: extraFlags, octetsToInlineQos, readerId, writerId, writerSN, then payload.
Bytes dataBody(std::uint8_t writer_kind) {
  Bytes body = {0, 0, 16, 0, 0, 0, 0, 0, 0, 0, 1, writer_kind};
  body.resize(body.size() + 8 + 8, 0);
  return body;
}

TrafficKind classify(const Bytes& b) { return classifyDatagram(b.data(), b.size()); }

TEST(ClassifyDatagram, BuiltinWriterIsDiscovery) {
  Bytes b = rtpsHeader();
  submessage(b, 0x15, dataBody(0xc2));  // SPDP writer 0x000100c2
  EXPECT_EQ(classify(b), TrafficKind::kDiscovery);
}

TEST(ClassifyDatagram, UserWriterIsUser) {
  Bytes b = rtpsHeader();
  submessage(b, 0x15, dataBody(0x02));
  EXPECT_EQ(classify(b), TrafficKind::kUser);
  Bytes no_key = rtpsHeader();
  submessage(no_key, 0x16, dataBody(0x03));  // DATA_FRAG
  EXPECT_EQ(classify(no_key), TrafficKind::kUser);
}

TEST(ClassifyDatagram, SkipsInfoSubmessagesInBothEndiannesses) {
  for (const bool little : {true, false}) {
    Bytes b = rtpsHeader();
    submessage(b, 0x0e, Bytes(12, 0), little);  // INFO_DST
    submessage(b, 0x09, Bytes(8, 0), little);   // INFO_TS
    submessage(b, 0x15, dataBody(0x02), little);
    EXPECT_EQ(classify(b), TrafficKind::kUser) << "little endian " << little;
  }
}

TEST(ClassifyDatagram, HeartbeatAndAckNackUseTheWriterId) {
  Bytes hb = rtpsHeader();
  submessage(hb, 0x07, Bytes{0, 0, 0, 0, 0, 0, 3, 0xc2, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_EQ(classify(hb), TrafficKind::kDiscovery);
  Bytes an = rtpsHeader();
  submessage(an, 0x06, Bytes{0, 0, 1, 0x07, 0, 0, 1, 0x02, 0, 0, 0, 0});
  EXPECT_EQ(classify(an), TrafficKind::kUser);
}

TEST(ClassifyDatagram, MalformedOrProtectedIsOpaque) {
  EXPECT_EQ(classifyDatagram(nullptr, 0), TrafficKind::kOpaque);
  const Bytes garbage(64, 0x42);
  EXPECT_EQ(classify(garbage), TrafficKind::kOpaque);
  Bytes truncated = rtpsHeader();
  submessage(truncated, 0x15, Bytes{0, 0, 16, 0, 0, 0});
  EXPECT_EQ(classify(truncated), TrafficKind::kOpaque);
  Bytes secure = rtpsHeader();
  submessage(secure, 0x33, Bytes(20, 0));  // SRTPS_PREFIX
  EXPECT_EQ(classify(secure), TrafficKind::kOpaque);
}

TEST(ClassifyDatagram, NoEntitySubmessageIsDiscovery) {
  Bytes b = rtpsHeader();
  submessage(b, 0x01, Bytes(4, 0));  // PAD
  EXPECT_EQ(classify(b), TrafficKind::kDiscovery);
}

}  // namespace
}  // namespace mrnav::dds
