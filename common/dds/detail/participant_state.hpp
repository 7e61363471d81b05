#pragma once
/// Internal to mrnav::dds: the Fast DDS entities behind a Participant, shared by the
/// participant handle and by every reader and writer created on it.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dds/link_model.hpp"
#include "dds/participant.hpp"
#include "dds/security.hpp"

namespace mrnav::dds::detail {

/// Remembers the partition robot of every discovered writer (secure participants), so that a
/// reader can refuse a sample about another robot than the one the writer's permissions cover.
class WriterPartitions final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  /// The robot of the writer's "robot_<id>" partition; nullopt for the default partition or an
  /// unknown writer.
  [[nodiscard]] std::optional<RobotId> robotOf(const eprosima::fastrtps::rtps::GUID_t& writer) const;
  /// The partition robot of this participant's own writers.
  void setOwn(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix, std::optional<RobotId> robot);

 private:
  mutable std::mutex mutex_;
  std::map<eprosima::fastrtps::rtps::GUID_t, RobotId> robots_;
  eprosima::fastrtps::rtps::GuidPrefix_t own_prefix_;
  std::optional<RobotId> own_robot_;
};

class ParticipantState {
 public:
  ParticipantState(const std::string& profile, const ParticipantOptions& options);
  ~ParticipantState();
  ParticipantState(const ParticipantState&) = delete;
  ParticipantState& operator=(const ParticipantState&) = delete;

  /// The topic `name` of the type `type` (registered on first use); throws DdsError when the
  /// name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       const eprosima::fastdds::dds::TypeSupport& type);
  /// Writer/reader from a data_writer/data_reader profile; data sharing forced off when the
  /// participant is impaired. Listener attached with every status. Throw ProfileError/DdsError.
  eprosima::fastdds::dds::DataWriter* createWriter(eprosima::fastdds::dds::Topic* topic,
                                                   const std::string& profile,
                                                   eprosima::fastdds::dds::DataWriterListener* l);
  eprosima::fastdds::dds::DataReader* createReader(eprosima::fastdds::dds::Topic* topic,
                                                   const std::string& profile,
                                                   eprosima::fastdds::dds::DataReaderListener* l);
  void deleteWriter(eprosima::fastdds::dds::DataWriter* writer);
  void deleteReader(eprosima::fastdds::dds::DataReader* reader);

  std::string profile;
  std::uint32_t domain_id{0};
  std::optional<LinkModel> link;
  std::shared_ptr<LinkCounters> counters{std::make_shared<LinkCounters>()};
  std::optional<SecurityIdentity> security;
  /// Discovered writers' partition robots; filled only on secure participants.
  WriterPartitions writer_partitions;
  eprosima::fastdds::dds::DomainParticipant* participant{nullptr};
  eprosima::fastdds::dds::Publisher* publisher{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber{nullptr};

 private:
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace mrnav::dds::detail
