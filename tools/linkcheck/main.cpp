/// mrnav-linkcheck: measures what a participant profile's link does to messages (drop rate,
/// delay mean / p50 / p99, re-ordering) by sending probes between two participants of this
/// process through real Fast DDS and its transports (docs/links.md).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dds/link_measurement.hpp"
#include "dds/participant.hpp"
#include "dds/profiles.hpp"
#include "dds/reader.hpp"
#include "dds/topics.hpp"
#include "dds/writer.hpp"

namespace {

using SteadyClock = std::chrono::steady_clock;
namespace dds = mrnav::dds;

struct Options {
  std::string profile_file;
  std::string participant_profile;
  std::string qos_file;
  std::uint64_t messages{1000};
  std::uint32_t writers{32};
  double interval_s{0.0};
  double spacing_factor{6.0};
  std::size_t payload_bytes{64};
  std::uint32_t domain{0};
  double match_timeout_s{30.0};
  bool json{false};
  double check_sigma{0.0};
  double latency_allowance_s{0.005};
};

std::int64_t wallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string onlyParticipantProfile(const std::string& file) {
  const dds::ProfileNames names = dds::listProfiles(file);
  if (names.participants.size() != 1) {
    throw dds::ProfileError(file + " declares " + std::to_string(names.participants.size()) +
                            " participant profiles: choose one with --participant");
  }
  return names.participants.front();
}

int run(const Options& opt) {
  const std::string qos_file =
      opt.qos_file.empty()
          ? (std::filesystem::path(opt.profile_file).parent_path() / "qos_classes.xml").string()
          : opt.qos_file;
  dds::loadProfileFile(qos_file);
  dds::loadProfileFile(opt.profile_file);
  const std::string participant_profile = opt.participant_profile.empty()
                                              ? onlyParticipantProfile(opt.profile_file)
                                              : opt.participant_profile;
  // The check measures the link: two participants of one process must talk through their
  // transports, not through Fast DDS's intra-process shortcut.
  dds::disableIntraprocessDelivery();

  const auto pid = static_cast<std::uint64_t>(::getpid());
  dds::ParticipantOptions writer_options;
  writer_options.domain_id = opt.domain;
  writer_options.name = "mrnav_linkcheck_sender";
  writer_options.seed_salt = 1;
  dds::ParticipantOptions reader_options = writer_options;
  reader_options.name = "mrnav_linkcheck_receiver";
  reader_options.seed_salt = 2;
  dds::Participant sender(participant_profile, writer_options);
  dds::Participant receiver(participant_profile, reader_options);

  const double kappa = sender.link() ? sender.link()->drop_probability : 0.0;
  const double delta = sender.link() ? sender.link()->delay_mean_s : 0.0;
  const double interval =
      opt.interval_s > 0.0
          ? opt.interval_s
          : std::max(0.001, opt.spacing_factor * delta / static_cast<double>(opt.writers));
  const double writer_spacing = interval * static_cast<double>(opt.writers);

  const std::string topic = std::string(dds::topics::kLinkProbe) + "/" + std::to_string(pid);
  dds::ReaderOptions reader_opts;
  reader_opts.queue_capacity = static_cast<std::size_t>(opt.messages) + 16;
  dds::Reader<mrnav::msgs::LinkProbe> reader(receiver, topic, dds::qos::kProbeReader, {},
                                             reader_opts);
  std::vector<std::unique_ptr<dds::Writer<mrnav::msgs::LinkProbe>>> writers;
  for (std::uint32_t w = 0; w < opt.writers; ++w) {
    writers.push_back(std::make_unique<dds::Writer<mrnav::msgs::LinkProbe>>(
        sender, topic, dds::qos::kProbeWriter));
  }
  const auto match_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(opt.match_timeout_s));
  if (!reader.waitForMatched(static_cast<std::int32_t>(opt.writers), match_timeout)) {
    std::cerr << "mrnav-linkcheck: writers and reader did not match within " << opt.match_timeout_s
              << " s\n";
    return 2;
  }
  for (const auto& w : writers) {
    if (!w->waitForMatched(1, match_timeout)) {
      std::cerr << "mrnav-linkcheck: a writer did not match the reader\n";
      return 2;
    }
  }

  std::vector<dds::ProbeArrival> arrivals;
  arrivals.reserve(static_cast<std::size_t>(opt.messages));
  std::atomic<bool> sending_done{false};
  std::atomic<SteadyClock::rep> last_send{0};
  const double drain_s = std::max(0.5, 12.0 * delta);
  std::thread receive([&] {
    for (;;) {
      reader.waitForData(std::chrono::milliseconds(20));
      const std::int64_t now_ns = wallNowNs();
      for (const mrnav::msgs::LinkProbe& p : reader.take()) {
        arrivals.push_back(
            dds::ProbeArrival{p.seq(), static_cast<double>(now_ns - p.send_wall_time_ns()) * 1e-9});
      }
      if (arrivals.size() >= opt.messages) {
        return;
      }
      if (sending_done.load()) {
        const SteadyClock::time_point last(SteadyClock::duration(last_send.load()));
        if (SteadyClock::now() - last > std::chrono::duration<double>(drain_s)) {
          return;
        }
      }
    }
  });

