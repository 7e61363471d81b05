#pragma once
/// Subcommands of mrnav-experiment (run, validate, plot); main.cpp parses the command line.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrnav::tools {

/// Invalid input detected after parsing (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Arguments of `run`.
struct RunArgs {
  std::string scenario_file;           ///< scenario YAML
  std::optional<std::size_t> runs;     ///< N, default 1
  std::optional<std::uint64_t> seed;   ///< S, default the scenario's seed
  std::optional<std::string> planner;  ///< overrides planner.name
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied before loading
  std::optional<std::string> out_dir;  ///< default out/<scenario name>
  unsigned jobs{0};                    ///< 0 = hardware concurrency
  bool quiet{false};                   ///< no progress lines
  bool record_trajectories{true};      ///< write executed trajectories
  bool mcap{false};                    ///< write DIR/scene_<r>.mcap and scene_<r>.json per run
  double progress_interval_s{0.0};     ///< 0 = 1 s on a terminal, 10 s otherwise
};

/// Arguments of `validate`.
struct ValidateArgs {
  std::string scenario_file;           ///< scenario YAML
  std::optional<std::string> planner;  ///< overrides planner.name
  std::vector<std::string> overrides;  ///< --set KEY=VALUE, applied before loading
  std::optional<std::uint64_t> seed;   ///< seed of the world drawn with build_world
  bool build_world{false};  ///< also draw the maps and desired trajectories of the first run
};

/// Arguments of `plot`.
struct PlotArgs {
  std::string dir;                    ///< output directory of `run`
  std::size_t run{0};                 ///< run index K
  std::optional<std::string> output;  ///< default DIR/trajectories_run<K>.png
  std::string python;                 ///< default $MRNAV_PYTHON or python3
  std::string script;                 ///< default: the plot script of this source tree
};

/// Runs an experiment; returns the exit status (0 once it finished, whatever its metrics).
/// Throws core::ConfigError / UsageError for invalid input and std::exception on failures.
int runCommand(const RunArgs& args);
/// Loads a scenario and prints the effective configuration.
int validateCommand(const ValidateArgs& args);
/// Runs tools/plot/plot_trajectories.py on an output directory.
int plotCommand(const PlotArgs& args);

}  // namespace mrnav::tools
