// mrnav-experiment: the deterministic batch lab's command line (docs/lab.md).

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "core/config.hpp"
#include "planning/registry.hpp"

namespace {

/// Accepts decimal integers >= 1 and says so in its message.
const CLI::Validator kPositiveInteger(
    [](std::string& input) -> std::string {
      const bool digits =
          !input.empty() && input.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || input.find_first_not_of('0') == std::string::npos) {
        return "must be a positive integer, got '" + input + "'";
      }
      return "";
    },
    "POSITIVE");

std::string oneLine(const mrnav::core::ConfigError& e) {
  std::string text;
  for (const std::string& v : e.violations()) {
    text += (text.empty() ? "" : "; ") + v;
  }
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"MRNAV batch lab: synchronized multi-robot simulations and their metrics"};
  app.require_subcommand(1);

  mrnav::tools::RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "run an experiment and write DIR/summary.json");
  run_cmd->add_option("scenario", run.scenario_file, "scenario YAML file")->required();
  run_cmd->add_option("--runs", run.runs, "number of runs N (run r uses seed S + r)")
      ->check(kPositiveInteger);
  run_cmd->add_option("--seed", run.seed, "base seed S (default: the scenario's seed)");
  run_cmd->add_option("--planner", run.planner, "override planner.name (" + mrnav::planning::plannerNameList() + ")");
  run_cmd->add_option("--set", run.overrides,
                      "KEY=VALUE: set a scenario key before loading, e.g. "
                      "planner.rlss.braking_reserve=false (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "output directory (default: out/<scenario name>)");
  run_cmd->add_option("--jobs", run.jobs, "worker threads (default: hardware concurrency)")
      ->check(kPositiveInteger);
  run_cmd->add_flag("--quiet", run.quiet, "no progress lines on stderr");
  run_cmd->add_flag("!--no-trajectories", run.record_trajectories,
                    "do not record executed trajectories");
  run_cmd
      ->add_option("--progress-interval", run.progress_interval_s, "seconds between progress lines")
      ->check(CLI::NonNegativeNumber);

  mrnav::tools::ValidateArgs validate;
  CLI::App* validate_cmd =
      app.add_subcommand("validate", "load a scenario and print its effective configuration");
  validate_cmd->add_option("scenario", validate.scenario_file, "scenario YAML file")->required();
  validate_cmd->add_option("--planner", validate.planner, "override planner.name (" + mrnav::planning::plannerNameList() + ")");
  validate_cmd->add_option("--set", validate.overrides,
                           "KEY=VALUE: set a scenario key before loading (repeatable)");
  validate_cmd->add_option("--seed", validate.seed, "seed used with --world");
  validate_cmd->add_flag("--world", validate.build_world,
                         "also draw the first run's maps and desired trajectories");

  mrnav::tools::PlotArgs plot;
  CLI::App* plot_cmd =
      app.add_subcommand("plot", "plot executed trajectories of an output directory");
  plot_cmd->add_option("dir", plot.dir, "output directory of `run`")->required();
  plot_cmd->add_option("--run", plot.run, "run index K");
  plot_cmd->add_option("-o,--output", plot.output,
                       "PNG file (default: DIR/trajectories_run<K>.png)");
  plot_cmd->add_option("--python", plot.python,
                       "Python interpreter with matplotlib (default: $MRNAV_PYTHON or python3)");
  plot_cmd->add_option("--script", plot.script,
                       "plot script (default: tools/plot/plot_trajectories.py)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      return app.exit(e);
    }
    std::cerr << "mrnav-experiment: " << e.what() << " (see --help)\n";
    return 2;
  }

  try {
    if (*run_cmd) {
      return mrnav::tools::runCommand(run);
    }
    if (*validate_cmd) {
      return mrnav::tools::validateCommand(validate);
    }
    return mrnav::tools::plotCommand(plot);
  } catch (const mrnav::core::ConfigError& e) {
    std::cerr << "mrnav-experiment: invalid input: " << oneLine(e) << "\n";
    return 2;
  } catch (const mrnav::tools::UsageError& e) {
    std::cerr << "mrnav-experiment: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mrnav-experiment: error: " << e.what() << "\n";
    return 1;
  }
}
