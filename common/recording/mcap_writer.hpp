#pragma once
/// A writer of MCAP files (https://mcap.dev/spec, major version 0): the recording format of
/// Foxglove and of ROS 2 bags. It writes
///   Magic, Header, [Schema | Channel | Chunk + Message Index...]..., Data End,
///   summary section (Schemas, Channels, Statistics, Chunk Indexes), Summary Offsets, Footer, Magic
/// with messages grouped into uncompressed chunks (so that indexed readers seek by time) and every
/// CRC filled in. docs/viewer.md says why MRNAV writes MCAP itself. A writer can also continue
/// the data section of an existing file (mcap_recovery.hpp, docs/faults.md).

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace mrnav::recording {

/// Opcodes of the records MRNAV writes and reads (spec, "Records").
namespace mcap_op {
inline constexpr std::uint8_t kHeader = 0x01;
inline constexpr std::uint8_t kFooter = 0x02;
inline constexpr std::uint8_t kSchema = 0x03;
inline constexpr std::uint8_t kChannel = 0x04;
inline constexpr std::uint8_t kMessage = 0x05;
inline constexpr std::uint8_t kChunk = 0x06;
inline constexpr std::uint8_t kMessageIndex = 0x07;
inline constexpr std::uint8_t kChunkIndex = 0x08;
inline constexpr std::uint8_t kAttachment = 0x09;
inline constexpr std::uint8_t kStatistics = 0x0B;
inline constexpr std::uint8_t kMetadata = 0x0C;
inline constexpr std::uint8_t kSummaryOffset = 0x0E;
inline constexpr std::uint8_t kDataEnd = 0x0F;
}  // namespace mcap_op

/// The 8 bytes that open and close an MCAP file.
inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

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

/// What a file's data section holds so far: everything a writer needs to continue it and to
/// write its summary. Schema ids are index + 1, channel ids the index.
struct McapDataSection {
  struct Schema {
    std::string name;
    std::string encoding;
    std::string data;
  };
  struct Channel {
    std::uint16_t schema_id{0};
    std::string topic;
    std::string encoding;
    std::map<std::string, std::string> metadata;
    std::uint32_t sequence{0};  ///< sequence number of the channel's next message
  };
  /// One chunk as its Chunk Index record describes it.
  struct ChunkIndex {
    McapTime start{0};
    McapTime end{0};
    std::uint64_t offset{0};  ///< of the Chunk record
    std::uint64_t length{0};  ///< of the Chunk record
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length{0};
    std::uint64_t size{0};  ///< uncompressed records
  };
  /// Per channel: (log time, offset in the chunk's records) of each message of a chunk.
  using MessageIndex = std::map<std::uint16_t, std::vector<std::pair<McapTime, std::uint64_t>>>;

  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<ChunkIndex> chunk_indexes;
  McapStatistics statistics;
  /// Message index of the last chunk when its Message Index records are not in the file yet
  /// (written first when the file is continued).
  MessageIndex unindexed_chunk;
  std::uint64_t bytes{0};  ///< length of the data section (magic up to its last record) [bytes]
  std::uint32_t crc{0};    ///< CRC-32 of those bytes
};

/// Writes one MCAP file to a stream. Identity type. Every method throws std::runtime_error when
/// the stream fails and std::invalid_argument on bad use (unknown ids, use after close()).
class McapWriter {
 public:
  /// Writes the magic and the Header to `out`, which must outlive the writer.
  explicit McapWriter(std::ostream& out, McapWriterOptions options = McapWriterOptions());
  /// Continues the data section `written` (a file's contents as mcap_recovery.hpp scans them,
  /// bytes > 0) on `out`, which must be positioned at its end: its schemas, channels, sequence
  /// numbers, chunk indexes and statistics carry on. With written.bytes == 0 this is the first
  /// constructor. `options.profile`/`library` only apply to a new Header.
  McapWriter(std::ostream& out, McapDataSection written, McapWriterOptions options);
  /// Closes the file if close() was not called (errors are swallowed there; call close()).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Adds a schema (e.g. name "foxglove.SceneUpdate", encoding "jsonschema", the schema text);
  /// returns its id (1, 2, ...). A schema identical to one already in the file returns that
  /// one's id and writes nothing.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding,
                          std::string_view data);
  /// Adds a channel on `topic` whose messages use `message_encoding` ("json", "cdr", ...);
  /// schema_id 0 means no schema. Returns its id (0, 1, ...). A channel identical to one
  /// already in the file (schema, topic, encoding, metadata) returns that one's id.
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// Writes one message; its sequence number is the channel's own counter.
  void write(std::uint16_t channel_id, McapTime log_time, McapTime publish_time,
             std::string_view data);

  /// Closes the open chunk and flushes the stream: a writer killed after this leaves a file whose
  /// every message so far mcap_recovery.hpp recovers.
  void flush();

  /// Flushes the open chunk and writes Data End, the summary, the summary offsets and the
  /// footer. Idempotent.
  void close();

  [[nodiscard]] const McapStatistics& statistics() const { return data_.statistics; }
  /// Bytes in the file so far (a continued file's earlier bytes included).
  [[nodiscard]] std::uint64_t bytesWritten() const { return data_.bytes; }

 private:
  void emit(std::string_view bytes, bool data_section);
  [[nodiscard]] std::string schemaRecord(std::uint16_t id) const;
  [[nodiscard]] std::string channelRecord(std::uint16_t id) const;
  void flushChunk();
  /// Writes the Message Index records of the chunk `entry` describes.
  void writeMessageIndex(McapDataSection::ChunkIndex& entry, const McapDataSection::MessageIndex& index);

  std::ostream& out_;
  McapWriterOptions options_;
  McapDataSection data_;
  std::string chunk_;  // message records of the open chunk
  McapTime chunk_start_{0};
  McapTime chunk_end_{0};
  McapDataSection::MessageIndex chunk_index_;
  bool closed_{false};
};

}  // namespace mrnav::recording
