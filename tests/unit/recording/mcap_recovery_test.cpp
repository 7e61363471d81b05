#include "recording/mcap_recovery.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_output.hpp"

namespace mrnav::recording {
namespace {

constexpr int kMessages = 200;

std::string payload(int i) { return R"({"i":)" + std::to_string(i) + "}"; }

/// A writer's stream after `messages` messages on two channels of one schema and one without,
/// 300-byte chunks; closed when `close`.
std::string written(int messages, bool close) {
  std::ostringstream out;
  McapWriter w(out, McapWriterOptions{"", "test", 300});
  const auto s = w.addSchema("mrnav.Test", "jsonschema", R"({"type":"object"})");
  const std::uint16_t channels[] = {w.addChannel(s, "/a", "json"), w.addChannel(s, "/b", "json", {{"robot", "1"}}),
                                    w.addChannel(0, "/raw", "json")};
  for (int i = 0; i < messages; ++i) {
    const McapTime t = toMcapTime(0.01 * i);
    w.write(channels[i % 3], t, t, payload(i));
  }
  if (close) {
    w.close();
  }
  return out.str();
}

std::uint64_t le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) {
    v = (v << 8U) | static_cast<std::uint8_t>(b.at(at + static_cast<std::size_t>(i)));
  }
  return v;
}

/// End offsets of the file's Chunk records and the messages each holds, walked independently of
/// scanMcap: the messages a file cut at byte c still holds completely are those of the chunks
/// ending at or before c.
std::vector<std::pair<std::uint64_t, int>> chunkEnds(const std::string& file) {
  std::vector<std::pair<std::uint64_t, int>> out;
  std::size_t at = 8;
  int total = 0;
  while (at + 9 <= file.size()) {
    const auto opcode = static_cast<std::uint8_t>(file[at]);
    const std::uint64_t length = le(file, at + 1, 8);
    if (opcode == 0x0F) {
      break;
    }
    if (opcode == 0x06) {
      const std::size_t records = at + 9 + 8 + 8 + 8 + 4 + 4 + 8;
      for (std::size_t r = records; r < at + 9 + length; r += 9 + le(file, r + 1, 8)) {
        total += file[r] == 0x05 ? 1 : 0;
      }
      out.emplace_back(at + 9 + length, total);
    }
    at += 9 + length;
  }
  return out;
}

int completeMessages(const std::string& file, std::uint64_t cut) {
  int n = 0;
  for (const auto& [end, total] : chunkEnds(file)) {
    if (end <= cut) {
      n = total;
    }
  }
  return n;
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every message payload of `path` in file order, with its topic.
std::vector<std::pair<std::string, std::string>> messages(const std::string& path, McapScan* scan = nullptr) {
  std::vector<std::pair<std::string, std::string>> out;
  const McapScan s = scanMcap(path, [&](const McapDataSection& data, std::uint16_t channel, McapTime, McapTime,
                                        std::string_view bytes) {
    out.emplace_back(data.channels.at(channel).topic, std::string(bytes));
  });
  if (scan != nullptr) {
    *scan = s;
  }
  return out;
}

void expectFirstMessages(const std::vector<std::pair<std::string, std::string>>& read, int n) {
  ASSERT_EQ(read.size(), static_cast<std::size_t>(n));
  const char* topics[] = {"/a", "/b", "/raw"};
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(read[static_cast<std::size_t>(i)].first, topics[i % 3]);
    EXPECT_EQ(read[static_cast<std::size_t>(i)].second, payload(i));
  }
}

/// mcap_check.mjs arguments for the first `n` messages of written().
std::string expectation(int n) {
  const int a = (n + 2) / 3;
  const int b = (n + 1) / 3;
  return "--topic /a=" + std::to_string(a) + " --topic /b=" + std::to_string(b) + " --topic /raw=" +
         std::to_string(n / 3) + " --json";
}

