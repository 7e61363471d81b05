#pragma once
/// Internal to mrnav::dds: the Fast DDS entities behind a Participant, shared by the
/// participant handle and by every reader and writer created on it.

#include <fastdds/dds/domain/DomainParticipant.hpp>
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

namespace mrnav::dds::detail {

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
  eprosima::fastdds::dds::DomainParticipant* participant{nullptr};
  eprosima::fastdds::dds::Publisher* publisher{nullptr};
  eprosima::fastdds::dds::Subscriber* subscriber{nullptr};

 private:
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace mrnav::dds::detail
