#include "record/sinks.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <locale>
#include <map>
#include <stdexcept>

#include "dds/topics.hpp"
#include "map/obstacle_map.hpp"
#include "record/sample_json.hpp"
#include "recording/mcap_recovery.hpp"
#include "scenario/run_setup.hpp"
#include "service_kit/trace.hpp"

namespace mrnav::record {
namespace {

using nlohmann::json;
using recording::RobotDisplayState;

class JsonlSink final : public RecordingSink {
 public:
  JsonlSink(const std::string& path, bool append) : path_(path) {
    std::uintmax_t size = 0;
    bool cut = false;
    if (append) {
      std::ifstream in(path, std::ios::binary | std::ios::ate);
      if (in) {
        size = static_cast<std::uintmax_t>(in.tellg());
        if (size > 0) {
          in.seekg(-1, std::ios::end);
          cut = in.get() != '\n';
        }
      }
    }
    const double sim = append ? lastRecordedSimTime(path) : 0.0;
    out_.open(path, append ? std::ios::out | std::ios::app : std::ios::out | std::ios::trunc);
    if (!out_) {
      throw std::runtime_error(path + ": cannot open the recording for writing");
    }
    out_.imbue(std::locale::classic());
    if (append) {
      if (cut) {
        out_ << '\n';
      }
      out_ << json{{"topic", "mrnav/recorder"},
                   {"recv_wall_s", service_kit::wallNow()},
                   {"recv_sim_s", sim},
                   {"restart", {{"appended_at_byte", size}, {"cut_line", cut}}}}
                  .dump()
           << '\n';
      out_.flush();
    }
  }
  void sample(const std::string& topic, double recv_wall_s, double recv_sim_s, const json& sample) override {
    out_ << json{{"topic", topic}, {"recv_wall_s", recv_wall_s}, {"recv_sim_s", recv_sim_s}, {"sample", sample}}.dump()
         << '\n';
  }
  void flush() override { out_.flush(); }
  void finish(double recv_wall_s, const json& statistics) override {
    out_ << json{{"topic", "mrnav/recorder"}, {"recv_wall_s", recv_wall_s}, {"statistics", statistics}}.dump() << '\n';
    out_.flush();
    if (!out_) {
      throw std::runtime_error(path_ + ": write failed");
    }
  }

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace

double lastRecordedSimTime(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    return 0.0;
  }
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 65536);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // Only complete lines count: the last piece may be half written.
  std::size_t end = tail.rfind('\n');
  while (end != std::string::npos && end > 0) {
    const std::size_t begin = tail.rfind('\n', end - 1);
    const std::size_t start = begin == std::string::npos ? 0 : begin + 1;
    const json j = json::parse(tail.substr(start, end - start), nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("recv_sim_s") && j.at("recv_sim_s").is_number()) {
      return j.at("recv_sim_s").get<double>();
    }
    if (begin == std::string::npos) {
      break;
    }
    end = begin;
  }
  return 0.0;
}

namespace {

double nonNegative(double t) { return std::isfinite(t) && t > 0.0 ? t : 0.0; }

/// The stack's scene, rebuilt from the recorded samples.
class StackScene {
 public:
  StackScene(const scenario::Scenario& scenario, std::uint64_t seed, recording::McapWriter* mcap)
      : period_(scenario.replanning_period) {
    const scenario::RunSetup world = scenario::drawRun(scenario, seed);
    recording::SceneSetup setup;
    setup.source = "stack";
    setup.name = scenario.name;
    setup.seed = seed;
    setup.period_s = period_;
    setup.workspace = geometry::AlignedBox(scenario.workspace.min, scenario.workspace.max);
    for (const map::ObstacleBox& b : world.obstacles->boxes()) {
      setup.obstacles.push_back(b.box);
    }
    for (const scenario::RobotSetup& r : world.robots) {
      setup.robots.push_back(recording::SceneRobotSetup{r.task.id.value, r.task.shape, r.start, r.goal});
      positions_.push_back(r.start);
    }
    const std::size_t n = positions_.size();
    plans_.resize(n);
    planes_.resize(n);
    has_plan_.assign(n, false);
    collided_.assign(n, false);
    at_goal_.assign(n, false);
    scene_ = std::make_unique<recording::SceneRecording>(std::move(setup), mcap);
  }

