#include "record/recorder.hpp"
#include "service_kit/service_main.hpp"

#include <CLI/CLI.hpp>

#include <string>

int main(int argc, char** argv) {
  namespace kit = mrnav::service_kit;
  std::string out_file = "recording.jsonl";
  const kit::ServiceSpec spec{"recorder", kit::RobotArgument::kNone, [&](CLI::App& app) {
                                app.add_option("--out", out_file, "JSON-lines recording to write")
                                    ->capture_default_str();
                              }};
  return kit::runService(argc, argv, spec, [&](kit::ServiceContext& context) {
    mrnav::record::Recorder recorder(context, out_file);
    return recorder.run();
  });
}
