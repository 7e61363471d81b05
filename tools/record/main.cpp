#include "record/recorder.hpp"
#include "recording/mcap_recovery.hpp"
#include "service_kit/service_main.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace {

/// mrnav-record --recover FILE...: makes MCAP files a killed recorder left valid (no DDS, no
/// scenario). Exit 0 when every file is valid afterwards, 2 when one is not an MCAP file that can
/// be recovered, 1 on an I/O failure.
int recover(int argc, char** argv) {
  CLI::App app("mrnav-record --recover: writes the missing summary and footer of MCAP recordings a killed "
               "recorder left (docs/faults.md)");
  std::vector<std::string> files;
  app.add_option("--recover", files, "MCAP files to recover (a complete file is left untouched)")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? mrnav::service_kit::kExitOk : mrnav::service_kit::kExitBadConfig;
  }
  int rc = mrnav::service_kit::kExitOk;
  for (const std::string& file : files) {
    try {
      const mrnav::recording::McapRecovery r = mrnav::recording::recoverMcap(file);
      if (!r.rewritten) {
        std::cout << file << ": a complete MCAP file, left untouched\n";
      } else {
        std::cout << file << ": recovered " << r.scan.data.statistics.messages << " messages in "
                  << r.scan.data.statistics.chunks << " chunks; dropped the last " << r.scan.dropped_bytes
                  << " bytes of " << r.scan.file_bytes << " (torn), wrote the summary: " << r.file_bytes
                  << " bytes\n";
      }
    } catch (const mrnav::recording::McapFormatError& e) {
      std::cerr << "mrnav-record: " << e.what() << "\n";
      rc = std::max(rc, mrnav::service_kit::kExitBadConfig);
    } catch (const std::exception& e) {
      std::cerr << "mrnav-record: " << file << ": " << e.what() << "\n";
      rc = std::max(rc, mrnav::service_kit::kExitFailure);
    }
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--recover") == 0 || std::strncmp(argv[i], "--recover=", 10) == 0) {
      return recover(argc, argv);
    }
  }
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
                     "continue the existing recording after a restart marker (a restarted recorder, "
                     "docs/faults.md): a torn MCAP tail is dropped and the file continued");
      }};
  return kit::runService(argc, argv, spec, [&](kit::ServiceContext& context) {
    namespace rec = mrnav::record;
    std::vector<std::unique_ptr<rec::RecordingSink>> sinks;
    std::string description;
    const std::filesystem::path out(out_file);
    const std::string mcap = std::filesystem::path(out).replace_extension(".mcap").string();
    const bool jsonl = std::find(formats.begin(), formats.end(), "jsonl") != formats.end();
    double start_sim_s = 0.0;
    if (append && jsonl) {
      start_sim_s = rec::lastRecordedSimTime(out_file);
    } else if (append && std::filesystem::exists(mcap)) {
      try {
        start_sim_s = static_cast<double>(mrnav::recording::scanMcap(mcap).data.statistics.message_end_time) * 1e-9;
      } catch (const mrnav::recording::McapFormatError& e) {
        throw kit::UsageError(std::string("--append: ") + e.what());
      }
    }
    for (const std::string& format : formats) {
      if (format == "jsonl") {
        sinks.push_back(rec::makeJsonlSink(out_file, append));
        description += (description.empty() ? "" : " and ") + out_file;
      } else {
        const std::string scene = (out.parent_path() / "scene_0.json").string();
        try {
          sinks.push_back(rec::makeMcapSink(mcap, scene, context.config.scenario, context.seed(), append));
        } catch (const mrnav::recording::McapFormatError& e) {
          throw kit::UsageError(std::string("--append: ") + e.what());
        }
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
