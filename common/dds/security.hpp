#pragma once
/// DDS Security credentials of one process (docs/security.md): the files Fast DDS's builtin
/// plugins read (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC), checked before the
/// participant is created so that a missing, malformed or tampered file stops the process with
/// a message naming the file, its property key and the reason (ProfileError, exit code 2).

#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace mrnav::dds {

/// Fast DDS 2.9 security property names (participant PropertyPolicy).
namespace security_property {
inline constexpr const char* kAuthPlugin = "dds.sec.auth.plugin";
inline constexpr const char* kIdentityCa = "dds.sec.auth.builtin.PKI-DH.identity_ca";
inline constexpr const char* kIdentityCertificate = "dds.sec.auth.builtin.PKI-DH.identity_certificate";
inline constexpr const char* kPrivateKey = "dds.sec.auth.builtin.PKI-DH.private_key";
inline constexpr const char* kAccessPlugin = "dds.sec.access.plugin";
inline constexpr const char* kPermissionsCa = "dds.sec.access.builtin.Access-Permissions.permissions_ca";
inline constexpr const char* kGovernance = "dds.sec.access.builtin.Access-Permissions.governance";
inline constexpr const char* kPermissions = "dds.sec.access.builtin.Access-Permissions.permissions";
inline constexpr const char* kCryptoPlugin = "dds.sec.crypto.plugin";
}  // namespace security_property

/// The partition a robot's processes publish in on a secure stack: "robot_<id>".
[[nodiscard]] std::string robotPartition(RobotId robot);
/// The partitions every secure reader subscribes to: the default one and every robot's.
[[nodiscard]] std::vector<std::string> subscriberPartitions();
/// The robot of a partition name "robot_<id>", or false.
[[nodiscard]] bool parseRobotPartition(const std::string& partition, RobotId& robot);

/// One process's credentials, as laid out by deploy/security/make-team.sh in an identity
/// directory: identity_ca.pem, cert.pem, key.pem, permissions_ca.pem, governance.p7s,
/// permissions.p7s.
struct SecurityIdentity {
  std::string directory;
  std::string identity_ca;     ///< PEM certificate of the identity CA
  std::string certificate;     ///< PEM certificate of this process, issued by the identity CA
  std::string private_key;     ///< PEM private key of the certificate
  std::string permissions_ca;  ///< PEM certificate that signs governance and permissions
  std::string governance;      ///< S/MIME-signed governance document
  std::string permissions;     ///< S/MIME-signed permissions document
  std::string subject;         ///< the certificate's subject, RFC 2253

  /// The Fast DDS participant properties that enable the builtin plugins with these files.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> properties() const;
};

/// Reads and checks an identity directory: every file present and parseable, the certificate
/// issued by the identity CA and valid now, the key belonging to the certificate, governance
/// and permissions signed by the permissions CA (a modified byte breaks the signature), and the
/// permissions granting something to the certificate's subject. Throws ProfileError naming the
/// file, the security property it feeds and the reason.
[[nodiscard]] SecurityIdentity loadSecurityIdentity(const std::string& directory);

}  // namespace mrnav::dds
