#pragma once
/// Classification of raw RTPS datagrams into discovery (builtin endpoints) and user traffic,
/// so that the impaired transport can exempt discovery (docs/links.md). Pure C++.

#include <cstddef>
#include <cstdint>

namespace mrnav::dds {

/// What a datagram carries, decided from the first submessage that names a writer.
enum class TrafficKind {
  kDiscovery,  ///< builtin writer (SPDP, SEDP, WLP, type lookup) or no entity submessage at all
  kUser,       ///< user-defined writer (topic data, heartbeats, gaps, acknacks of user endpoints)
  kOpaque,     ///< not parsable RTPS, or protected by security: treated as user traffic
};
[[nodiscard]] const char* toString(TrafficKind k);

/// Walks the RTPS header (20 bytes) and the submessage headers of `data` (RTPS 2.x, both
/// endiannesses). Never reads outside [data, data + size).
[[nodiscard]] TrafficKind classifyDatagram(const std::uint8_t* data, std::size_t size);

}  // namespace mrnav::dds
