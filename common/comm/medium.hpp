#pragma once
/// A simulated best-effort broadcast medium on simulated time (the "signal medium" of Sec. 5.6.3,
/// Fig. 5.4): the batch lab's counterpart of an impaired DDS link (docs/links.md), with the same
/// semantics. Each member's broadcasts draw from that member's own LinkImpairment stream
/// (seed mixSeed(seed, member), as a DDS participant with salt = robot id); one decision per
/// broadcast: dropped for every receiver, or delivered to every other member after one delay.

#include "comm/link_impairment.hpp"

#include <cstdint>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

namespace mrnav::comm {

/// Counters of a SimulatedBroadcast.
struct MediumStats {
  std::uint64_t broadcasts{0};  ///< messages offered
  std::uint64_t dropped{0};     ///< dropped by the model (kappa)
  std::uint64_t deliveries{0};  ///< (message, receiver) pairs handed out by deliverUntil
  double delay_sum_s{0.0};      ///< sum of the drawn delays of the messages not dropped [s]
};

/// Broadcast medium between `members` members (indices 0..members-1) carrying `Message`s.
/// Deterministic for a seed: deliveries come out in due-time order, ties in broadcast order and
/// then by receiver index. Not thread-safe.
template <class Message>
class SimulatedBroadcast {
 public:
  struct Delivery {
    double time{0.0};         ///< when the message arrives [s]
    std::size_t sender{0};
    std::size_t receiver{0};
    Message message;
  };

  /// kappa in [0, 1], delta >= 0 [s]; throws std::invalid_argument otherwise.
  SimulatedBroadcast(std::size_t members, double drop_probability, double delay_mean_s,
                     std::uint64_t seed)
      : members_(members) {
    links_.reserve(members);
    for (std::size_t m = 0; m < members; ++m) {
      links_.emplace_back(drop_probability, delay_mean_s, mixSeed(seed, m));
    }
  }

  /// `sender` broadcasts `message` at `time` [s]; returns false when the medium dropped it.
  bool broadcast(double time, std::size_t sender, const Message& message) {
    if (sender >= members_) {
      throw std::out_of_range("SimulatedBroadcast::broadcast: unknown sender");
    }
    ++stats_.broadcasts;
    const LinkDecision d = links_[sender].next();
    if (d.drop) {
      ++stats_.dropped;
      return false;
    }
    stats_.delay_sum_s += d.delay_s;
    for (std::size_t r = 0; r < members_; ++r) {
      if (r != sender) {
        queue_.push(Pending{time + d.delay_s, sequence_, Delivery{time + d.delay_s, sender, r,
                                                                  message}});
      }
    }
    ++sequence_;
    return true;
  }

  /// Due time of the earliest pending delivery (+infinity when none) [s].
  [[nodiscard]] double nextDue() const {
    return queue_.empty() ? std::numeric_limits<double>::infinity() : queue_.top().due;
  }

  /// Appends every delivery due at or before `time` to `out`, in order.
  void deliverUntil(double time, std::vector<Delivery>& out) {
    while (!queue_.empty() && queue_.top().due <= time) {
      out.push_back(queue_.top().delivery);
      queue_.pop();
      ++stats_.deliveries;
    }
  }

  [[nodiscard]] std::size_t pending() const { return queue_.size(); }
  [[nodiscard]] const MediumStats& stats() const { return stats_; }

 private:
  struct Pending {
    double due{0.0};
    std::uint64_t sequence{0};
    Delivery delivery;
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      if (a.due != b.due) {
        return a.due > b.due;
      }
      if (a.sequence != b.sequence) {
        return a.sequence > b.sequence;
      }
      return a.delivery.receiver > b.delivery.receiver;
    }
  };

  std::size_t members_;
  std::vector<LinkImpairment> links_;
  std::priority_queue<Pending, std::vector<Pending>, Later> queue_;
  std::uint64_t sequence_{0};
  MediumStats stats_;
};

}  // namespace mrnav::comm
