#include "recording/mcap_recovery.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <system_error>
#include <vector>

namespace mrnav::recording {
namespace {

namespace op = mcap_op;

/// A malformed field inside a complete record.
struct Malformed {
  std::string what;
};

/// Little-endian fields of one record's content.
class Fields {
 public:
  explicit Fields(std::string_view bytes) : bytes_(bytes) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  /// uint32 length prefix + bytes.
  std::string_view str() { return take(u32()); }
  std::string_view take(std::uint64_t n) {
    if (n > bytes_.size() - at_) {
      throw Malformed{"a field runs past the end of the record"};
    }
    const std::string_view out = bytes_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::string_view rest() { return take(bytes_.size() - at_); }
  [[nodiscard]] bool done() const { return at_ == bytes_.size(); }

 private:
  std::uint64_t le(int n) {
    const std::string_view b = take(static_cast<std::uint64_t>(n));
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) {
      v = (v << 8U) | static_cast<std::uint8_t>(b[static_cast<std::size_t>(i)]);
    }
    return v;
  }
  std::string_view bytes_;
  std::uint64_t at_{0};
};

struct Message {
  std::uint16_t channel;
  McapTime log_time;
  McapTime publish_time;
  std::string_view payload;
};

void addSchema(McapDataSection& data, std::string_view content) {
  Fields f(content);
  const std::uint16_t id = f.u16();
  McapDataSection::Schema s{std::string(f.str()), std::string(f.str()), std::string(f.str())};
  if (id == data.schemas.size() + 1) {
    data.schemas.push_back(std::move(s));
  } else if (id == 0 || id > data.schemas.size() || data.schemas[id - 1U].name != s.name ||
             data.schemas[id - 1U].data != s.data) {
    throw Malformed{"schema id " + std::to_string(id) + " is not the next one (" +
                    std::to_string(data.schemas.size() + 1) + ") nor a repeat"};
  }
}

void addChannel(McapDataSection& data, std::string_view content) {
  Fields f(content);
  const std::uint16_t id = f.u16();
  McapDataSection::Channel c;
  c.schema_id = f.u16();
  c.topic = f.str();
  c.encoding = f.str();
  Fields map(f.str());
  while (!map.done()) {
    const std::string key(map.str());
    c.metadata[key] = map.str();
  }
  if (c.schema_id > data.schemas.size()) {
    throw Malformed{"channel " + c.topic + " uses unknown schema id " + std::to_string(c.schema_id)};
  }
  if (id == data.channels.size()) {
    data.channels.push_back(std::move(c));
  } else if (id > data.channels.size() || data.channels[id].topic != c.topic ||
             data.channels[id].schema_id != c.schema_id) {
    throw Malformed{"channel id " + std::to_string(id) + " is not the next one (" +
                    std::to_string(data.channels.size()) + ") nor a repeat"};
  }
}

/// Parses a Chunk record into its messages and message index (channels of the data section are
/// extended by Schema/Channel records inside the chunk).
std::vector<Message> readChunk(McapDataSection& data, std::string_view content, McapDataSection::ChunkIndex& entry,
                               McapDataSection::MessageIndex& index) {
  Fields f(content);
  entry.start = f.u64();
  entry.end = f.u64();
  entry.size = f.u64();
  const std::uint32_t crc = f.u32();
  const std::string_view compression = f.str();
  if (!compression.empty()) {
    throw Malformed{"chunk compressed with " + std::string(compression) + " (only uncompressed chunks are read)"};
  }
  const std::string_view records = f.take(f.u64());
  if (!f.done() || records.size() != entry.size) {
    throw Malformed{"chunk sizes do not match its records"};
  }
  if (crc != 0 && crc32(records) != crc) {
    throw Malformed{"chunk CRC mismatch"};
  }
  std::vector<Message> messages;
  std::uint64_t offset = 0;
  while (offset < records.size()) {
    Fields at(records.substr(offset));
    const std::uint8_t opcode = at.u8();
    const std::string_view body = at.take(at.u64());
    if (opcode == op::kMessage) {
      Fields m(body);
      Message msg{};
      msg.channel = m.u16();
      const std::uint32_t sequence = m.u32();
      msg.log_time = m.u64();
      msg.publish_time = m.u64();
      msg.payload = m.rest();
      if (msg.channel >= data.channels.size()) {
        throw Malformed{"message on unknown channel id " + std::to_string(msg.channel)};
      }
      McapDataSection::Channel& channel = data.channels[msg.channel];
      channel.sequence = std::max(channel.sequence, sequence + 1U);
      index[msg.channel].emplace_back(msg.log_time, offset);
      messages.push_back(msg);
    } else if (opcode == op::kSchema) {
      addSchema(data, body);
    } else if (opcode == op::kChannel) {
      addChannel(data, body);
    }
    offset += 9 + body.size();
  }
  return messages;
}

std::string hex(std::uint8_t opcode) {
  static constexpr const char* kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[opcode >> 4U] + kDigits[opcode & 0xFU];
}

/// Whether `path` ends in a footer followed by the magic (written last by McapWriter::close()).
bool endsInFooter(const std::string& path, std::uint64_t size) {
  constexpr std::uint64_t kTail = 1 + 8 + 20 + 8;
  if (size < kMcapMagic.size() + kTail) {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::string head(kMcapMagic.size(), '\0');
  std::string tail(kTail, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  in.seekg(static_cast<std::streamoff>(size - kTail));
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  if (!in || head != kMcapMagic || tail.substr(kTail - 8) != kMcapMagic) {
    return false;
  }
  Fields f(std::string_view(tail).substr(0, 9));
  return f.u8() == op::kFooter && f.u64() == 20;
}

}  // namespace

McapScan scanMcap(const std::string& path, const McapMessageVisitor& visit) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) {
    throw McapFormatError(path + ": cannot read the file");
  }
  McapScan scan;
  scan.file_bytes = size;
  McapDataSection& data = scan.data;
  const auto fail = [&](std::uint64_t at, const std::string& why) {
    return McapFormatError(path + ": not a continuable MCAP file: " + why + " (record at byte " + std::to_string(at) +
                           ")");
  };

