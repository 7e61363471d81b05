#include "dynamics/checkpoint.hpp"

#include <cstdio>
#include <fstream>

namespace mrnav::sim {
namespace {

using nlohmann::json;

const char* const kFormat = "mrnav-world-checkpoint";

}  // namespace

void writeCheckpointFile(const std::string& path, const json& content) {
  json out = content;
  out["format"] = kFormat;
  out["version"] = kCheckpointVersion;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::out | std::ios::trunc);
    if (!file) {
      throw std::runtime_error(tmp + ": cannot open the checkpoint for writing");
    }
    file << out.dump() << '\n';
    file.flush();
    if (!file) {
      throw std::runtime_error(tmp + ": checkpoint write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(tmp + ": cannot rename the checkpoint to " + path);
  }
}

json readCheckpointFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw CheckpointError(path + ": cannot open the checkpoint");
  }
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw CheckpointError(path + ": not a JSON object (truncated or corrupt checkpoint)");
  }
  if (j.value("format", std::string()) != kFormat) {
    throw CheckpointError(path + ": not a world checkpoint (\"format\" is not \"" + std::string(kFormat) + "\")");
  }
  if (!j.contains("version") || !j.at("version").is_number_integer() ||
      j.at("version").get<int>() != kCheckpointVersion) {
    throw CheckpointError(path + ": checkpoint version " + (j.contains("version") ? j.at("version").dump() : "missing") +
                          ", this world reads version " + std::to_string(kCheckpointVersion));
  }
  return j;
}

}  // namespace mrnav::sim
