#pragma once
/// DomainParticipant factory driven by named XML profiles (deploy/qos/). A profile that carries
/// `mrnav.link.*` properties gets the impaired UDP transport installed below DDS (docs/links.md);
/// any other profile is created as written. A participant with a security identity directory
/// runs Fast DDS's builtin security plugins with those credentials (docs/security.md).

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "dds/link_model.hpp"
#include "dds/profiles.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}  // namespace eprosima::fastdds::dds

namespace mrnav::dds {

namespace detail {
class ParticipantState;
}  // namespace detail

/// A DDS entity that could not be created (after its profile was found and accepted).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Turns Fast DDS intra-process delivery off for the whole process (a library setting in 2.9),
/// so that participants of one process talk through their transports. Affects endpoints that
/// match afterwards; impaired participants call it themselves.
void disableIntraprocessDelivery();

/// Per-process choices that are not QoS (QoS lives in the profile).
struct ParticipantOptions {
  std::uint32_t domain_id{0};  ///< DDS domain, in [0, 232] (UDP port arithmetic)
  std::string name;            ///< participant name; empty keeps the profile's <name>
  /// Mixed into mrnav.link.seed, e.g. the robot id, so that several participants created from
  /// one impaired profile draw independent loss/delay streams.
  std::uint64_t seed_salt{0};
  /// DDS Security identity directory (deploy/security/make-team.sh layout, security.hpp); empty
  /// = no DDS security. Checked before creation (loadSecurityIdentity).
  std::string security_dir;
  /// Partition of everything this participant publishes ("robot_<id>" for a robot's processes,
  /// robotPartition); empty = the default partition. A participant with a publish partition or
  /// a security identity subscribes to the default partition and every robot's ("robot_*").
  std::string publish_partition;
};

/// RAII DomainParticipant with one publisher and one subscriber. Identity type. Readers and
/// writers keep the participant's state alive, so destruction order does not matter.
///
/// For an impaired profile (any `mrnav.link.*` property) the constructor requires
/// `useBuiltinTransports=false` and only UDPv4/UDPv6 user transports (throws ProfileError
/// otherwise: shared memory would bypass the impairment), wraps each UDP transport in an
/// ImpairedTransportDescriptor, forces data sharing off on every reader and writer it creates,
/// and turns intra-process delivery off for the whole process (both bypass the wire). A secure
/// participant also forces data sharing off (it would bypass the crypto plugin).
class Participant {
 public:
  /// `profile` must be loaded (loadProfileFile). Throws ProfileError (unknown profile, invalid
  /// link properties, unusable transports) or DdsError (creation failed).
  explicit Participant(const std::string& profile, const ParticipantOptions& options = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] const std::string& profile() const;
  [[nodiscard]] std::uint32_t domainId() const;
  /// The effective link model (seed already salted); nullopt for a clean link.
  [[nodiscard]] const std::optional<LinkModel>& link() const;
  [[nodiscard]] bool impaired() const { return link().has_value(); }
  /// True when the participant runs DDS Security.
  [[nodiscard]] bool secure() const;
  /// Counters of the impaired transport (all zero for a clean link).
  [[nodiscard]] LinkStatistics linkStatistics() const;
  /// The underlying Fast DDS participant (for code inside mrnav::dds and tests).
  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* native() const;
  [[nodiscard]] const std::shared_ptr<detail::ParticipantState>& state() const { return state_; }

 private:
  std::shared_ptr<detail::ParticipantState> state_;
};

}  // namespace mrnav::dds