  void sample(const std::string& topic, double sim_s, const json& s) {
    const auto robot = s.at("header").at("robot").get<std::uint32_t>();
    const bool known = robot < positions_.size();
    if (topic == dds::topics::kOdometry && known) {
      positions_[robot] = vectorFromJson(s.at("position"));
    } else if ((topic == dds::topics::kActiveTrajectory ||
                (topic == dds::topics::kReferenceTrajectory && !active_seen_)) && known) {
      active_seen_ = active_seen_ || topic == dds::topics::kActiveTrajectory;
      plans_[robot] = recording::samplePlan(recording::trajectoryFromJson(s.at("pieces"), "pieces"), s.at("activation_time_s").get<double>());
      has_plan_[robot] = true;
      scene_->addPlan(robot, plans_[robot]);
    } else if (topic == dds::topics::kHyperplanes && known) {
      planes_[robot].clear();
      for (const json& h : s.at("hyperplanes")) {
        planes_[robot].push_back(recording::ScenePlane{
            robot, h.at("other").get<std::uint32_t>(),
            geometry::Hyperplane(vectorFromJson(h.at("normal")), h.at("offset").get<double>())});
      }
      has_planes_ = true;
    } else if (topic == dds::topics::kCollisions && known && !s.value("ended", false)) {
      collided_[robot] = true;
    } else if (topic == dds::topics::kGoals && known) {
      at_goal_[robot] = true;
    }
    while (next_frame_ <= sim_s + 1e-9) {
      frame(next_frame_);
      next_frame_ = period_ * static_cast<double>(++frames_);
    }
  }

  recording::SceneRecording& recording() { return *scene_; }

 private:
  void frame(double t) {
    recording::SceneFrame f;
    f.t = t;
    f.positions = positions_;
    f.has_planes = has_planes_;
    for (std::size_t i = 0; i < positions_.size(); ++i) {
      f.states.push_back(collided_[i]   ? RobotDisplayState::kColliding
                         : at_goal_[i]  ? RobotDisplayState::kAtGoal
                         : has_plan_[i] ? RobotDisplayState::kMoving
                                        : RobotDisplayState::kWaiting);
      f.plans.push_back(plans_[i].from(t));
      f.planes.insert(f.planes.end(), planes_[i].begin(), planes_[i].end());
      collided_[i] = false;
    }
    scene_->addFrame(f);
  }

  double period_;
  Points positions_;
  std::vector<recording::TimedPolyline> plans_;
  std::vector<std::vector<recording::ScenePlane>> planes_;
  std::vector<bool> has_plan_;
  std::vector<bool> collided_;
  std::vector<bool> at_goal_;
  bool active_seen_{false};
  bool has_planes_{false};
  double next_frame_{0.0};
  std::size_t frames_{0};
  std::unique_ptr<recording::SceneRecording> scene_;
};

class McapSink final : public RecordingSink {
 public:
  McapSink(const std::string& path, std::string scene_json, const scenario::Scenario& scenario, std::uint64_t seed,
           bool append)
      : path_(path), scene_json_(std::move(scene_json)) {
    const recording::McapWriterOptions options{"", "mrnav-record", 1U << 20U};
    if (!append) {
      file_ = std::make_unique<std::ofstream>(path, std::ios::binary | std::ios::trunc);
      if (!*file_) {
        throw std::runtime_error(path + ": cannot open the recording for writing");
      }
      mcap_ = std::make_unique<recording::McapWriter>(*file_, options);
      scene_ = std::make_unique<StackScene>(scenario, seed, mcap_.get());
      return;
    }
    // A restarted recorder: the scene is rebuilt from the samples the file keeps, then the file
    // is continued after them (docs/faults.md, "A restarted recorder").
    scene_ = std::make_unique<StackScene>(scenario, seed, nullptr);
    bool has_static_scene = false;
    recording::McapAppender appender = recording::appendMcap(
        path, options,
        [&](const recording::McapDataSection& data, std::uint16_t channel, recording::McapTime log_time,
            recording::McapTime /*publish_time*/, std::string_view payload) {
          const std::string& topic = data.channels.at(channel).topic;
          has_static_scene = has_static_scene || topic == recording::kSceneStaticTopic;
          if (topic.rfind("/mrnav/scene", 0) != 0 && topic != kRecorderTopic) {
            scene_->sample(topic, static_cast<double>(log_time) * 1e-9, json::parse(payload));
          }
        });
    file_ = std::move(appender.file);
    mcap_ = std::move(appender.writer);
    const recording::McapScan& scan = appender.scan;
    const recording::McapTime resumed_at = mcap_->statistics().message_end_time;
    scene_->recording().attach(mcap_.get(), static_cast<double>(resumed_at) * 1e-9, !has_static_scene);
    const json marker{{"recv_wall_s", service_kit::wallNow()},
                      {"recv_sim_s", static_cast<double>(resumed_at) * 1e-9},
                      {"restart",
                       {{"appended_at_byte", scan.data.bytes},
                        {"dropped_bytes", scan.dropped_bytes},
                        {"messages_kept", scan.data.statistics.messages}}}};
    const std::uint16_t schema =
        mcap_->addSchema("mrnav.recorder.restart", "jsonschema", inferJsonSchema(marker).dump());
    mcap_->write(mcap_->addChannel(schema, kRecorderTopic, "json"), resumed_at, resumed_at, marker.dump());
    mcap_->flush();
  }

