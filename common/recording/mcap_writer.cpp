#include "recording/mcap_writer.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mrnav::recording {
namespace {

using namespace mcap_op;  // NOLINT(google-build-using-namespace): the opcodes
constexpr std::string_view kMagic = kMcapMagic;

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
    : McapWriter(out, McapDataSection(), std::move(options)) {}

McapWriter::McapWriter(std::ostream& out, McapDataSection written, McapWriterOptions options)
    : out_(out), options_(std::move(options)), data_(std::move(written)) {
  if (options_.chunk_size == 0) {
    throw std::invalid_argument("McapWriter: chunk_size must be > 0");
  }
  if (data_.bytes == 0) {
    data_ = McapDataSection();
    emit(kMagic, true);
    Bytes header;
    header.str(options_.profile).str(options_.library);
    emit(record(kHeader, header), true);
  } else if (!data_.unindexed_chunk.empty()) {
    if (data_.chunk_indexes.empty()) {
      throw std::invalid_argument("McapWriter: a message index without its chunk");
    }
    const McapDataSection::MessageIndex index = std::move(data_.unindexed_chunk);
    data_.unindexed_chunk.clear();
    writeMessageIndex(data_.chunk_indexes.back(), index);
  }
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
    data_.crc = crc32(bytes, data_.crc);
  }
  data_.bytes += bytes.size();
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding,
                                    std::string_view data) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::addSchema: writer is closed");
  }
  if (name.empty() || data_.schemas.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter::addSchema: empty name or too many schemas");
  }
  for (std::size_t i = 0; i < data_.schemas.size(); ++i) {
    const McapDataSection::Schema& s = data_.schemas[i];
    if (s.name == name && s.encoding == encoding && s.data == data) {
      return static_cast<std::uint16_t>(i + 1);
    }
  }
  data_.schemas.push_back(McapDataSection::Schema{name, encoding, std::string(data)});
  const auto id = static_cast<std::uint16_t>(data_.schemas.size());
  emit(schemaRecord(id), true);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::addChannel: writer is closed");
  }
  if (schema_id > data_.schemas.size()) {
    throw std::invalid_argument("McapWriter::addChannel: unknown schema id " +
                                std::to_string(schema_id));
  }
  for (std::size_t i = 0; i < data_.channels.size(); ++i) {
    const McapDataSection::Channel& c = data_.channels[i];
    if (c.schema_id == schema_id && c.topic == topic && c.encoding == message_encoding && c.metadata == metadata) {
      return static_cast<std::uint16_t>(i);
    }
  }
  if (data_.channels.size() > std::numeric_limits<std::uint16_t>::max()) {
    throw std::invalid_argument("McapWriter::addChannel: too many channels");
  }
  const auto id = static_cast<std::uint16_t>(data_.channels.size());
  data_.channels.push_back(McapDataSection::Channel{schema_id, topic, message_encoding, metadata, 0});
  emit(channelRecord(id), true);
  return id;
}

std::string McapWriter::schemaRecord(std::uint16_t id) const {
  const McapDataSection::Schema& info = data_.schemas.at(id - 1U);
  Bytes s;
  s.u16(id).str(info.name).str(info.encoding).str(info.data);
  return record(kSchema, s);
}

std::string McapWriter::channelRecord(std::uint16_t id) const {
  const McapDataSection::Channel& ch = data_.channels.at(id);
  Bytes c;
  c.u16(id).u16(ch.schema_id).str(ch.topic).str(ch.encoding).str(stringMap(ch.metadata).data());
  return record(kChannel, c);
}