  std::string magic(std::min<std::uintmax_t>(size, kMcapMagic.size()), '\0');
  in.read(magic.data(), static_cast<std::streamsize>(magic.size()));
  if (magic != kMcapMagic.substr(0, magic.size())) {
    throw McapFormatError(path + ": not an MCAP file: it does not start with the MCAP magic");
  }
  std::uint64_t at = magic.size();
  std::uint32_t crc = crc32(magic);
  std::uint64_t keep = 0;  // end of the last complete record kept
  std::uint32_t keep_crc = 0;
  bool header = false;
  bool data_end = false;
  std::set<std::uint16_t> pending;  // channels of the last chunk whose Message Index is not read yet
  McapDataSection::MessageIndex pending_index;
  std::uint64_t index_start = 0;
  const auto settleIndex = [&](std::uint64_t end, std::uint32_t end_crc) {
    if (!pending.empty() || !pending_index.empty()) {
      data.chunk_indexes.back().message_index_length = end - index_start;
      pending.clear();
      pending_index.clear();
      keep = end;
      keep_crc = end_crc;
    }
  };
  std::string content;
  while (at == kMcapMagic.size() || header) {
    if (size - at < 9) {
      break;  // torn record header (or the end of a file without Data End)
    }
    std::string head(9, '\0');
    in.read(head.data(), 9);
    Fields h(head);
    const std::uint8_t opcode = h.u8();
    const std::uint64_t length = h.u64();
    if (!in || length > size - at - 9) {
      break;  // torn record
    }
    content.assign(static_cast<std::size_t>(length), '\0');
    in.read(content.data(), static_cast<std::streamsize>(length));
    if (!in) {
      throw McapFormatError(path + ": read failed at byte " + std::to_string(at));
    }
    const std::uint32_t crc_before = crc;
    crc = crc32(content, crc32(head, crc));
    const std::uint64_t end = at + 9 + length;
    try {
      if (!header) {
        if (opcode != op::kHeader) {
          throw fail(at, "the first record is opcode " + hex(opcode) + ", not a Header");
        }
        Fields f(content);
        (void)f.str();
        (void)f.str();
        header = true;
      } else if (opcode == op::kMessageIndex && !pending.empty()) {
        Fields f(content);
        const std::uint16_t channel = f.u16();
        if (pending.erase(channel) > 0) {
          data.chunk_indexes.back().message_index_offsets[channel] = at;
        }
        if (pending.empty()) {
          settleIndex(end, crc);
        }
        at = end;
        continue;
      } else {
        settleIndex(at, crc_before);
        if (opcode == op::kDataEnd) {
          data_end = true;
          keep = at;
          keep_crc = crc_before;
          at = end;
          break;
        }
        if (opcode == op::kSchema) {
          addSchema(data, content);
        } else if (opcode == op::kChannel) {
          addChannel(data, content);
        } else if (opcode == op::kChunk) {
          McapDataSection::ChunkIndex entry;
          entry.offset = at;
          entry.length = end - at;
          McapDataSection::MessageIndex index;
          const std::vector<Message> messages = readChunk(data, content, entry, index);
          McapStatistics& stats = data.statistics;
          for (const Message& m : messages) {
            stats.message_start_time = stats.messages == 0 ? m.log_time : std::min(stats.message_start_time, m.log_time);
            stats.message_end_time = std::max(stats.message_end_time, m.log_time);
            ++stats.messages;
            ++stats.channel_messages[m.channel];
          }
          ++stats.chunks;
          data.chunk_indexes.push_back(std::move(entry));
          for (const auto& [channel, list] : index) {
            pending.insert(channel);
          }
          pending_index = std::move(index);
          index_start = end;
          if (visit) {
            for (const Message& m : messages) {
              visit(data, m.channel, m.log_time, m.publish_time, m.payload);
            }
          }
        } else if (opcode == op::kMessage || opcode == op::kAttachment || opcode == op::kMetadata) {
          throw fail(at, "a " + hex(opcode) + " record outside a chunk (McapWriter writes none)");
        } else if (opcode == op::kFooter) {
          throw fail(at, "a Footer without Data End");
        }
        // Other opcodes (Message Index of no pending chunk, reserved, user) are skipped.
      }
    } catch (const Malformed& m) {
      throw fail(at, m.what);
    }
    keep = end;
    keep_crc = crc;
    at = end;
  }
  if (!data_end && !pending.empty()) {
    // The chunk is complete but its Message Index records are not: rewrite them all.
    data.chunk_indexes.back().message_index_offsets.clear();
    data.chunk_indexes.back().message_index_length = 0;
    data.unindexed_chunk = std::move(pending_index);
  }
  data.bytes = header ? keep : 0;
  data.crc = header ? keep_crc : 0;
  scan.complete = data_end && endsInFooter(path, size);
  scan.dropped_bytes = size - data.bytes;
  return scan;
}

McapRecovery recoverMcap(const std::string& path) {
  McapRecovery out;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) {
    throw McapFormatError(path + ": cannot read the file (" + ec.message() + ")");
  }
  if (endsInFooter(path, size)) {
    out.scan.file_bytes = size;
    out.scan.complete = true;
    out.file_bytes = size;
    return out;
  }
  McapAppender a = appendMcap(path, McapWriterOptions{"", "mrnav-record", 1U << 20U});
  out.scan = a.scan;
  a.writer->close();
  a.file->close();
  if (!*a.file) {
    throw std::runtime_error(path + ": write failed while recovering");
  }
  out.rewritten = true;
  out.file_bytes = std::filesystem::file_size(path);
  return out;
}

McapAppender appendMcap(const std::string& path, McapWriterOptions options, const McapMessageVisitor& visit) {
  McapAppender a;
  if (std::filesystem::exists(path)) {
    a.scan = scanMcap(path, visit);
    std::error_code ec;
    std::filesystem::resize_file(path, a.scan.data.bytes, ec);
    if (ec) {
      throw std::runtime_error(path + ": cannot truncate the torn tail (" + ec.message() + ")");
    }
  }
  a.file = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::app);
  if (!*a.file) {
    throw std::runtime_error(path + ": cannot open the recording for writing");
  }
  a.writer = std::make_unique<McapWriter>(*a.file, a.scan.data, std::move(options));
  return a;
}

}  // namespace mrnav::recording
