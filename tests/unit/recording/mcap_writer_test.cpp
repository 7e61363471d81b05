#include "recording/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "test_output.hpp"

namespace mrnav::recording {
namespace {

const std::string kMagic("\x89MCAP0\r\n", 8);

std::uint64_t le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) {
    v = (v << 8U) | static_cast<std::uint8_t>(b.at(at + static_cast<std::size_t>(i)));
  }
  return v;
}

struct Record {
  std::uint8_t opcode;
  std::size_t offset;  // of the opcode
  std::string content;
};

/// Splits a file into its records (between the two magics); fails the test on bad framing.
std::vector<Record> records(const std::string& file) {
  std::vector<Record> out;
  EXPECT_EQ(file.substr(0, 8), kMagic);
  EXPECT_EQ(file.substr(file.size() - 8), kMagic);
  std::size_t at = 8;
  while (at < file.size() - 8) {
    const auto opcode = static_cast<std::uint8_t>(file.at(at));
    const std::uint64_t length = le(file, at + 1, 8);
    EXPECT_LE(at + 9 + length, file.size() - 8) << "record runs past the end";
    out.push_back(Record{opcode, at, file.substr(at + 9, length)});
    at += 9 + length;
  }
  EXPECT_EQ(at, file.size() - 8);
  return out;
}

std::vector<int> opcodes(const std::vector<Record>& rs) {
  std::vector<int> out;
  for (const Record& r : rs) {
    out.push_back(r.opcode);
  }
  return out;
}

TEST(McapWriter, Crc32IsTheZlibCrc) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc32(""), 0U);
  EXPECT_EQ(crc32("6789", crc32("12345")), 0xCBF43926U) << "continuation";
}

TEST(McapWriter, TimesAreNanoseconds) {
  EXPECT_EQ(toMcapTime(0.0), 0U);
  EXPECT_EQ(toMcapTime(1.5), 1500000000U);
  EXPECT_EQ(toMcapTime(0.1), 100000000U);
  EXPECT_THROW((void)toMcapTime(-1.0), std::invalid_argument);
  EXPECT_THROW((void)toMcapTime(std::nan("")), std::invalid_argument);
}

TEST(McapWriter, FileLayoutFollowsTheSpec) {
  std::ostringstream out;
  {
    McapWriter w(out, McapWriterOptions{"", "test", 1U << 20U});
    const auto s = w.addSchema("S", "jsonschema", "{}");
    const auto c = w.addChannel(s, "/t", "json", {{"k", "v"}});
    w.write(c, 5, 5, "{\"a\":1}");
    w.write(c, 3, 3, "{\"a\":2}");
    w.close();
    EXPECT_EQ(w.statistics().messages, 2U);
    EXPECT_EQ(w.statistics().message_start_time, 3U);
    EXPECT_EQ(w.statistics().message_end_time, 5U);
    EXPECT_EQ(w.statistics().chunks, 1U);
    EXPECT_EQ(w.bytesWritten(), out.str().size());
  }
  const std::string file = out.str();
  const auto rs = records(file);
  // Header, Schema, Channel, Chunk, Message Index, Data End | Schema, Channel, Statistics,
  // Chunk Index | 4 Summary Offsets | Footer.
  EXPECT_EQ(opcodes(rs), (std::vector<int>{0x01, 0x03, 0x04, 0x06, 0x07, 0x0F, 0x03, 0x04, 0x0B,
                                           0x08, 0x0E, 0x0E, 0x0E, 0x0E, 0x02}));
  // Header: profile "", library "test".
  EXPECT_EQ(rs[0].content, std::string("\0\0\0\0\4\0\0\0test", 12));
  // Data End: CRC of everything before it.
  EXPECT_EQ(le(rs[5].content, 0, 4), crc32(std::string_view(file).substr(0, rs[5].offset)));
  // Chunk: start 3, end 5, CRC of its records.
  const Record& chunk = rs[3];
  EXPECT_EQ(le(chunk.content, 0, 8), 3U);
  EXPECT_EQ(le(chunk.content, 8, 8), 5U);
  const std::uint64_t size = le(chunk.content, 16, 8);
  // start, end, size (u64), crc (u32), "" compression (u32 length), records length (u64)
  const std::string inner = chunk.content.substr(8 + 8 + 8 + 4 + 4 + 8);
  EXPECT_EQ(inner.size(), size);
  EXPECT_EQ(le(chunk.content, 24, 4), crc32(inner));
  // Footer: summary start is the first summary record, summary offsets follow, CRC matches.
  const Record& footer = rs.back();
  EXPECT_EQ(le(footer.content, 0, 8), rs[6].offset);
  EXPECT_EQ(le(footer.content, 8, 8), rs[10].offset);
  const std::size_t crc_end = footer.offset + 1 + 8 + 16;
  EXPECT_EQ(le(footer.content, 16, 4),
            crc32(std::string_view(file).substr(rs[6].offset, crc_end - rs[6].offset)));
  // Statistics: 2 messages, 1 schema, 1 channel, 0 attachments, 0 metadata, 1 chunk, 3..5.
  const std::string& st = rs[8].content;
  EXPECT_EQ(le(st, 0, 8), 2U);
  EXPECT_EQ(le(st, 8, 2), 1U);
  EXPECT_EQ(le(st, 10, 4), 1U);
  EXPECT_EQ(le(st, 22, 4), 1U);
  EXPECT_EQ(le(st, 26, 8), 3U);
  EXPECT_EQ(le(st, 34, 8), 5U);
}

