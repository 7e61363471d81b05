#pragma once
/// Opt-in publication trace (`--trace FILE`): one JSON line per sample a process publishes on a
/// traced writer, {"topic", "robot", "seq", "wall_s"}, so that end-to-end latency can be computed
/// against a recording (tools/report, `latency` mode) from header.seq instead of clocks.

#include "core/types.hpp"
#include "dds/writer.hpp"

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

namespace mrnav::service_kit {

/// Appends trace lines to a file; disabled (no-op) when constructed with an empty path.
/// Identity type; not thread-safe.
class PublicationTrace {
 public:
  /// Throws std::runtime_error when the file cannot be opened.
  explicit PublicationTrace(const std::string& path);
  ~PublicationTrace();
  PublicationTrace(const PublicationTrace&) = delete;
  PublicationTrace& operator=(const PublicationTrace&) = delete;

  /// False when constructed without a file.
  [[nodiscard]] bool enabled() const { return out_ != nullptr; }
  /// Records that `seq` of the writer on `topic` for `robot` was published at `wall_s` [s].
  void record(const std::string& topic, RobotId robot, std::uint64_t seq, double wall_s);

 private:
  std::unique_ptr<std::ofstream> out_;
};

/// A dds::Writer that also writes every publication to a PublicationTrace. Identity type.
template <class Msg>
class TracedWriter {
 public:
  using Sample = typename dds::Writer<Msg>::Sample;

  /// Throws dds::ProfileError or dds::DdsError.
  TracedWriter(const dds::Participant& participant, const std::string& topic,
               const std::string& profile, PublicationTrace& trace)
      : writer_(participant, topic, profile), trace_(trace) {}

  /// Writes `sample`; header.seq is assigned by the writer and mirrored here.
  bool write(Sample sample);
  /// The underlying writer (status, matching).
  [[nodiscard]] const dds::Writer<Msg>& writer() const { return writer_; }
  /// The underlying writer (status, matching).
  [[nodiscard]] dds::Writer<Msg>& writer() { return writer_; }

 private:
  dds::Writer<Msg> writer_;
  PublicationTrace& trace_;
  std::uint64_t seq_{0};
};

/// POSIX wall time [s].
[[nodiscard]] double wallNow();

template <class Msg>
bool TracedWriter<Msg>::write(Sample sample) {
  const std::uint64_t seq = seq_++;
  const RobotId robot = sample.header.robot_id;
  const double wall = trace_.enabled() ? wallNow() : 0.0;
  const bool ok = writer_.write(std::move(sample));
  if (trace_.enabled() && ok) {
    trace_.record(writer_.topic(), robot, seq, wall);
  }
  return ok;
}

}  // namespace mrnav::service_kit
