#pragma once
/// Helpers for the in-process DDS integration tests: per-process domain and topic names (ctest
/// runs tests in parallel processes), profile loading, polling.

#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/profiles.hpp"

namespace mrnav::dds::testing {

using namespace std::chrono_literals;

/// A domain derived from the process id, so that concurrent test processes rarely share one;
/// topics carry the pid as well, so sharing a domain causes no cross-talk.
inline std::uint32_t testDomain() { return 20 + static_cast<std::uint32_t>(::getpid() % 120); }

inline std::string uniqueTopic(const std::string& name) {
  return "mrnav_it/" + std::to_string(::getpid()) + "/" + name;
}

inline void loadProfiles() { loadProfileDirectory(MRNAV_QOS_DIR); }

inline ParticipantOptions options(const std::string& name, std::uint64_t salt = 0) {
  ParticipantOptions o;
  o.domain_id = testDomain();
  o.name = name;
  o.seed_salt = salt;
  return o;
}

/// Calls `done()` every 5 ms until it is true or `timeout` elapsed; returns its last value.
template <class F>
bool eventually(F&& done, std::chrono::milliseconds timeout = 20000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) {
      return false;
    }
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

/// Writes the raw `messages` in order, then polls `reader` until it has accepted or rejected every
/// one of them. Returns false when a write fails or the samples do not all arrive within 20 s;
/// the decoded accepted samples are appended to `accepted` in arrival order.
template <class ReaderT, class WriterT, class Msg>
bool sendAndAccount(WriterT& writer, ReaderT& reader, const std::vector<Msg>& messages,
                    std::vector<typename ReaderT::Sample>& accepted) {
  for (const Msg& m : messages) {
    if (!writer.writeMessage(m)) {
      return false;
    }
  }
  return eventually([&] {
    reader.waitForData(20ms);
    for (auto& s : reader.take()) {
      accepted.push_back(std::move(s));
    }
    const auto st = reader.statistics();
    return st.accepted + st.rejections.total() >= messages.size();
  });
}

}  // namespace mrnav::dds::testing
