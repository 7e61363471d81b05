#pragma once
/// A writer of MCAP files (https://mcap.dev/spec, major version 0): the recording format of
/// Foxglove and of ROS 2 bags. It writes
///   Magic, Header, [Schema | Channel | Chunk + Message Index...]..., Data End,
///   summary section (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets, Footer, Magic
/// with messages grouped into uncompressed chunks (so that indexed readers seek by time) and every
/// CRC filled in. docs/viewer.md says why MRNAV writes MCAP itself.

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace mrnav::recording {

/// Nanoseconds since an epoch; MRNAV uses simulated time from 0.
using McapTime = std::uint64_t;

/// Simulated seconds (>= 0, finite) to MCAP nanoseconds; throws std::invalid_argument otherwise.
[[nodiscard]] McapTime toMcapTime(double seconds);

/// CRC-32 (ISO-HDLC, the zlib polynomial) as the spec uses it, continued from `crc`.
[[nodiscard]] std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0);

/// Writer options.
struct McapWriterOptions {
  /// Header profile ("" for none; "ros2" for ROS 2 bags).
  std::string profile;
  /// Header library: what wrote the file.
  std::string library{"mrnav-recording"};
  /// Uncompressed bytes of message records after which a chunk is closed [bytes], > 0.
  std::size_t chunk_size{1U << 20U};
};

/// Counts of what a writer wrote (also stored in the file's Statistics record).
struct McapStatistics {
  std::uint64_t messages{0};
  std::uint32_t chunks{0};
  McapTime message_start_time{0};  ///< earliest log time (0 without messages)
  McapTime message_end_time{0};    ///< latest log time (0 without messages)
  std::map<std::uint16_t, std::uint64_t> channel_messages;  ///< per channel id
};

/// Writes one MCAP file to a stream. Identity type. Every method throws std::runtime_error when
/// the stream fails and std::invalid_argument on bad use (unknown ids, use after close()).
class McapWriter {
 public:
  /// Writes the magic and the Header to `out`, which must outlive the writer.
  explicit McapWriter(std::ostream& out, McapWriterOptions options = McapWriterOptions());
  /// Closes the file if close() was not called (errors are swallowed there; call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a schema (e.g. name "foxglove.SceneUpdate", encoding "jsonschema", the schema text);
  /// returns its id (1, 2, ...).
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          std::string_view data);
  /// Adds a channel on `topic` whose messages use `message_encoding` ("json", "cdr", ...);
  /// schema_id 0 means no schema. Returns its id (0, 1, ...).
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Writes one message. `sequence` is the channel's own counter when 0 is given for it.
  void write(std::uint16_t channel_id, McapTime log_time, McapTime publish_time,
             std::string_view data);

  /// Flushes the open chunk and writes Data End, the summary, the summary offsets and the
  /// footer. Idempotent.
  void close();

  [[nodiscard]] const McapStatistics& statistics() const { return stats_; }
  /// Bytes written to the stream so far.
  [[nodiscard]] std::uint64_t bytesWritten() const { return offset_; }

 private:
  struct ChannelInfo {
    std::uint16_t schema_id{0};
    std::string topic;
    std::string encoding;
    std::map<std::string, std::string> metadata;
    std::uint32_t sequence{0};
  };
  struct SchemaInfo {
    std::string name;
    std::string encoding;
    std::string data;
  };
  struct ChunkIndexEntry {
    McapTime start{0};
    McapTime end{0};
    std::uint64_t offset{0};
    std::uint64_t length{0};
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length{0};
    std::uint64_t size{0};
  };

  void emit(std::string_view bytes, bool data_section);
  [[nodiscard]] std::string schemaRecord(std::uint16_t id) const;
  [[nodiscard]] std::string channelRecord(std::uint16_t id) const;
  void flushChunk();

  std::ostream& out_;
  McapWriterOptions options_;
  std::vector<SchemaInfo> schemas_;    // id = index + 1
  std::vector<ChannelInfo> channels_;  // id = index
  std::string chunk_;                  // message records of the open chunk
  McapTime chunk_start_{0};
  McapTime chunk_end_{0};
  std::map<std::uint16_t, std::vector<std::pair<McapTime, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndexEntry> chunk_indexes_;
  McapStatistics stats_;
  std::uint64_t offset_{0};
  std::uint32_t data_crc_{0};
  bool closed_{false};
};

}  // namespace mrnav::recording
