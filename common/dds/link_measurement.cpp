#include "dds/link_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_set>

namespace mrnav::dds {
namespace {

double nearestRank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) {
    return 0.0;
  }
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(rank, 1)) - 1];
}

void within(std::vector<std::string>& failures, const char* name, double value, double expected,
            double sigma, double k, double upper_allowance) {
  const double lo = expected - k * sigma;
  const double hi = expected + k * sigma + upper_allowance;
  if (!(value >= lo && value <= hi)) {
    std::ostringstream s;
    s << name << " = " << value << " outside [" << lo << ", " << hi << "] (expected " << expected
      << ", sigma " << sigma << ")";
    failures.push_back(s.str());
  }
}

}  // namespace

LinkMeasurement summarize(std::uint64_t sent, const std::vector<ProbeArrival>& arrivals) {
  LinkMeasurement m;
  m.sent = sent;
  std::unordered_set<std::uint64_t> seen;
  std::vector<double> delays;
  delays.reserve(arrivals.size());
  bool any = false;
  std::uint64_t max_seq = 0;
  for (const ProbeArrival& a : arrivals) {
    if (!seen.insert(a.seq).second) {
      ++m.duplicates;
      continue;
    }
    if (any && a.seq < max_seq) {
      ++m.reordered;
    }
    max_seq = any ? std::max(max_seq, a.seq) : a.seq;
    any = true;
    delays.push_back(a.delay_s);
  }
  m.received = delays.size();
  m.drop_rate = sent == 0 ? 0.0 : 1.0 - static_cast<double>(m.received) / static_cast<double>(sent);
  if (!delays.empty()) {
    double sum = 0.0;
    for (const double d : delays) {
      sum += d;
    }
    m.delay_mean_s = sum / static_cast<double>(delays.size());
    std::sort(delays.begin(), delays.end());
    m.delay_p50_s = nearestRank(delays, 0.50);
    m.delay_p99_s = nearestRank(delays, 0.99);
    m.delay_min_s = delays.front();
    m.delay_max_s = delays.back();
  }
  return m;
}

LinkExpectation expectMeasurement(double kappa, double delta_s, std::uint64_t sent,
                                  std::uint64_t received, double writer_spacing_s) {
  LinkExpectation e;
  if (delta_s > 0.0 && writer_spacing_s > 0.0) {
    // P(a later probe k positions behind on the same writer arrives first) = exp(-k s/delta)/2
    // for i.i.d. exponential delays; union bound over k, geometric series.
    const double r = std::exp(-writer_spacing_s / delta_s);
    e.overtaken_discard = std::min(1.0, (1.0 - kappa) * 0.5 * r / (1.0 - r));
  }
  const double n_sent = static_cast<double>(std::max<std::uint64_t>(sent, 1));
  e.drop_rate = kappa + (1.0 - kappa) * e.overtaken_discard;
  e.drop_rate_sigma = std::sqrt(std::max(e.drop_rate * (1.0 - e.drop_rate), 1.0 / n_sent) / n_sent);
  const double n = static_cast<double>(std::max<std::uint64_t>(received, 1));
  e.delay_mean_s = delta_s;
  e.delay_mean_sigma = delta_s / std::sqrt(n);
  e.delay_p50_s = delta_s * std::log(2.0);
  e.delay_p50_sigma = delta_s / std::sqrt(n);
  e.delay_p99_s = delta_s * std::log(100.0);
  e.delay_p99_sigma = std::sqrt(0.99 * 0.01) / 0.01 * delta_s / std::sqrt(n);
  return e;
}

std::vector<std::string> checkMeasurement(const LinkMeasurement& measured,
                                          const LinkExpectation& expected, double k_sigma,
                                          double latency_allowance_s, bool expect_reordering) {
  std::vector<std::string> failures;
  within(failures, "drop_rate", measured.drop_rate, expected.drop_rate, expected.drop_rate_sigma,
         k_sigma, 0.0);
  if (measured.received == 0) {
    failures.emplace_back("no probe arrived");
    return failures;
  }
  within(failures, "delay_mean_s", measured.delay_mean_s, expected.delay_mean_s,
         expected.delay_mean_sigma, k_sigma, latency_allowance_s);
  within(failures, "delay_p50_s", measured.delay_p50_s, expected.delay_p50_s,
         expected.delay_p50_sigma, k_sigma, latency_allowance_s);
  within(failures, "delay_p99_s", measured.delay_p99_s, expected.delay_p99_s,
         expected.delay_p99_sigma, k_sigma, latency_allowance_s);
  if (expect_reordering && measured.reordered == 0) {
    failures.emplace_back("reordered = 0, but the delays are long enough to re-order probes");
  }
  return failures;
}

}  // namespace mrnav::dds
