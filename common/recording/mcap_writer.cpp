#include "recording/mcap_writer.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mrnav::recording {
namespace {

// Opcodes of the records written (spec, "Records").
constexpr std::uint8_t kHeader = 0x01;
constexpr std::uint8_t kFooter = 0x02;
constexpr std::uint8_t kSchema = 0x03;
constexpr std::uint8_t kChannel = 0x04;
constexpr std::uint8_t kMessage = 0x05;
constexpr std::uint8_t kChunk = 0x06;
constexpr std::uint8_t kMessageIndex = 0x07;
constexpr std::uint8_t kChunkIndex = 0x08;
constexpr std::uint8_t kStatistics = 0x0B;
constexpr std::uint8_t kSummaryOffset = 0x0E;
constexpr std::uint8_t kDataEnd = 0x0F;
constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

/// Little-endian serialization of record fields.
class Bytes {
 public:
  Bytes& u8(std::uint8_t v) {
    data_.push_back(static_cast<char>(v));
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  /// uint32 length prefix + bytes (String and Bytes fields).
  Bytes& str(std::string_view s) {
    if (s.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw std::invalid_argument("McapWriter: field longer than 4 GiB");
    }
    u32(static_cast<std::uint32_t>(s.size()));
    data_.append(s);
    return *this;
  }
  Bytes& raw(std::string_view s) {
    data_.append(s);
    return *this;
  }
  [[nodiscard]] const std::string& data() const { return data_; }

 private:
  Bytes& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) {
      data_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
    }
    return *this;
  }
  std::string data_;
};

/// opcode, uint64 content length, content.
std::string record(std::uint8_t opcode, const Bytes& content) {
  Bytes r;
  r.u8(opcode).u64(content.data().size()).raw(content.data());
  return r.data();
}

/// Map<string, string>: uint32 byte length, then key/value strings.
Bytes stringMap(const std::map<std::string, std::string>& m) {
  Bytes entries;
  for (const auto& [k, v] : m) {
    entries.str(k).str(v);
  }
  return entries;
}

std::array<std::uint32_t, 256> crcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    }
    table[i] = c;
  }
  return table;
}

}  // namespace

McapTime toMcapTime(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 1.8e10) {
    throw std::invalid_argument("toMcapTime: time must be finite and in [0, 1.8e10] s, got " +
                                std::to_string(seconds));
  }
  return static_cast<McapTime>(std::llround(seconds * 1e9));
}

std::uint32_t crc32(std::string_view bytes, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = crcTable();
  std::uint32_t c = ~crc;
  for (const char ch : bytes) {
    c = table[(c ^ static_cast<std::uint8_t>(ch)) & 0xFFU] ^ (c >> 8U);
  }
  return ~c;
}

McapWriter::McapWriter(std::ostream& out, McapWriterOptions options)
    : out_(out), options_(std::move(options)) {
  if (options_.chunk_size == 0) {
    throw std::invalid_argument("McapWriter: chunk_size must be > 0");
  }
  emit(kMagic, true);
  Bytes header;
  header.str(options_.profile).str(options_.library);
  emit(record(kHeader, header), true);
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): destructors must not throw; close() reports
  }
}

void McapWriter::emit(std::string_view bytes, bool data_section) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) {
    throw std::runtime_error("McapWriter: write failed");
  }
  if (data_section) {
    data_crc_ = crc32(bytes, data_crc_);
  }
  offset_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    std::string_view data) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::addSchema: writer is closed");
  }
  if (name.empty() || schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter::addSchema: empty name or too many schemas");
  }
  schemas_.push_back(SchemaInfo{name, encoding, std::string(data)});
  const auto id = static_cast<std::uint16_t>(schemas_.size());
  emit(schemaRecord(id), true);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::addChannel: writer is closed");
  }
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("McapWriter::addChannel: unknown schema id " +
                                std::to_string(schema_id));
  }
  if (channels_.size() > std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter::addChannel: too many channels");
  }
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back(ChannelInfo{schema_id, topic, message_encoding, metadata, 0});
  emit(channelRecord(id), true);
  return id;
}

std::string McapWriter::schemaRecord(std::uint16_t id) const {
  const SchemaInfo& info = schemas_.at(id - 1U);
  Bytes s;
  s.u16(id).str(info.name).str(info.encoding).str(info.data);
  return record(kSchema, s);
}

std::string McapWriter::channelRecord(std::uint16_t id) const {
  const ChannelInfo& ch = channels_.at(id);
  Bytes c;
  c.u16(id).u16(ch.schema_id).str(ch.topic).str(ch.encoding).str(stringMap(ch.metadata).data());
  return record(kChannel, c);
}

