#include "dds/impaired_transport.hpp"

#include <fastdds/rtps/network/SenderResource.h>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fastdds/rtps/common/LocatorList.hpp>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "dds/rtps_classify.hpp"

namespace mrnav::dds {
namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using eprosima::fastrtps::rtps::SenderResource;
using SteadyClock = std::chrono::steady_clock;

/// Bound on how long a delayed datagram may block in the UDP send call.
constexpr auto kDelayedSendTimeout = std::chrono::milliseconds(100);

/// Datagrams waiting for their delivery instant, handed to `deliver` by one lazily started
/// thread in due-time order (ties in arrival order).
class DelayLine {
 public:
  enum class PushResult { kQueued, kFull, kStopped };
  using Deliver = std::function<void(const std::vector<octet>&, const rtps::LocatorList&)>;

  DelayLine(LinkCounters& counters, std::size_t capacity, Deliver deliver)
      : counters_(counters), capacity_(capacity), deliver_(std::move(deliver)) {}
  DelayLine(const DelayLine&) = delete;
  DelayLine& operator=(const DelayLine&) = delete;
  ~DelayLine() { stop(); }

  PushResult push(SteadyClock::time_point due, const octet* data, std::uint32_t size,
                  rtps::LocatorList destinations) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) {
        return PushResult::kStopped;
      }
      if (heap_.size() >= capacity_) {
        return PushResult::kFull;
      }
      heap_.push_back(Pending{due, next_order_++, std::vector<octet>(data, data + size),
                              std::move(destinations)});
      std::push_heap(heap_.begin(), heap_.end(), Later{});
      if (!thread_.joinable()) {
        thread_ = std::thread([this] { run(); });
      }
    }
    cv_.notify_one();
    return PushResult::kQueued;
  }

  /// Stops the thread and discards (and counts) what is still waiting; idempotent.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) {
      thread_.join();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.addDiscarded(heap_.size());
    heap_.clear();
  }

 private:
  struct Pending {
    SteadyClock::time_point due;
    std::uint64_t order{0};
    std::vector<octet> data;
    rtps::LocatorList destinations;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.due != b.due ? a.due > b.due : a.order > b.order;
    }
  };

  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (heap_.empty()) {
        cv_.wait(lock);
        continue;
      }
      const SteadyClock::time_point due = heap_.front().due;
      if (SteadyClock::now() < due) {
        cv_.wait_until(lock, due);
        continue;
      }
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      Pending p = std::move(heap_.back());
      heap_.pop_back();
      lock.unlock();
      deliver_(p.data, p.destinations);
      counters_.addSent();
      lock.lock();
    }
  }

  LinkCounters& counters_;
  const std::size_t capacity_;
  Deliver deliver_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Pending> heap_;
  std::uint64_t next_order_{0};
  bool stopping_{false};
  std::thread thread_;
};

class ImpairedTransport;

/// The one sender resource an impaired transport hands to its participant: every send goes
/// through the link model once, then out through all of the transport's UDP resources.
class ImpairedSenderResource final : public SenderResource {
 public:
  explicit ImpairedSenderResource(ImpairedTransport& transport);

  void add_locators_to_list(rtps::LocatorList& locators) const override;
  [[nodiscard]] bool belongsTo(const ImpairedTransport* transport) const {
    return transport == transport_;
  }

 private:
  ImpairedTransport* transport_;
};

class ImpairedTransport final : public rtps::ChainingTransport {
 public:
  explicit ImpairedTransport(const ImpairedTransportDescriptor& descriptor)
      : rtps::ChainingTransport(descriptor),
        configuration_(descriptor),
        impairment_(descriptor.model()),
        counters_(descriptor.counters()),
        delay_line_(*counters_, descriptor.model().max_pending,
                    [this](const std::vector<octet>& data, const rtps::LocatorList& destinations) {
                      sendLow(data.data(), static_cast<std::uint32_t>(data.size()), destinations,
                              SteadyClock::now() + kDelayedSendTimeout);
                    }) {}

  ~ImpairedTransport() override { delay_line_.stop(); }

  rtps::TransportDescriptorInterface* get_configuration() override { return &configuration_; }

  /// The UDP sender resources live in this transport's own list, so that UDP recognises and
  /// reuses them and registers every remote locator (Fast DDS's statistics module asserts on it
  /// at send time); the participant's list gets a single ImpairedSenderResource. Fast DDS sends
  /// each message through every resource of the list, so one wrapper per UDP resource would
  /// impair one message several times.
  bool OpenOutputChannel(rtps::SendResourceList& sender_resource_list,
                         const Locator_t& locator) override {
    if (!IsLocatorSupported(locator)) {
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(low_mutex_);
      if (!low_level_transport_->OpenOutputChannel(low_resources_, locator)) {
        return false;
      }
    }
    const bool wrapped = std::any_of(
        sender_resource_list.begin(), sender_resource_list.end(), [this](const auto& resource) {
          const auto* mine = dynamic_cast<const ImpairedSenderResource*>(resource.get());
          return mine != nullptr && mine->belongsTo(this);
        });
    if (!wrapped) {
      sender_resource_list.push_back(std::make_unique<ImpairedSenderResource>(*this));
    }
    return true;
  }

