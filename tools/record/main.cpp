#include "record/recorder.hpp"
#include "service_kit/service_main.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  std::string out_file = "recording.jsonl";
  std::vector<std::string> formats{"jsonl"};
  bool append = false;
  const kit::ServiceSpec spec{
      "recorder", kit::RobotArgument::kNone, [&](CLI::App& app) {
        app.add_option("--out", out_file,
                       "recording to write; with --format mcap the MCAP file is this path with "
                       "the extension .mcap, and scene_0.json (the replay page's input) goes "
                       "beside it")
            ->capture_default_str();
        app.add_option("--format", formats, "jsonl, mcap, or both (jsonl,mcap)")
            ->delimiter(',')
            ->check(CLI::IsMember({"jsonl", "mcap"}))
            ->capture_default_str();
        app.add_flag("--append", append,
                     "continue an existing JSON-lines recording after a restart marker (a restarted "
                     "recorder, docs/faults.md); jsonl only");
      }};
  return kit::runService(argc, argv, spec, [&](kit::ServiceContext& context) {
    namespace rec = mrnav::record;
    std::vector<std::unique_ptr<rec::RecordingSink>> sinks;
    std::string description;
    const std::filesystem::path out(out_file);
    if (append && std::find(formats.begin(), formats.end(), "mcap") != formats.end()) {
      throw kit::UsageError("--append: an MCAP recording cannot be continued (use --format jsonl)");
    }
    const double start_sim_s = append ? rec::lastRecordedSimTime(out_file) : 0.0;
    for (const std::string& format : formats) {
      if (format == "jsonl") {
        sinks.push_back(rec::makeJsonlSink(out_file, append));
        description += (description.empty() ? "" : " and ") + out_file;
      } else {
        const std::string mcap = std::filesystem::path(out).replace_extension(".mcap").string();
        const std::string scene = (out.parent_path() / "scene_0.json").string();
        sinks.push_back(rec::makeMcapSink(mcap, scene, context.config.scenario, context.seed()));
        description += (description.empty() ? "" : " and ") + mcap + " (+ " + scene + ")";
      }
    }
    if (append) {
      description += " (appended after a restart, clock from t = " + std::to_string(start_sim_s) + " s)";
    }
    mrnav::record::Recorder recorder(context, rec::fanOut(std::move(sinks)), description, start_sim_s);
    return recorder.run();
  });
}
