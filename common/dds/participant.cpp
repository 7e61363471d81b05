#include "dds/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv6TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <map>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "dds/detail/participant_state.hpp"
#include "dds/impaired_transport.hpp"

namespace mrnav::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using ReturnCode = frtps::types::ReturnCode_t;

constexpr std::uint32_t kMaxDomainId = 232;

std::optional<LinkModel> linkFromProfile(const std::string& profile,
                                         const fdds::DomainParticipantQos& qos,
                                         std::uint64_t seed_salt) {
  std::map<std::string, std::string> properties;
  for (const auto& p : qos.properties().properties()) {
    properties[p.name()] = p.value();
  }
  try {
    return parseLinkModel(properties, seed_salt);
  } catch (const core::ConfigError& e) {
    throw ProfileError("participant profile '" + profile +
                       "' has invalid link properties: " + e.what());
  }
}

/// Replaces every UDP user transport by an impaired one; anything that would bypass the wire is
/// an error in the profile, not something to fix silently.
void installImpairment(const std::string& profile, fdds::DomainParticipantQos& qos,
                       const LinkModel& model, const std::shared_ptr<LinkCounters>& counters) {
  auto& transport = qos.transport();
  const std::string prefix = "participant profile '" + profile + "' requests an impaired link (" +
                             link_property::kPrefix + "*) but ";
  if (transport.use_builtin_transports) {
    throw ProfileError(prefix +
                       "uses the builtin transports, whose shared memory bypasses the "
                       "impairment: set <useBuiltinTransports>false</useBuiltinTransports> and "
                       "list a UDPv4 transport in <userTransports>");
  }
  if (transport.user_transports.empty()) {
    throw ProfileError(prefix + "declares no <userTransports>: list a UDPv4 transport");
  }
  std::vector<std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface>> wrapped;
  std::uint64_t index = 0;
  for (const auto& descriptor : transport.user_transports) {
    const bool udp =
        dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(descriptor.get()) !=
            nullptr ||
        dynamic_cast<const eprosima::fastdds::rtps::UDPv6TransportDescriptor*>(descriptor.get()) !=
            nullptr;
    if (!udp) {
      throw ProfileError(prefix +
                         "lists a non-UDP user transport (shared memory or TCP): only UDPv4 and "
                         "UDPv6 traffic can be impaired");
    }
    LinkModel m = model;
    if (index > 0) {
      m.seed = mixSeed(model.seed, index);
    }
    ++index;
    wrapped.push_back(std::make_shared<ImpairedTransportDescriptor>(descriptor, m, counters));
  }
  transport.user_transports = std::move(wrapped);
}

}  // namespace

void disableIntraprocessDelivery() {
  auto settings = frtps::xmlparser::XMLProfileManager::library_settings();
  if (settings.intraprocess_delivery != frtps::INTRAPROCESS_OFF) {
    settings.intraprocess_delivery = frtps::INTRAPROCESS_OFF;
    frtps::xmlparser::XMLProfileManager::library_settings(settings);
  }
}

namespace detail {

void WriterPartitions::on_publisher_discovery(fdds::DomainParticipant* /*participant*/,
                                              frtps::rtps::WriterDiscoveryInfo&& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& guid = info.info.guid();
  if (info.status == frtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
    robots_.erase(guid);
    return;
  }
  // A writer in several partitions is bound to the first robot partition it names: its
  // permissions were checked for every one of them.
  for (const auto& name : info.info.m_qos.m_partition.names()) {
    RobotId robot{};
    if (parseRobotPartition(name, robot)) {
      robots_[guid] = robot;
      return;
    }
  }
  robots_.erase(guid);
}

std::optional<RobotId> WriterPartitions::robotOf(const frtps::rtps::GUID_t& writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writer.guidPrefix == own_prefix_) {
    return own_robot_;
  }
  const auto it = robots_.find(writer);
  return it == robots_.end() ? std::nullopt : std::optional<RobotId>(it->second);
}

void WriterPartitions::setOwn(const frtps::rtps::GuidPrefix_t& prefix, std::optional<RobotId> robot) {
  std::lock_guard<std::mutex> lock(mutex_);
  own_prefix_ = prefix;
  own_robot_ = robot;
}

