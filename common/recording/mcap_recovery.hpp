#pragma once
/// Reading back and continuing MCAP files that McapWriter wrote, also when the writing process
/// was killed (docs/faults.md, "A restarted recorder"): such a file ends anywhere, possibly in the
/// middle of a record, and has no Data End, summary or footer. The scan reads its records from the
/// start up to the last complete one; a recovered or continued file keeps exactly those bytes and
/// gets the missing Message Index records, Data End, summary and footer.

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "recording/mcap_writer.hpp"

namespace mrnav::recording {

/// A file that is not an MCAP file McapWriter can continue; what() names the file and the reason.
class McapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a scan found.
struct McapScan {
  /// The data section up to its last complete record (bytes == 0: not even a complete Header).
  McapDataSection data;
  std::uint64_t file_bytes{0};
  /// The file ends in Data End, a summary and a footer followed by the magic: nothing to recover.
  bool complete{false};
  /// Bytes after the last complete data record that a continued or recovered file drops: a torn
  /// record, or (complete files) the old Data End, summary and footer.
  std::uint64_t dropped_bytes{0};
};

/// Receives each message of a complete chunk: its channel (data.channels[channel]), log time,
/// publish time and payload.
using McapMessageVisitor = std::function<void(const McapDataSection& data, std::uint16_t channel,
                                              McapTime log_time, McapTime publish_time, std::string_view payload)>;

/// Reads `path` from the start: the magic, a Header, then Schema, Channel, uncompressed Chunk and
/// Message Index records (what McapWriter writes; unknown opcodes are skipped as the spec says)
/// until Data End or the end of the file; a torn last record ends the data section before it, and
/// a chunk whose Message Index records are torn is kept with its index in `data.unindexed_chunk`.
/// Calls `visit` for every message of every complete chunk. A file that is empty or a prefix of
/// the magic scans as an empty data section. Throws McapFormatError naming `path` when the file
/// cannot be read, does not start with the MCAP magic and a Header, or holds a complete record
/// that is malformed (bad chunk CRC, compressed chunk, unknown schema or channel id, out-of-order
/// ids, a message, attachment or metadata record outside a chunk).
[[nodiscard]] McapScan scanMcap(const std::string& path, const McapMessageVisitor& visit = {});

/// What recoverMcap did.
struct McapRecovery {
  McapScan scan;
  /// False for a complete file (left untouched).
  bool rewritten{false};
  std::uint64_t file_bytes{0};  ///< after recovery
};

/// Makes a file a killed McapWriter left a valid MCAP file: keeps its complete records, drops the
/// torn tail and writes the missing Message Index records, Data End, summary and footer. A
/// complete file is left untouched. Throws McapFormatError (see scanMcap) or std::runtime_error
/// when the file cannot be rewritten.
McapRecovery recoverMcap(const std::string& path);

/// An MCAP file opened to be continued.
struct McapAppender {
  McapScan scan;
  std::unique_ptr<std::ofstream> file;
  std::unique_ptr<McapWriter> writer;
};

/// Opens `path` to continue it: scans it (scanMcap), truncates it after its last complete data
/// record (a complete file loses its old summary, rewritten at close()) and returns a writer that
/// appends to it with the file's schemas, channels, sequence numbers, chunk indexes and statistics.
/// A missing file is created. `visit` receives the messages kept (scanMcap). Throws
/// McapFormatError or std::runtime_error.
[[nodiscard]] McapAppender appendMcap(const std::string& path, McapWriterOptions options = McapWriterOptions(),
                                      const McapMessageVisitor& visit = {});

}  // namespace mrnav::recording
