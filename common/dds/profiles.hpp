#pragma once
/// Loading and listing of XML QoS profile files (deploy/qos/*.xml). QoS is never hard-coded:
/// code names profiles, files define them (architecture.md, "Processes and topics").

#include <stdexcept>
#include <string>
#include <vector>

namespace mrnav::dds {

/// A profile file that does not load, a profile name that does not exist, or a profile whose
/// content MRNAV cannot use (e.g. an impaired link with shared memory).
class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Profile names declared in one XML file, per entity kind, in document order.
struct ProfileNames {
  std::vector<std::string> participants;
  std::vector<std::string> publishers;
  std::vector<std::string> subscribers;
  std::vector<std::string> topics;
  std::vector<std::string> data_writers;
  std::vector<std::string> data_readers;
  std::vector<std::string> transports;  ///< transport_descriptor ids
};

/// Loads one profile file into the process-wide Fast DDS profile registry
/// (DomainParticipantFactory::load_XML_profiles_file). Loading the same path again is a no-op.
/// Throws ProfileError when Fast DDS rejects the file (one bad element rejects all of it).
void loadProfileFile(const std::string& path);

/// Loads every `*.xml` of `directory` in name order; returns the loaded paths.
/// Throws ProfileError on the first file that fails or when the directory has none.
std::vector<std::string> loadProfileDirectory(const std::string& directory);

/// Parses `path` (without loading it into Fast DDS) and lists its profile names.
/// Throws ProfileError when the file is not well-formed XML.
[[nodiscard]] ProfileNames listProfiles(const std::string& path);

}  // namespace mrnav::dds
