#pragma once
/// Experiment outputs: summary.json, per-robot and trajectory CSV files for plotting, and the
/// text table in the columns of Table 4.3 (docs/lab.md lists every file and key).

#include <cstdint>
#include <string>

#include "lab/experiment.hpp"
#include "scenario/scenario.hpp"

namespace mrnav::lab {

/// How the experiment was invoked (recorded in summary.json).
struct ReportContext {
  std::string scenario_file;  ///< as given on the command line
  std::uint64_t seed{0};      ///< base seed S
  unsigned jobs{1};           ///< threads used
};

/// summary.json as text (NaN values are written as null).
[[nodiscard]] std::string summaryJson(const scenario::Scenario& scenario,
                                      const ExperimentResult& result, const Summary& summary,
                                      const ReportContext& context);

/// Creates `dir` and writes summary.json, robots.csv, runs.csv, failures.csv, trajectories.csv,
/// desired.csv, obstacles.csv and scenario.yaml (the effective scenario). Throws std::runtime_error naming the
/// file on I/O failure.
void writeResults(const std::string& dir, const scenario::Scenario& scenario,
                  const ExperimentResult& result, const Summary& summary,
                  const ReportContext& context);

/// One-row text table in the columns of Table 4.3 (values of several runs as mean (std), fail
/// rate as in Table 4.2), followed by the Sec. 6.4.1.3 rates and planning-time percentiles.
[[nodiscard]] std::string formatTable(const scenario::Scenario& scenario, const Summary& summary);

/// "velocity", "acceleration", ... for continuity degree c (Table 4.3's Continuity column).
[[nodiscard]] std::string continuityLabel(int continuity);

}  // namespace mrnav::lab