TEST(McapRecovery, TornFilesKeepEveryCompleteMessage) {
  const std::string killed = written(kMessages, false);
  ASSERT_GT(chunkEnds(killed).size(), 10U);
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::size_t> cut_at(0, killed.size());
  const std::string path = ::testing::TempDir() + "torn.mcap";
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t cut = cut_at(rng);
    SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(killed.size()));
    writeFile(path, killed.substr(0, cut));
    const McapRecovery r = recoverMcap(path);
    EXPECT_TRUE(r.rewritten);
    EXPECT_FALSE(r.scan.complete);
    McapScan scan;
    const auto read = messages(path, &scan);
    EXPECT_TRUE(scan.complete);
    EXPECT_EQ(scan.dropped_bytes, r.file_bytes - scan.data.bytes);
    const int expected = completeMessages(killed, cut);
    expectFirstMessages(read, expected);
    EXPECT_EQ(scan.data.statistics.messages, static_cast<std::uint64_t>(expected));
    EXPECT_TRUE(scan.data.unindexed_chunk.empty());
  }
}

TEST(McapRecovery, RecoveredFilesAreReadByTheOfficialReader) {
  const std::string killed = written(kMessages, false);
  const auto chunks = chunkEnds(killed);
  // In a Message Index after a chunk, in the middle of a chunk, and before the first chunk.
  const std::vector<std::pair<std::string, std::uint64_t>> cuts{
      {"recovered_in_index.mcap", chunks[4].first + 12},
      {"recovered_in_chunk.mcap", chunks[6].first + 30},
      {"recovered_no_chunk.mcap", chunks[0].first - 3}};
  for (const auto& [name, cut] : cuts) {
    const std::string path = test::outputPath(name);
    writeFile(path, killed.substr(0, cut));
    (void)recoverMcap(path);
    const int n = completeMessages(killed, cut);
    expectFirstMessages(messages(path), n);
    test::writeExpectation(path, expectation(n));
  }
}

TEST(McapRecovery, AKillDuringCloseKeepsEveryMessage) {
  const std::string closed = written(kMessages, true);
  const std::string path = ::testing::TempDir() + "killed_in_close.mcap";
  for (const std::size_t drop : {8UL, 20UL, 60UL, 200UL}) {
    writeFile(path, closed.substr(0, closed.size() - drop));
    const McapRecovery r = recoverMcap(path);
    EXPECT_TRUE(r.rewritten);
    expectFirstMessages(messages(path), kMessages);
    EXPECT_EQ(readFile(path), closed) << "the same file as the writer's own close()";
  }
}

TEST(McapRecovery, AValidFileIsLeftUntouched) {
  const std::string closed = written(kMessages, true);
  const std::string path = ::testing::TempDir() + "valid.mcap";
  writeFile(path, closed);
  const auto before = std::filesystem::last_write_time(path);
  const McapRecovery r = recoverMcap(path);
  EXPECT_FALSE(r.rewritten);
  EXPECT_TRUE(r.scan.complete);
  EXPECT_EQ(readFile(path), closed);
  EXPECT_EQ(std::filesystem::last_write_time(path), before);
  McapScan scan;
  expectFirstMessages(messages(path, &scan), kMessages);
  EXPECT_TRUE(scan.complete);
}

TEST(McapRecovery, AnEmptyFileBecomesAnEmptyRecording) {
  for (const std::size_t cut : {0UL, 5UL, 8UL, 20UL}) {
    const std::string path = ::testing::TempDir() + "short.mcap";
    writeFile(path, written(0, false).substr(0, cut));
    EXPECT_TRUE(recoverMcap(path).rewritten);
    McapScan scan;
    EXPECT_TRUE(messages(path, &scan).empty());
    EXPECT_TRUE(scan.complete) << cut;
  }
}

