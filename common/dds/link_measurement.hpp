#pragma once
/// Statistics of a link measurement (mrnav-linkcheck, docs/links.md): what arrived of a probe
/// stream, and the sampling distribution the model of Sec. 6.4.1.5 predicts for it. Pure C++.

#include <cstdint>
#include <string>
#include <vector>

namespace mrnav::dds {

/// One received probe, in arrival order.
struct ProbeArrival {
  std::uint64_t seq{0};  ///< global send order
  double delay_s{0.0};   ///< arrival wall time - send wall time [s]
};

/// Measured link behaviour.
struct LinkMeasurement {
  std::uint64_t sent{0};
  std::uint64_t received{0};    ///< distinct sequence numbers received
  std::uint64_t duplicates{0};  ///< repeated sequence numbers (not counted as received)
  /// Arrivals whose seq is lower than one that arrived before (overtaken messages).
  std::uint64_t reordered{0};
  double drop_rate{0.0};  ///< 1 - received / sent
  double delay_mean_s{0.0};
  double delay_p50_s{0.0};  ///< nearest-rank percentiles
  double delay_p99_s{0.0};
  double delay_min_s{0.0};
  double delay_max_s{0.0};
};

/// Summarises `arrivals` of a stream of `sent` probes.
[[nodiscard]] LinkMeasurement summarize(std::uint64_t sent,
                                        const std::vector<ProbeArrival>& arrivals);

/// Predicted value and standard deviation of each measured statistic.
struct LinkExpectation {
  double drop_rate{0.0};
  double drop_rate_sigma{0.0};
  double delay_mean_s{0.0};
  double delay_mean_sigma{0.0};
  double delay_p50_s{0.0};
  double delay_p50_sigma{0.0};
  double delay_p99_s{0.0};
  double delay_p99_sigma{0.0};
  /// Probability that DDS discards a delivered probe because a later probe of the same writer
  /// overtook it (a best-effort reader drops samples older than the newest it has seen from
  /// that writer); included in drop_rate.
  double overtaken_discard{0.0};
};

/// Prediction for `sent` probes over a link with drop probability `kappa` and mean delay
/// `delta_s`, when consecutive probes of one DDS writer are `writer_spacing_s` apart and
/// `received` of them arrived (delay statistics are over the received ones):
/// drop = kappa + (1 - kappa) * p_overtaken, p_overtaken ~= (1 - kappa) sum_k exp(-k s/delta)/2;
/// Exp(delta): mean delta, median delta ln 2, p99 delta ln 100, with the asymptotic standard
/// deviations delta/sqrt(n), delta/sqrt(n) and 9.95 delta/sqrt(n) of the sample mean and
/// quantiles. The drop-rate sigma is floored at 1/sent so that kappa = 0 tolerates a few
/// losses of the host itself.
[[nodiscard]] LinkExpectation expectMeasurement(double kappa, double delta_s, std::uint64_t sent,
                                                std::uint64_t received, double writer_spacing_s);

/// Compares a measurement with its expectation: |drop - E| <= k sigma; delay statistics within
/// [E - k sigma, E + k sigma + latency_allowance_s] (transport, DDS and scheduling latency only
/// ever add delay); at least one re-ordering when `expect_reordering`. Returns every failure.
[[nodiscard]] std::vector<std::string> checkMeasurement(const LinkMeasurement& measured,
                                                        const LinkExpectation& expected,
                                                        double k_sigma, double latency_allowance_s,
                                                        bool expect_reordering);

}  // namespace mrnav::dds