ParticipantState::ParticipantState(const std::string& profile_name,
                                   const ParticipantOptions& options)
    : profile(profile_name), domain_id(options.domain_id) {
  if (options.domain_id > kMaxDomainId) {
    throw ProfileError("domain id " + std::to_string(options.domain_id) + " exceeds " +
                       std::to_string(kMaxDomainId));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile_name, qos) != ReturnCode::RETCODE_OK) {
    throw ProfileError("unknown participant profile '" + profile_name +
                       "' (load its file with loadProfileFile first)");
  }
  link = linkFromProfile(profile_name, qos, options.seed_salt);
  if (!options.name.empty()) {
    qos.name(options.name);
  }
  if (!options.security_dir.empty()) {
    security = loadSecurityIdentity(options.security_dir);
    for (const auto& [name, value] : security->properties()) {
      qos.properties().properties().emplace_back(name, value);
    }
  }
  if (link) {
    installImpairment(profile_name, qos, *link, counters);
    disableIntraprocessDelivery();
  }
  if (security) {
    participant = factory->create_participant(options.domain_id, qos, &writer_partitions,
                                              fdds::StatusMask::none());
  } else if (link || !options.name.empty()) {
    participant = factory->create_participant(options.domain_id, qos);
  } else {
    participant = factory->create_participant_with_profile(options.domain_id, profile_name);
  }
  if (participant == nullptr) {
    throw DdsError("Fast DDS could not create a participant from profile '" + profile_name +
                   "' on domain " + std::to_string(options.domain_id) +
                   (security ? " with the security identity '" + options.security_dir +
                                   "' (Fast DDS's SECURITY error above names the cause)"
                             : std::string()));
  }
  fdds::PublisherQos publisher_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos subscriber_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.publish_partition.empty()) {
    publisher_qos.partition().push_back(options.publish_partition.c_str());
  }
  if (security || !options.publish_partition.empty()) {
    for (const std::string& p : subscriberPartitions()) {
      subscriber_qos.partition().push_back(p.c_str());
    }
    RobotId own{};
    writer_partitions.setOwn(participant->guid().guidPrefix,
                             parseRobotPartition(options.publish_partition, own)
                                 ? std::optional<RobotId>(own)
                                 : std::nullopt);
  }
  publisher = participant->create_publisher(publisher_qos);
  subscriber = participant->create_subscriber(subscriber_qos);
  if (publisher == nullptr || subscriber == nullptr) {
    participant->delete_contained_entities();
    factory->delete_participant(participant);
    throw DdsError("Fast DDS could not create the publisher/subscriber of profile '" +
                   profile_name + "'");
  }
}

ParticipantState::~ParticipantState() {
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* ParticipantState::topic(const std::string& name, const fdds::TypeSupport& type) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = topics_.find(name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      throw DdsError("topic '" + name + "' already exists with type " +
                     it->second->get_type_name() + ", requested " + type.get_type_name());
    }
    return it->second;
  }
  if (participant->find_type(type.get_type_name()).get() == nullptr) {
    if (type.register_type(participant) != ReturnCode::RETCODE_OK) {
      throw DdsError("cannot register type " + type.get_type_name());
    }
  }
  fdds::Topic* t = participant->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw DdsError("cannot create topic '" + name + "'");
  }
  topics_.emplace(name, t);
  return t;
}

fdds::DataWriter* ParticipantState::createWriter(fdds::Topic* t, const std::string& writer_profile,
                                                 fdds::DataWriterListener* l) {
  fdds::DataWriterQos qos;
  if (publisher->get_datawriter_qos_from_profile(writer_profile, qos) != ReturnCode::RETCODE_OK) {
    throw ProfileError("unknown data_writer profile '" + writer_profile + "'");
  }
  fdds::DataWriter* w = nullptr;
  if (link || security) {
    qos.data_sharing().off();
    w = publisher->create_datawriter(t, qos, l, fdds::StatusMask::all());
  } else {
    w = publisher->create_datawriter_with_profile(t, writer_profile, l, fdds::StatusMask::all());
  }
  if (w == nullptr) {
    throw DdsError("cannot create a writer on '" + t->get_name() + "' with profile '" +
                   writer_profile + "' (inconsistent QoS?)");
  }
  return w;
}

fdds::DataReader* ParticipantState::createReader(fdds::Topic* t, const std::string& reader_profile,
                                                 fdds::DataReaderListener* l) {
  fdds::DataReaderQos qos;
  if (subscriber->get_datareader_qos_from_profile(reader_profile, qos) != ReturnCode::RETCODE_OK) {
    throw ProfileError("unknown data_reader profile '" + reader_profile + "'");
  }
  fdds::DataReader* r = nullptr;
  if (link || security) {
    qos.data_sharing().off();
    r = subscriber->create_datareader(t, qos, l, fdds::StatusMask::all());
  } else {
    r = subscriber->create_datareader_with_profile(t, reader_profile, l, fdds::StatusMask::all());
  }
  if (r == nullptr) {
    throw DdsError("cannot create a reader on '" + t->get_name() + "' with profile '" +
                   reader_profile + "' (inconsistent QoS?)");
  }
  return r;
}

void ParticipantState::deleteWriter(fdds::DataWriter* writer) {
  writer->set_listener(nullptr);
  publisher->delete_datawriter(writer);
}

void ParticipantState::deleteReader(fdds::DataReader* reader) {
  reader->set_listener(nullptr);
  reader->delete_contained_entities();
  subscriber->delete_datareader(reader);
}

}  // namespace detail

Participant::Participant(const std::string& profile, const ParticipantOptions& options)
    : state_(std::make_shared<detail::ParticipantState>(profile, options)) {}

Participant::~Participant() = default;

const std::string& Participant::profile() const { return state_->profile; }

std::uint32_t Participant::domainId() const { return state_->domain_id; }

const std::optional<LinkModel>& Participant::link() const { return state_->link; }

bool Participant::secure() const { return state_->security.has_value(); }

LinkStatistics Participant::linkStatistics() const { return state_->counters->snapshot(); }

eprosima::fastdds::dds::DomainParticipant* Participant::native() const {
  return state_->participant;
}

}  // namespace mrnav::dds