  mrnav::msgs::LinkProbe probe;
  probe.padding(std::vector<std::uint8_t>(opt.payload_bytes, 0xA5));
  const auto start = SteadyClock::now();
  for (std::uint64_t i = 0; i < opt.messages; ++i) {
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<SteadyClock::duration>(
                    std::chrono::duration<double>(interval * static_cast<double>(i))));
    const auto w = static_cast<std::uint32_t>(i % opt.writers);
    probe.seq(i);
    probe.writer_index(w);
    probe.send_wall_time_ns(wallNowNs());
    writers[w]->writeMessage(probe);
  }
  last_send.store(SteadyClock::now().time_since_epoch().count());
  sending_done.store(true);
  receive.join();

  const dds::LinkMeasurement m = dds::summarize(opt.messages, arrivals);
  const dds::LinkExpectation e =
      dds::expectMeasurement(kappa, delta, opt.messages, m.received, writer_spacing);
  const dds::LinkStatistics transport = sender.linkStatistics();
  std::vector<std::string> failures;
  if (opt.check_sigma > 0.0) {
    failures = dds::checkMeasurement(m, e, opt.check_sigma, opt.latency_allowance_s,
                                     delta >= 2.0 * interval);
  }

  if (opt.json) {
    nlohmann::json j;
    j["sent"] = m.sent;
    j["received"] = m.received;
    j["drop_rate"] = m.drop_rate;
    j["delay_mean_s"] = m.delay_mean_s;
    j["delay_p50_s"] = m.delay_p50_s;
    j["delay_p99_s"] = m.delay_p99_s;
    j["reordered"] = m.reordered;
    j["details"] = {{"profile_file", opt.profile_file},
                    {"participant_profile", participant_profile},
                    {"configured_drop_probability", kappa},
                    {"configured_delay_mean_s", delta},
                    {"seed", sender.link() ? sender.link()->seed : 0},
                    {"writers", opt.writers},
                    {"interval_s", interval},
                    {"duplicates", m.duplicates},
                    {"delay_min_s", m.delay_min_s},
                    {"delay_max_s", m.delay_max_s},
                    {"expected_drop_rate", e.drop_rate},
                    {"expected_drop_rate_sigma", e.drop_rate_sigma},
                    {"expected_delay_mean_s", e.delay_mean_s},
                    {"expected_delay_mean_sigma", e.delay_mean_sigma},
                    {"expected_delay_p50_s", e.delay_p50_s},
                    {"expected_delay_p99_s", e.delay_p99_s},
                    {"expected_overtaken_discard", e.overtaken_discard},
                    {"transport_messages", transport.datagrams},
                    {"transport_dropped", transport.dropped},
                    {"transport_delayed", transport.delayed},
                    {"transport_overflow", transport.overflow},
                    {"check_failures", failures}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "profile     " << opt.profile_file << " (participant profile "
              << participant_profile << ")\n"
              << "configured  kappa " << kappa << ", delta " << delta << " s; " << opt.writers
              << " writers, one probe every " << interval << " s\n"
              << "sent        " << m.sent << ", received " << m.received << ", duplicates "
              << m.duplicates << "\n"
              << "drop_rate   " << m.drop_rate << " (expected " << e.drop_rate << " +- "
              << e.drop_rate_sigma << ")\n"
              << "delay mean  " << m.delay_mean_s << " s (expected " << e.delay_mean_s << " +- "
              << e.delay_mean_sigma << ")\n"
              << "delay p50   " << m.delay_p50_s << " s (expected " << e.delay_p50_s << ")\n"
              << "delay p99   " << m.delay_p99_s << " s (expected " << e.delay_p99_s << ")\n"
              << "reordered   " << m.reordered << "\n"
              << "transport   messages " << transport.datagrams << ", dropped " << transport.dropped
              << ", delayed " << transport.delayed << ", overflow " << transport.overflow << "\n";
    for (const auto& f : failures) {
      std::cout << "CHECK FAILED " << f << "\n";
    }
  }
  return failures.empty() ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Options opt;
    CLI::App app{"Measure a link profile: drop rate, delay and re-ordering (docs/links.md)"};
    app.add_option("--profile", opt.profile_file, "XML file with the participant profile")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--participant", opt.participant_profile,
                   "participant profile name (default: the file's only one)");
    app.add_option("--qos", opt.qos_file,
                   "XML file with mrnav_probe_writer/reader (default: qos_classes.xml next to "
                   "--profile)");
    app.add_option("--messages", opt.messages, "probes to send")->check(CLI::Range(1, 10000000));
    app.add_option("--writers", opt.writers,
                   "probe writers used round-robin (a best-effort reader discards a probe "
                   "overtaken by a later one of the same writer)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--interval-s", opt.interval_s,
                   "time between probes [s] (default: spacing-factor * delta / writers, >= 1 ms)");
    app.add_option("--spacing-factor", opt.spacing_factor,
                   "spacing of one writer's probes in units of delta")
        ->check(CLI::Range(0.0, 1000.0));
    app.add_option("--payload-bytes", opt.payload_bytes, "padding per probe")
        ->check(CLI::Range(0, 60000));
    app.add_option("--domain", opt.domain, "DDS domain id")->check(CLI::Range(0, 232));
    app.add_option("--match-timeout-s", opt.match_timeout_s, "discovery timeout [s]");
    app.add_flag("--json", opt.json, "print one JSON object");
    app.add_option("--check-sigma", opt.check_sigma,
                   "exit 3 unless every statistic is within this many standard deviations of "
                   "the configured model (0 = no check)");
    app.add_option("--latency-allowance-s", opt.latency_allowance_s,
                   "one-sided allowance for transport/DDS/scheduling latency in the check [s]");
    CLI11_PARSE(app, argc, argv);
    return run(opt);
  } catch (const std::exception& e) {
    std::cerr << "mrnav-linkcheck: " << e.what() << "\n";
    return 1;
  }
}