void McapWriter::write(std::uint16_t channel_id, McapTime log_time, McapTime publish_time,
                       std::string_view data) {
  if (closed_) {
    throw std::invalid_argument("McapWriter::write: writer is closed");
  }
  if (channel_id >= data_.channels.size()) {
    throw std::invalid_argument("McapWriter::write: unknown channel id " +
                                std::to_string(channel_id));
  }
  McapDataSection::Channel& channel = data_.channels[channel_id];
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

  McapStatistics& stats = data_.statistics;
  stats.message_start_time = stats.messages == 0 ? log_time : std::min(stats.message_start_time, log_time);
  stats.message_end_time = std::max(stats.message_end_time, log_time);
  ++stats.messages;
  ++stats.channel_messages[channel_id];
  if (chunk_.size() >= options_.chunk_size) {
    flushChunk();
  }
}

void McapWriter::flushChunk() {
  if (chunk_.empty()) {
    return;
  }
  McapDataSection::ChunkIndex entry;
  entry.start = chunk_start_;
  entry.end = chunk_end_;
  entry.offset = data_.bytes;
  entry.size = chunk_.size();
  Bytes c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc32(chunk_)).str("");
  c.u64(chunk_.size()).raw(chunk_);
  const std::string chunk_record = record(kChunk, c);
  emit(chunk_record, true);
  entry.length = chunk_record.size();
  data_.chunk_indexes.push_back(std::move(entry));
  ++data_.statistics.chunks;
  writeMessageIndex(data_.chunk_indexes.back(), chunk_index_);
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::writeMessageIndex(McapDataSection::ChunkIndex& entry, const McapDataSection::MessageIndex& index) {
  const std::uint64_t index_start = data_.bytes;
  entry.message_index_offsets.clear();
  for (const auto& [channel_id, entries] : index) {
    Bytes list;
    for (const auto& [time, offset] : entries) {
      list.u64(time).u64(offset);
    }
    Bytes mi;
    mi.u16(channel_id).str(list.data());
    entry.message_index_offsets[channel_id] = data_.bytes;
    emit(record(kMessageIndex, mi), true);
  }
  entry.message_index_length = data_.bytes - index_start;
}

void McapWriter::flush() {
  if (closed_) {
    return;
  }
  flushChunk();
  out_.flush();
  if (!out_) {
    throw std::runtime_error("McapWriter: flush failed");
  }
}

void McapWriter::close() {
  if (closed_) {
    return;
  }
  closed_ = true;
  flushChunk();
  Bytes data_end;
  data_end.u32(data_.crc);
  emit(record(kDataEnd, data_end), false);

  // Summary section: one group per record kind, each indexed by a Summary Offset record.
  const std::uint64_t summary_start = data_.bytes;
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
    const std::uint64_t start = data_.bytes;
    for (const std::string& r : records) {
      summary(r);
    }
    groups.push_back({opcode, {start, data_.bytes - start}});
  };
  std::vector<std::string> records;
  for (std::size_t i = 0; i < data_.schemas.size(); ++i) {
    records.push_back(schemaRecord(static_cast<std::uint16_t>(i + 1)));
  }
  group(kSchema, records);
  records.clear();
  for (std::size_t i = 0; i < data_.channels.size(); ++i) {
    records.push_back(channelRecord(static_cast<std::uint16_t>(i)));
  }
  group(kChannel, records);
  records.clear();
  {
    const McapStatistics& stats = data_.statistics;
    Bytes counts;
    for (const auto& [id, n] : stats.channel_messages) {
      counts.u16(id).u64(n);
    }
    Bytes st;
    st.u64(stats.messages)
        .u16(static_cast<std::uint16_t>(data_.schemas.size()))
        .u32(static_cast<std::uint32_t>(data_.channels.size()))
        .u32(0)  // attachments
        .u32(0)  // metadata
        .u32(stats.chunks)
        .u64(stats.message_start_time)
        .u64(stats.message_end_time)
        .str(counts.data());
    records.push_back(record(kStatistics, st));
  }
  group(kStatistics, records);
  records.clear();
  for (const McapDataSection::ChunkIndex& e : data_.chunk_indexes) {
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

  const std::uint64_t summary_offset_start = data_.bytes;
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