void McapWriter::write(std::uint16_t channel_id, McapTime log_time, McapTime publish_time,
                       std::string_view data) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::write: writer is closed");
  }
  if (channel_id >= channels_.size()) {
    throw std::invalid_argument("McapWriter::write: unknown channel id " +
                                std::to_string(channel_id));
  }
  ChannelInfo& channel = channels_[channel_id];
  Bytes m;
  m.u16(channel_id).u32(channel.sequence++).u64(log_time).u64(publish_time).raw(data);
  if (chunk_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += record(kMessage, m);

  stats_.message_start_time =
      stats_.messages == 0 ? log_time : std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.messages;
  ++stats_.channel_messages[channel_id];
  if (chunk_.size() >= options_.chunk_size) {
    flushChunk();
  }
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) {
    return;
  }
  ChunkIndexEntry entry;
  entry.start = chunk_start_;
  entry.end = chunk_end_;
  entry.offset = offset_;
  entry.size = chunk_.size();
  Bytes c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc32(chunk_)).str("");
  c.u64(chunk_.size()).raw(chunk_);
  const std::string chunk_record = record(kChunk, c);
  emit(chunk_record, true);
  entry.length = chunk_record.size();
  const std::uint64_t index_start = offset_;
  for (const auto& [channel_id, entries] : chunk_index_) {
    Bytes list;
    for (const auto& [time, offset] : entries) {
      list.u64(time).u64(offset);
    }
    Bytes mi;
    mi.u16(channel_id).str(list.data());
    entry.message_index_offsets[channel_id] = offset_;
    emit(record(kMessageIndex, mi), true);
  }
  entry.message_index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(entry));
  ++stats_.chunks;
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::close() {
  if (closed_) {
    return;
  }
  closed_ = true;
  flushChunk();
  Bytes data_end;
  data_end.u32(data_crc_);
  emit(record(kDataEnd, data_end), false);

  // Summary section: one group per record kind, each indexed by a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::pair<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>>> groups;
  auto summary = [&](std::string_view bytes) {
    summary_crc = crc32(bytes, summary_crc);
    emit(bytes, false);
  };
  auto group = [&](std::uint8_t opcode, const std::vector<std::string>& records) {
    if (records.empty()) {
      return;
    }
    const std::uint64_t start = offset_;
    for (const std::string& r : records) {
      summary(r);
    }
    groups.push_back({opcode, {start, offset_ - start}});
  };
  std::vector<std::string> records;
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    records.push_back(schemaRecord(static_cast<std::uint16_t>(i + 1)));
  }
  group(kSchema, records);
  records.clear();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    records.push_back(channelRecord(static_cast<std::uint16_t>(i)));
  }
  group(kChannel, records);
  records.clear();
  {
    Bytes counts;
    for (const auto& [id, n] : stats_.channel_messages) {
      counts.u16(id).u64(n);
    }
    Bytes st;
    st.u64(stats_.messages)
        .u16(static_cast<std::uint16_t>(schemas_.size()))
        .u32(static_cast<std::uint32_t>(channels_.size()))
        .u32(0)  // attachments
        .u32(0)  // metadata
        .u32(stats_.chunks)
        .u64(stats_.message_start_time)
        .u64(stats_.message_end_time)
        .str(counts.data());
    records.push_back(record(kStatistics, st));
  }
  group(kStatistics, records);
  records.clear();
  for (const ChunkIndexEntry& e : chunk_indexes_) {
    Bytes offsets;
    for (const auto& [id, off] : e.message_index_offsets) {
      offsets.u16(id).u64(off);
    }
    Bytes ci;
    ci.u64(e.start)
        .u64(e.end)
        .u64(e.offset)
        .u64(e.length)
        .str(offsets.data())
        .u64(e.message_index_length)
        .str("")
        .u64(e.size)
        .u64(e.size);
    records.push_back(record(kChunkIndex, ci));
  }
  group(kChunkIndex, records);

  const std::uint64_t summary_offset_start = offset_;
  for (const auto& [opcode, range] : groups) {
    Bytes so;
    so.u8(opcode).u64(range.first).u64(range.second);
    summary(record(kSummaryOffset, so));
  }
  // Footer: the CRC covers the summary, the summary offsets and the footer up to this field.
  Bytes footer_head;
  footer_head.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  summary_crc = crc32(footer_head.data(), summary_crc);
  Bytes footer = footer_head;
  footer.u32(summary_crc);
  emit(footer.data(), false);
  emit(kMagic, false);
  out_.flush();
  if (!out_) {
    throw std::runtime_error("McapWriter: flush failed");
  }
}

}  // namespace mrnav::recording