TEST(McapRecovery, ContinuedFilesHoldBothRecordersMessages) {
  const std::string killed = written(kMessages, false);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> cut_at(0, killed.size());
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t cut = trial == 0 ? killed.size() : cut_at(rng);
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    const std::string path = trial == 0 ? test::outputPath("continued.mcap") : ::testing::TempDir() + "continued.mcap";
    writeFile(path, killed.substr(0, cut));
    const int before = completeMessages(killed, cut);
    {
      McapAppender a = appendMcap(path, McapWriterOptions{"", "test", 300});
      EXPECT_EQ(a.scan.data.statistics.messages, static_cast<std::uint64_t>(before));
      // The restarted writer adds the same schema and channels: the file's ids come back.
      const auto s = a.writer->addSchema("mrnav.Test", "jsonschema", R"({"type":"object"})");
      const std::uint16_t channels[] = {a.writer->addChannel(s, "/a", "json"),
                                        a.writer->addChannel(s, "/b", "json", {{"robot", "1"}}),
                                        a.writer->addChannel(0, "/raw", "json")};
      if (before > 0) {
        EXPECT_EQ(channels[0], 0U);
        EXPECT_EQ(channels[2], 2U);
      }
      for (int i = before; i < kMessages; ++i) {
        const McapTime t = toMcapTime(0.01 * i);
        a.writer->write(channels[i % 3], t, t, payload(i));
      }
      a.writer->close();
    }
    McapScan scan;
    expectFirstMessages(messages(path, &scan), kMessages);
    EXPECT_TRUE(scan.complete);
    EXPECT_EQ(scan.data.channels.size(), 3U);
    EXPECT_EQ(scan.data.schemas.size(), 1U);
    // Sequence numbers continue: /a holds messages 0, 3, 6, ... with sequence 0, 1, 2, ...
    EXPECT_EQ(scan.data.channels[0].sequence, static_cast<std::uint32_t>((kMessages + 2) / 3));
    if (trial == 0) {
      test::writeExpectation(path, expectation(kMessages) + " --start 0 --end " + std::to_string(0.01 * (kMessages - 1)));
    }
  }
}

TEST(McapRecovery, ACompleteFileIsContinuedBeforeItsSummary) {
  const std::string path = ::testing::TempDir() + "complete_continued.mcap";
  writeFile(path, written(10, true));
  {
    McapAppender a = appendMcap(path);
    EXPECT_TRUE(a.scan.complete);
    const auto c = a.writer->addChannel(0, "/raw", "json");
    for (int i = 10; i < 12; ++i) {
      a.writer->write(c, toMcapTime(1.0), toMcapTime(1.0), payload(i));
    }
  }  // the destructor closes
  McapScan scan;
  const auto read = messages(path, &scan);
  ASSERT_EQ(read.size(), 12U);
  EXPECT_EQ(read.back().second, payload(11));
  EXPECT_EQ(scan.data.statistics.messages, 12U);
}

TEST(McapRecovery, GarbageIsRejectedWithTheFileAndTheReason) {
  const std::string path = ::testing::TempDir() + "garbage.mcap";
  const auto rejects = [&](const std::string& bytes, const std::string& reason) {
    writeFile(path, bytes);
    try {
      (void)recoverMcap(path);
      ADD_FAILURE() << "accepted: " << reason;
    } catch (const McapFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
    EXPECT_EQ(readFile(path), bytes) << "a rejected file is not modified";
  };
  rejects("{\"topic\": \"mrnav/clock\"}\n", "MCAP magic");
  rejects(std::string(kMcapMagic) + std::string("\x03\x01\0\0\0\0\0\0\0x", 10), "not a Header");
  std::string bad_crc = written(30, false);
  const std::uint64_t first_chunk = chunkEnds(bad_crc).front().first;
  bad_crc[first_chunk - 5] ^= 0x20;  // a byte of the first chunk's last message
  rejects(bad_crc, "CRC mismatch");
  std::string unknown_channel = written(30, false);
  // The first message's channel id (inside the first chunk, after its 9+40-byte head and the
  // message's 9-byte record head) set to 9.
  std::size_t chunk_at = 0;
  for (std::size_t at = 8; at < unknown_channel.size(); at += 9 + le(unknown_channel, at + 1, 8)) {
    if (unknown_channel[at] == 0x06) {
      chunk_at = at;
      break;
    }
  }
  unknown_channel[chunk_at + 9 + 40 + 9] = 9;
  unknown_channel.replace(chunk_at + 9 + 24, 4, std::string(4, '\0'));  // CRC 0: not checked
  rejects(unknown_channel, "unknown channel id 9");
  try {
    (void)recoverMcap(::testing::TempDir() + "does_not_exist.mcap");
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const McapFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.mcap"), std::string::npos);
  }
}

}  // namespace
}  // namespace mrnav::recording
