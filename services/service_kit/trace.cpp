#include "service_kit/trace.hpp"

#include <chrono>
#include <iomanip>
#include <locale>
#include <stdexcept>

namespace mrnav::service_kit {

double wallNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

PublicationTrace::PublicationTrace(const std::string& path) {
  if (path.empty()) {
    return;
  }
  out_ = std::make_unique<std::ofstream>(path, std::ios::out | std::ios::trunc);
  if (!*out_) {
    throw std::runtime_error(path + ": cannot open the publication trace for writing");
  }
  out_->imbue(std::locale::classic());
  *out_ << std::fixed << std::setprecision(6);
}

PublicationTrace::~PublicationTrace() {
  if (out_) {
    out_->flush();
  }
}

void PublicationTrace::record(const std::string& topic, RobotId robot, std::uint64_t seq, double wall_s) {
  if (!out_) {
    return;
  }
  *out_ << "{\"topic\":\"" << topic << "\",\"robot\":" << robot.value << ",\"seq\":" << seq
        << ",\"wall_s\":" << wall_s << "}\n";
}

}  // namespace mrnav::service_kit