  void sample(const std::string& topic, double /*recv_wall_s*/, double recv_sim_s, const json& sample) override {
    auto it = channels_.find(topic);
    if (it == channels_.end()) {
      const std::uint16_t schema =
          mcap_->addSchema("mrnav." + topic, "jsonschema", inferJsonSchema(sample).dump());
      it = channels_.emplace(topic, mcap_->addChannel(schema, topic, "json")).first;
    }
    const double stamp = sample.contains("header") ? sample["header"].value("stamp_s", 0.0) : 0.0;
    mcap_->write(it->second, recording::toMcapTime(nonNegative(recv_sim_s)),
                 recording::toMcapTime(nonNegative(stamp)), sample.dump());
    scene_->sample(topic, recv_sim_s, sample);
  }

  /// Closes the open chunk too, so that a killed recorder loses at most the samples since.
  void flush() override { mcap_->flush(); }

  void finish(double /*recv_wall_s*/, const json& statistics) override {
    const std::uint16_t schema = mcap_->addSchema("mrnav.recorder.statistics", "jsonschema",
                                                  inferJsonSchema(statistics).dump());
    const std::uint16_t channel = mcap_->addChannel(schema, kRecorderTopic, "json");
    const auto end = mcap_->statistics().message_end_time;
    mcap_->write(channel, end, end, statistics.dump());
    mcap_->close();
    file_->close();
    if (!*file_) {
      throw std::runtime_error(path_ + ": write failed");
    }
    if (!scene_json_.empty()) {
      scene_->recording().writeViewerJson(scene_json_);
    }
  }

 private:
  static constexpr const char* kRecorderTopic = "mrnav/recorder";

  std::string path_;
  std::string scene_json_;
  std::unique_ptr<std::ofstream> file_;
  std::unique_ptr<recording::McapWriter> mcap_;  // after file_: destroyed (closed) first
  std::unique_ptr<StackScene> scene_;
  std::map<std::string, std::uint16_t> channels_;
};

class FanOut final : public RecordingSink {
 public:
  explicit FanOut(std::vector<std::unique_ptr<RecordingSink>> sinks) : sinks_(std::move(sinks)) {}
  void sample(const std::string& topic, double wall, double sim, const json& s) override {
    for (auto& sink : sinks_) {
      sink->sample(topic, wall, sim, s);
    }
  }
  void flush() override {
    for (auto& sink : sinks_) {
      sink->flush();
    }
  }
  void finish(double wall, const json& statistics) override {
    for (auto& sink : sinks_) {
      sink->finish(wall, statistics);
    }
  }

 private:
  std::vector<std::unique_ptr<RecordingSink>> sinks_;
};

}  // namespace

json inferJsonSchema(const json& example) {
  switch (example.type()) {
    case json::value_t::object: {
      json properties = json::object();
      json required = json::array();
      for (const auto& [key, value] : example.items()) {
        properties[key] = inferJsonSchema(value);
        required.push_back(key);
      }
      return json{{"type", "object"}, {"properties", properties}, {"required", required}};
    }
    case json::value_t::array:
      return example.empty() ? json{{"type", "array"}}
                             : json{{"type", "array"}, {"items", inferJsonSchema(example.front())}};
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return json{{"type", "integer"}};
    case json::value_t::number_float:
      return json{{"type", "number"}};
    case json::value_t::string:
      return json{{"type", "string"}};
    case json::value_t::boolean:
      return json{{"type", "boolean"}};
    case json::value_t::null:
    case json::value_t::binary:
    case json::value_t::discarded:
      break;
  }
  return json{{"type", "null"}};
}

std::unique_ptr<RecordingSink> makeJsonlSink(const std::string& path, bool append) {
  return std::make_unique<JsonlSink>(path, append);
}

std::unique_ptr<RecordingSink> makeMcapSink(const std::string& path, const std::string& scene_json,
                                            const scenario::Scenario& scenario, std::uint64_t seed, bool append) {
  return std::make_unique<McapSink>(path, scene_json, scenario, seed, append);
}

std::unique_ptr<RecordingSink> fanOut(std::vector<std::unique_ptr<RecordingSink>> sinks) {
  return std::make_unique<FanOut>(std::move(sinks));
}

}  // namespace mrnav::record