TEST(McapWriter, SmallChunksSplitTheMessages) {
  const std::string path = test::outputPath("chunked.mcap");
  std::ofstream file(path, std::ios::binary);
  McapWriter w(file, McapWriterOptions{"", "test", 64});
  const auto json = w.addSchema("mrnav.Test", "jsonschema", R"({"type":"object"})");
  const auto a = w.addChannel(json, "/a", "json");
  const auto b = w.addChannel(json, "/b", "json", {{"robot", "3"}});
  const auto raw = w.addChannel(0, "/raw", "application/octet-stream");
  (void)w.addChannel(json, "/empty", "json");
  for (int i = 0; i < 10; ++i) {
    w.write(a, toMcapTime(0.5 + 0.25 * i), toMcapTime(0.5 + 0.25 * i), R"({"i":)" + std::to_string(i) + "}");
  }
  for (int i = 0; i < 3; ++i) {
    w.write(b, toMcapTime(3.0 - i), toMcapTime(3.0 - i), R"({"j":)" + std::to_string(i) + "}");
  }
  w.write(raw, toMcapTime(1.0), toMcapTime(1.0), std::string("\0\1\2", 3));
  w.close();
  EXPECT_GT(w.statistics().chunks, 3U);
  EXPECT_EQ(w.statistics().messages, 14U);
  EXPECT_EQ(w.statistics().channel_messages.at(a), 10U);
  file.close();
  test::writeExpectation(path, "--topic /a=10 --topic /b=3 --topic /raw=1 --topic /empty=0 --start 0.5 --end 3 --json");
}

TEST(McapWriter, EmptyFileIsValid) {
  const std::string path = test::outputPath("empty.mcap");
  std::ofstream file(path, std::ios::binary);
  McapWriter w(file);
  (void)w.addChannel(0, "/nothing", "json");
  w.close();
  w.close();  // idempotent
  file.close();
  test::writeExpectation(path, "--topic /nothing=0");
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto rs = records(bytes);
  EXPECT_EQ(opcodes(rs).front(), 0x01);
  EXPECT_EQ(opcodes(rs).back(), 0x02);
}

TEST(McapWriter, BadUseIsRejected) {
  std::ostringstream out;
  EXPECT_THROW(McapWriter(out, McapWriterOptions{"", "x", 0}), std::invalid_argument);
  McapWriter w(out);
  EXPECT_THROW((void)w.addChannel(7, "/t", "json"), std::invalid_argument) << "unknown schema";
  EXPECT_THROW((void)w.addSchema("", "jsonschema", "{}"), std::invalid_argument);
  EXPECT_THROW(w.write(0, 0, 0, "x"), std::invalid_argument) << "unknown channel";
  const auto c = w.addChannel(0, "/t", "json");
  w.close();
  EXPECT_THROW(w.write(c, 0, 0, "x"), std::invalid_argument) << "closed";
}

TEST(McapWriter, StreamFailureIsReported) {
  std::ofstream bad;  // not open: every write fails
  EXPECT_THROW(McapWriter w(bad), std::runtime_error);
}

}  // namespace
}  // namespace mrnav::recording
