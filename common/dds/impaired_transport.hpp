#pragma once
/// Link impairment below DDS (docs/links.md): a Fast DDS chaining transport over UDP that drops
/// each outgoing RTPS message (one datagram, with all its destination locators) with
/// probability kappa and sends the others after an Exp(mean delta) delay from a scheduler
/// thread, so that re-ordering arises from the random delays (Sec. 6.4.1.5). Only the sending
/// side is impaired: a participant's profile describes the link its own messages travel on.

#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <memory>

#include "dds/link_model.hpp"

namespace mrnav::dds {

/// Descriptor of the impaired transport; wraps a UDPv4/UDPv6 descriptor (the "low level"),
/// which keeps every UDP setting of the profile (buffers, whitelist, maxInitialPeersRange).
class ImpairedTransportDescriptor final
    : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
 public:
  /// `counters` is shared with the participant wrapper so that statistics outlive the transport.
  ImpairedTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      LinkModel model, std::shared_ptr<LinkCounters> counters);

  /// Called by Fast DDS once per participant; the transport owns its delay-line thread.
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  [[nodiscard]] const LinkModel& model() const { return model_; }
  [[nodiscard]] const std::shared_ptr<LinkCounters>& counters() const { return counters_; }

 private:
  LinkModel model_;
  std::shared_ptr<LinkCounters> counters_;
};

}  // namespace mrnav::dds
