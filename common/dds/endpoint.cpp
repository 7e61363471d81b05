#include "dds/endpoint.hpp"

#include <atomic>
#include <deque>
#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <utility>

#include "dds/detail/participant_state.hpp"

namespace mrnav::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

}  // namespace

void Notifier::notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
  }
  cv_.notify_all();
}

bool Notifier::waitFor(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool notified = cv_.wait_for(lock, timeout, [this] { return generation_ != seen_; });
  seen_ = generation_;
  return notified;
}

struct ReaderCore::Impl final : public fdds::DataReaderListener {
  std::shared_ptr<detail::ParticipantState> participant;
  fdds::TypeSupport type;
  std::string topic_name;
  ReaderOptions options;
  fdds::DataReader* reader{nullptr};

  mutable std::mutex mutex;
  std::condition_variable cv;
  struct Queued {
    std::shared_ptr<void> sample;
    std::optional<RobotId> writer_robot;
  };
  std::deque<Queued> queue;
  std::int32_t matched{0};
  std::uint64_t samples{0};
  std::uint64_t overflow{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> incompatible{0};
  std::atomic<std::uint64_t> lost{0};
  std::atomic<std::uint64_t> rejected{0};

  void on_data_available(fdds::DataReader* r) override {
    bool any = false;
    for (;;) {
      void* data = type.create_data();
      fdds::SampleInfo info;
      if (r->take_next_sample(data, &info) != ReturnCode::RETCODE_OK) {
        type.delete_data(data);
        break;
      }
      if (!info.valid_data) {
        type.delete_data(data);
        continue;
      }
      std::shared_ptr<void> sample(data, [owner = type](void* p) mutable { owner.delete_data(p); });
      const std::optional<RobotId> writer_robot =
          participant->security
              ? participant->writer_partitions.robotOf(info.sample_identity.writer_guid())
              : std::nullopt;
      std::lock_guard<std::mutex> lock(mutex);
      if (queue.size() >= options.queue_capacity) {
        queue.pop_front();
        ++overflow;
      }
      queue.push_back({std::move(sample), writer_robot});
      ++samples;
      any = true;
    }
    if (any) {
      cv.notify_all();
      if (options.notifier) {
        options.notifier->notify();
      }
    }
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& info) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      matched = info.current_count;
    }
    cv.notify_all();
  }

  void on_requested_deadline_missed(
      fdds::DataReader*, const eprosima::fastrtps::RequestedDeadlineMissedStatus& s) override {
    deadline_missed.store(static_cast<std::uint64_t>(s.total_count));
  }

  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override {
    incompatible.store(static_cast<std::uint64_t>(s.total_count));
  }

  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    lost.store(static_cast<std::uint64_t>(s.total_count));
  }

  void on_sample_rejected(fdds::DataReader*,
                          const eprosima::fastrtps::SampleRejectedStatus& s) override {
    rejected.store(static_cast<std::uint64_t>(s.total_count));
  }
};

ReaderCore::ReaderCore(const Participant& participant, const std::string& topic,
                       const std::string& reader_profile, fdds::TopicDataType* (*create_type)(),
                       ReaderOptions options)
    : impl_(std::make_shared<Impl>()) {
  impl_->participant = participant.state();
  impl_->type = fdds::TypeSupport(create_type());
  impl_->topic_name = topic;
  impl_->options = std::move(options);
  if (impl_->options.queue_capacity == 0) {
    impl_->options.queue_capacity = 1;
  }
  fdds::Topic* t = impl_->participant->topic(topic, impl_->type);
  impl_->reader = impl_->participant->createReader(t, reader_profile, impl_.get());
}

ReaderCore::~ReaderCore() { impl_->participant->deleteReader(impl_->reader); }

std::size_t ReaderCore::drain(
    const std::function<void(const void*, std::optional<RobotId>)>& consume) {
  std::deque<Impl::Queued> batch;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    batch.swap(impl_->queue);
  }
  for (const auto& queued : batch) {
    consume(queued.sample.get(), queued.writer_robot);
  }
  return batch.size();
}

bool ReaderCore::waitForData(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout, [this] { return !impl_->queue.empty(); });
}

bool ReaderCore::waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout, [&] { return impl_->matched >= count; });
}

EndpointStatus ReaderCore::status() const {
  EndpointStatus s;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    s.matched = impl_->matched;
    s.samples = impl_->samples;
    s.queue_overflow = impl_->overflow;
  }
  s.deadline_missed = impl_->deadline_missed.load();
  s.incompatible_qos = impl_->incompatible.load();
  s.samples_lost = impl_->lost.load();
  s.samples_rejected = impl_->rejected.load();
  return s;
}

const std::string& ReaderCore::topic() const { return impl_->topic_name; }

struct WriterCore::Impl final : public fdds::DataWriterListener {
  std::shared_ptr<detail::ParticipantState> participant;
  fdds::TypeSupport type;
  std::string topic_name;
  fdds::DataWriter* writer{nullptr};

  mutable std::mutex mutex;
  std::condition_variable cv;
  std::int32_t matched{0};
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> incompatible{0};

  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& info) override {
    {
      std::lock_guard<std::mutex> lock(mutex);
      matched = info.current_count;
    }
    cv.notify_all();
  }

  void on_offered_deadline_missed(fdds::DataWriter*,
                                  const fdds::OfferedDeadlineMissedStatus& s) override {
    deadline_missed.store(static_cast<std::uint64_t>(s.total_count));
  }

  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus& s) override {
    incompatible.store(static_cast<std::uint64_t>(s.total_count));
  }
};

WriterCore::WriterCore(const Participant& participant, const std::string& topic,
                       const std::string& writer_profile, fdds::TopicDataType* (*create_type)())
    : impl_(std::make_shared<Impl>()) {
  impl_->participant = participant.state();
  impl_->type = fdds::TypeSupport(create_type());
  impl_->topic_name = topic;
  fdds::Topic* t = impl_->participant->topic(topic, impl_->type);
  impl_->writer = impl_->participant->createWriter(t, writer_profile, impl_.get());
}

WriterCore::~WriterCore() { impl_->participant->deleteWriter(impl_->writer); }

bool WriterCore::write(const void* message) {
  // DataWriter::write takes a non-const pointer but only reads the sample.
  const bool ok = impl_->writer->write(const_cast<void*>(message));
  if (ok) {
    impl_->written.fetch_add(1, std::memory_order_relaxed);
  }
  return ok;
}

bool WriterCore::waitForMatched(std::int32_t count, std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->cv.wait_for(lock, timeout, [&] { return impl_->matched >= count; });
}

EndpointStatus WriterCore::status() const {
  EndpointStatus s;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    s.matched = impl_->matched;
  }
  s.samples = impl_->written.load();
  s.deadline_missed = impl_->deadline_missed.load();
  s.incompatible_qos = impl_->incompatible.load();
  return s;
}

const std::string& WriterCore::topic() const { return impl_->topic_name; }

}  // namespace mrnav::dds
