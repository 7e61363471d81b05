#include "commands.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <vector>

#include "lab/experiment.hpp"
#include "scenario/planner_setup.hpp"
#include "lab/report.hpp"
#include "scenario/desired.hpp"
#include "scenario/scenario.hpp"
#include "scenario/run_setup.hpp"

extern char** environ;

namespace mrnav::tools {
namespace {

/// Top-level scenario sections owned by other tools (the stack's launcher), kept verbatim so
/// that one scenario file drives both the stack and the batch lab.
const std::vector<std::string> kForeignSections{"stack"};

scenario::Scenario loadWithOverrides(const std::string& file,
                                     const std::optional<std::string>& planner,
                                     const std::optional<std::uint64_t>& seed,
                                     const std::vector<std::string>& overrides) {
  scenario::Scenario s = scenario::loadScenarioFile(file, kForeignSections, overrides);
  if (planner) {
    s.planner.name = planning::plannerEntry(*planner, "--planner").name;
  }
  if (seed) {
    s.seed = *seed;
  }
  scenario::validatePlannerSections(s);
  return s;
}

/// Constructs the chosen planner for robot 0 with a straight desired trajectory, so that a
/// planner rejecting the scenario's task (e.g. continuity vs. Bezier degree) is invalid input.
void preflight(const scenario::Scenario& s, const scenario::PlannerFactory& factory) {
  const std::vector<scenario::RobotEndpoints> ends = s.endpoints();
  if (ends.empty()) {
    throw UsageError("scenario has no robots");
  }
  planning::RobotTask task;
  task.shape = s.shapeAtOrigin();
  task.workspace = geometry::AlignedBox(s.workspace.min, s.workspace.max);
  task.desired =
      scenario::polylineTrajectory(Points{ends[0].start, ends[0].goal}, s.desiredSpeed());
  task.continuity = s.robots.continuity;
  task.max_derivative = s.robots.max_derivative;
  try {
    (void)factory(task);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("planner '") + s.planner.name +
                     "' rejects the scenario: " + e.what());
  }
}

std::string formatProgress(const lab::Progress& p) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << "mrnav-experiment: runs " << p.runs_done << "/"
      << p.runs_total << " done";
  if (p.runs_active > 0) {
    out << ", " << p.runs_active << " active (";
    for (std::size_t i = 0; i < p.active.size(); ++i) {
      if (i == 3) {
        out << ", ...";
        break;
      }
      out << (i == 0 ? "" : ", ") << "run " << p.active[i].first << " t=" << p.active[i].second
          << " s";
    }
    out << ")";
  }
  out << ", wall " << p.wall_time_s << " s";
  return out.str();
}

}  // namespace

int runCommand(const RunArgs& args) {
  const scenario::Scenario s = loadWithOverrides(args.scenario_file, args.planner, args.seed, args.overrides);
  const scenario::PlannerFactory factory = scenario::plannerFactory(s);
  preflight(s, factory);

  lab::ExperimentOptions options;
  options.runs = args.runs.value_or(1);
  options.seed = s.seed;
  options.jobs = args.jobs;
  options.run.record_trajectories = args.record_trajectories;
  const bool tty = isatty(fileno(stderr)) != 0;
  options.progress_interval_s =
      args.progress_interval_s > 0.0 ? args.progress_interval_s : (tty ? 1.0 : 10.0);
  if (!args.quiet) {
    std::size_t last_done = 0;
    options.on_progress = [tty, last_done](const lab::Progress& p) mutable {
      if (p.runs_done == p.runs_total && last_done == p.runs_total) {
        return;
      }
      const std::string line = formatProgress(p);
      if (tty) {
        std::cerr << "\r" << line << "\033[K" << (p.runs_done == p.runs_total ? "\n" : "")
                  << std::flush;
      } else if (p.runs_done != last_done || p.runs_done < p.runs_total) {
        std::cerr << line << "\n" << std::flush;
      }
      last_done = p.runs_done;
    };
  }
  const std::string out_dir = args.out_dir.value_or("out/" + s.name);
  if (!args.quiet) {
    std::cerr << "mrnav-experiment: " << s.name << ": " << options.runs << " run(s) of "
              << s.robotCount() << " robots with " << s.planner.name
              << ", seeds " << s.seed << ".." << s.seed + options.runs - 1 << "\n";
  }

  const lab::ExperimentResult result = lab::runExperiment(s, options, factory);
  const lab::Summary summary = lab::summarize(result);
  lab::ReportContext context;
  context.scenario_file = args.scenario_file;
  context.seed = s.seed;
  context.jobs = result.jobs;
  lab::writeResults(out_dir, s, result, summary, context);
  std::cout << lab::formatTable(s, summary) << std::flush;
  if (!args.quiet) {
    std::cerr << "mrnav-experiment: results in " << out_dir << "/summary.json\n";
  }
  return 0;
}

int validateCommand(const ValidateArgs& args) {
  const scenario::Scenario s = loadWithOverrides(args.scenario_file, args.planner, args.seed, args.overrides);
  preflight(s, scenario::plannerFactory(s));
  YAML::Node effective = scenario::scenarioToYaml(s);
  for (const std::string& name : planning::plannerNames()) {
    const YAML::Node given = s.planner.params(name);
    if (name == s.planner.name || (given.IsDefined() && !given.IsNull())) {
      effective["planner"][name] = scenario::describePlannerConfig(s, name);
    }
  }
  YAML::Emitter e;
  e << effective;
  std::cout << e.c_str() << "\n";
  if (args.build_world) {
    const scenario::RunSetup world = scenario::drawRun(s, s.seed);
    std::size_t fallbacks = 0;
    for (const scenario::RobotSetup& r : world.robots) {
      fallbacks += r.desired_fallback ? 1 : 0;
    }
    std::cout << "# world of seed " << s.seed << ": " << world.obstacles->size()
              << " obstacle boxes, prior map "
              << (world.prior_is_obstacles ? std::string("= obstacles")
                                           : std::to_string(world.prior->size()) + " boxes")
              << ", " << world.robots.size() << " robots, " << fallbacks
              << " desired-path fallbacks\n";
  }
  std::cerr << "mrnav-experiment: " << args.scenario_file << " is valid\n";
  return 0;
}

int plotCommand(const PlotArgs& args) {
  const char* env_python = std::getenv("MRNAV_PYTHON");
  const std::string python =
      !args.python.empty() ? args.python : (env_python != nullptr ? env_python : "python3");
  const std::string script = !args.script.empty() ? args.script : std::string(MRNAV_PLOT_SCRIPT);
  const std::string output =
      args.output.value_or(args.dir + "/trajectories_run" + std::to_string(args.run) + ".png");
  std::vector<std::string> argv_text{python, script, args.dir, "--run", std::to_string(args.run),
                                     "-o",   output};
  std::vector<char*> argv;
  for (std::string& a : argv_text) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    throw std::runtime_error("cannot start '" + python + "' (set --python or MRNAV_PYTHON)");
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) {
    throw std::runtime_error("waiting for the plot script failed");
  }
  if (!WIFEXITED(status)) {
    throw std::runtime_error("plot script terminated abnormally");
  }
  const int code = WEXITSTATUS(status);
  if (code == 0) {
    std::cerr << "mrnav-experiment: wrote " << output << "\n";
  }
  return code;
}

}  // namespace mrnav::tools
