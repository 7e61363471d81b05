#include "recording_report.hpp"
#include "service_kit/service_main.hpp"

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <stdexcept>

namespace {

nlohmann::json readJsonFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) {
    throw std::runtime_error(file + ": cannot open");
  }
  return nlohmann::json::parse(in);
}

int report(int argc, char** argv) {
  CLI::App app{"mrnav-report: a stack recording -> summary.json with the batch lab's keys (docs/deploy.md)",
               "mrnav-report"};
  std::string recording_file;
  std::string scenario_file;
  std::string out_file = "summary.json";
  std::string processes_file;
  std::vector<std::string> traces;
  std::uint64_t seed = 0;
  app.add_option("--recording", recording_file, "JSON-lines recording (mrnav-record)")->required()->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario_file, "scenario the run used")->required()->check(CLI::ExistingFile);
  CLI::Option* seed_option = app.add_option("--seed", seed, "run seed (default: the scenario's)");
  app.add_option("--processes", processes_file, "launcher's processes.json")->check(CLI::ExistingFile);
  app.add_option("--trace", traces, "publication traces for latency (repeatable)")->check(CLI::ExistingFile);
  app.add_option("--out", out_file, "summary.json to write")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const mrnav::service_kit::StackScenario config = mrnav::service_kit::loadStackScenario(scenario_file);
  const std::uint64_t run_seed = seed_option->count() > 0 ? seed : config.scenario.seed;
  const mrnav::report::Recording recording = mrnav::report::readRecording(recording_file);
  const nlohmann::json processes = processes_file.empty() ? nlohmann::json() : readJsonFile(processes_file);
  const nlohmann::json latency = mrnav::report::latency(recording, traces);
  const nlohmann::json summary =
      mrnav::report::summarize(config, run_seed, scenario_file, recording, processes, latency);
  std::ofstream out(out_file);
  out << summary.dump(2) << "\n";
  out.flush();
  if (!out) {
    throw std::runtime_error(out_file + ": write failed");
  }
  std::cout << "mrnav-report: " << summary.at("robots") << " robots, " << summary.at("successes") << " successes, "
            << summary.at("colliding_robots") << " colliding, " << summary.at("deadlocked_robots")
            << " deadlocked -> " << out_file << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return report(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "mrnav-report: " << e.what() << "\n";
    return mrnav::service_kit::exitCodeFor(e);
  }
}