  bool send(SenderResource* low_sender_resource, const octet* send_buffer,
            std::uint32_t send_buffer_size, rtps::LocatorsIterator* destination_locators_begin,
            rtps::LocatorsIterator* destination_locators_end,
            const SteadyClock::time_point& timeout) override {
    std::lock_guard<std::mutex> lock(low_mutex_);
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }

  void receive(rtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
               std::uint32_t receive_buffer_size, const Locator_t& local_locator,
               const Locator_t& remote_locator) override {
    next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator,
                                  remote_locator);
  }

  void shutdown() override {
    delay_line_.stop();
    low_level_transport_->shutdown();
  }

  void addLocatorsToList(rtps::LocatorList& locators) {
    std::lock_guard<std::mutex> lock(low_mutex_);
    for (const auto& low : low_resources_) {
      low->add_locators_to_list(locators);
    }
  }

  /// The link model applied to one outgoing RTPS message: one decision for all its destination
  /// locators ("each message a robot broadcasts is dropped with probability kappa, and applied a
  /// delay ... if it is not dropped", Sec. 6.4.1.5). Per-locator decisions would turn the copies
  /// Fast DDS sends to each of a host's interfaces into a kappa^n loss.
  bool sendImpaired(const octet* data, std::uint32_t size, rtps::LocatorsIterator* begin,
                    rtps::LocatorsIterator* end, const SteadyClock::time_point& timeout) {
    rtps::LocatorList destinations;
    for (rtps::LocatorsIterator& it = *begin; it != *end; ++it) {
      if (IsLocatorSupported(*it)) {
        destinations.push_back(*it);
      }
    }
    if (destinations.empty()) {
      return true;
    }
    if (!impairment_.model().impair_discovery &&
        classifyDatagram(data, size) == TrafficKind::kDiscovery) {
      counters_->addPassedDiscovery();
      return sendLow(data, size, destinations, timeout);
    }
    counters_->addDatagram();
    LinkDecision decision;
    {
      std::lock_guard<std::mutex> lock(impairment_mutex_);
      decision = impairment_.next();
    }
    if (decision.drop) {
      counters_->addDropped();
      return true;
    }
    if (decision.delay_s > 0.0) {
      const auto due = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                std::chrono::duration<double>(decision.delay_s));
      switch (delay_line_.push(due, data, size, destinations)) {
        case DelayLine::PushResult::kQueued:
          counters_->addDelayed(decision.delay_s);
          return true;
        case DelayLine::PushResult::kFull:
          counters_->addOverflow();
          return true;
        case DelayLine::PushResult::kStopped:
          // The participant is shutting down: its last words go out without delay.
          break;
      }
    }
    counters_->addSent();
    return sendLow(data, size, destinations, timeout);
  }

 private:
  /// Sends through every UDP resource (each one sends to the destinations it serves).
  bool sendLow(const octet* data, std::uint32_t size, const rtps::LocatorList& destinations,
               const SteadyClock::time_point& timeout) {
    std::lock_guard<std::mutex> lock(low_mutex_);
    bool ok = true;
    for (const auto& low : low_resources_) {
      rtps::Locators first(destinations.begin());
      rtps::Locators last(destinations.end());
      ok = low->send(data, size, &first, &last, timeout) && ok;
    }
    return ok;
  }

  ImpairedTransportDescriptor configuration_;
  std::mutex impairment_mutex_;
  LinkImpairment impairment_;
  std::shared_ptr<LinkCounters> counters_;
  /// Serialises every use of the UDP resources: Fast DDS's own sends, the delay line's and
  /// OpenOutputChannel (UDP's statistics bookkeeping is not thread-safe).
  std::mutex low_mutex_;
  rtps::SendResourceList low_resources_;
  DelayLine delay_line_;
};

ImpairedSenderResource::ImpairedSenderResource(ImpairedTransport& transport)
    : SenderResource(transport.kind()), transport_(&transport) {
  clean_up = [] {};
  send_lambda_ = [this](const octet* data, std::uint32_t size, rtps::LocatorsIterator* begin,
                        rtps::LocatorsIterator* end, const SteadyClock::time_point& timeout) {
    return transport_->sendImpaired(data, size, begin, end, timeout);
  };
}

void ImpairedSenderResource::add_locators_to_list(rtps::LocatorList& locators) const {
  transport_->addLocatorsToList(locators);
}

}  // namespace

ImpairedTransportDescriptor::ImpairedTransportDescriptor(
    std::shared_ptr<rtps::TransportDescriptorInterface> low_level, LinkModel model,
    std::shared_ptr<LinkCounters> counters)
    : rtps::ChainingTransportDescriptor(std::move(low_level)),
      model_(model),
      counters_(counters ? std::move(counters) : std::make_shared<LinkCounters>()) {}

rtps::TransportInterface* ImpairedTransportDescriptor::create_transport() const {
  return new ImpairedTransport(*this);
}

}  // namespace mrnav::dds
