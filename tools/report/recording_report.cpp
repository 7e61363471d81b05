#include "recording_report.hpp"

#include "dds/topics.hpp"
#include "lab/experiment.hpp"
#include "metrics/metrics.hpp"
#include "lab/report.hpp"
#include "record/sample_json.hpp"
#include "scenario/run_setup.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <tuple>
#include <set>
#include <stdexcept>

namespace mrnav::report {
namespace {

using nlohmann::json;

constexpr double kTimeEpsilon = 1e-9;

/// Position of a robot at t from its (sorted) samples: linear between neighbours, held outside.
Vector3 interpolate(const std::vector<std::pair<double, Vector3>>& samples, double t, const Vector3& fallback) {
  if (samples.empty()) {
    return fallback;
  }
  const auto it = std::lower_bound(samples.begin(), samples.end(), t,
                                   [](const std::pair<double, Vector3>& s, double v) { return s.first < v; });
  if (it == samples.begin()) {
    return it->second;
  }
  if (it == samples.end()) {
    return samples.back().second;
  }
  const auto& [t1, p1] = *it;
  const auto& [t0, p0] = *std::prev(it);
  if (t1 - t0 < kTimeEpsilon) {
    return p1;
  }
  return p0 + (p1 - p0) * ((t - t0) / (t1 - t0));
}

json stats(std::vector<double> values_ms) {
  if (values_ms.empty()) {
    return json{{"count", 0}};
  }
  std::sort(values_ms.begin(), values_ms.end());
  double sum = 0.0;
  for (double v : values_ms) {
    sum += v;
  }
  return json{{"count", values_ms.size()},
              {"mean_ms", sum / double(values_ms.size())},
              {"p50_ms", lab::percentile(values_ms, 50.0)},
              {"p90_ms", lab::percentile(values_ms, 90.0)},
              {"p99_ms", lab::percentile(values_ms, 99.0)},
              {"max_ms", values_ms.back()}};
}

bool tracked(const std::string& topic) {
  return topic == dds::topics::kOdometry || topic == dds::topics::kReferenceTrajectory;
}

}  // namespace

std::vector<ContactInterval> contactIntervals(std::vector<RecordedCollision> events, double end_time_s) {
  std::stable_sort(events.begin(), events.end(), [](const RecordedCollision& a, const RecordedCollision& b) {
    return std::tie(a.robot, a.kind, a.stamp_s) < std::tie(b.robot, b.kind, b.stamp_s);
  });
  std::vector<ContactInterval> out;
  ContactInterval current;
  bool open = false;
  auto close = [&](double at) {
    current.end_s = std::max(current.start_s, at);
    out.push_back(current);
    open = false;
  };
  for (const RecordedCollision& e : events) {
    if (open && (current.robot != e.robot || current.kind != e.kind)) {
      close(end_time_s);
    }
    if (!e.ended && !open) {
      current = ContactInterval{e.robot, e.kind, e.stamp_s, e.stamp_s};
      open = true;
    } else if (e.ended && open) {
      close(e.stamp_s);
    }
  }
  if (open) {
    close(end_time_s);
  }
  return out;
}

double unionLength(std::vector<std::pair<double, double>> intervals) {
  std::sort(intervals.begin(), intervals.end());
  double total = 0.0;
  double start = 0.0;
  double end = 0.0;
  bool any = false;
  for (const auto& [a, b] : intervals) {
    if (!(b >= a)) {
      continue;  // NaN or reversed
    }
    if (!any || a > end) {
      total += any ? end - start : 0.0;
      start = a;
      end = b;
      any = true;
    } else {
      end = std::max(end, b);
    }
  }
  return any ? total + end - start : 0.0;
}

Recording readRecording(const std::string& file) {
  std::ifstream in(file);
  if (!in) {
    throw std::runtime_error(file + ": cannot open the recording");
  }
  Recording r;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) {
      continue;
    }
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("topic")) {
      ++r.malformed_lines;
      continue;
    }
    const std::string topic = j.at("topic").get<std::string>();
    const double wall = j.value("recv_wall_s", 0.0);
    if (first) {
      r.first_wall_s = wall;
      first = false;
    }
    r.last_wall_s = std::max(r.last_wall_s, wall);
    if (topic == "mrnav/recorder") {
      if (j.contains("restart")) {
        ++r.recorder_restarts;
      } else if (j.contains("statistics")) {
        r.recorder_statistics = j.at("statistics");
      }
      continue;
    }
    ++r.samples_per_topic[topic];
    const json& s = j.at("sample");
    const json& h = s.at("header");
    const auto robot = h.at("robot").get<std::uint32_t>();
    const double stamp = h.at("stamp_s").get<double>();
    if (topic == dds::topics::kOdometry || topic == dds::topics::kMotorSpeeds) {
      r.stamp_s.emplace(std::make_tuple(topic, robot, h.at("seq").get<std::uint64_t>()), stamp);
    }
    if (tracked(topic)) {
      r.receive_wall_s.emplace(std::make_tuple(topic, robot, h.at("seq").get<std::uint64_t>()), wall);
    }
    if (topic == dds::topics::kOdometry) {
      auto& samples = r.odometry[robot];
      // A world resumed from a checkpoint republishes from the checkpoint's time: what the
      // previous incarnation recorded from there on did not happen in the resumed run.
      // (A sample at the same stamp replaces the earlier one too; repeats of an unchanged state,
      // like the start state published until the clock starts, are not counted.)
      const Vector3 position = record::vectorFromJson(s.at("position"));
      while (!samples.empty() && samples.back().first > stamp - kTimeEpsilon) {
        if (samples.back().first > stamp + kTimeEpsilon || samples.back().second != position) {
          ++r.odometry_superseded;
        }
        samples.pop_back();
      }
      samples.emplace_back(stamp, position);
    } else if (topic == dds::topics::kCollisions) {
      r.collisions.push_back(RecordedCollision{robot, s.at("kind").get<std::string>(), stamp, s.value("ended", false)});
    } else if (topic == dds::topics::kGoals) {
      r.goals.emplace_back(robot, stamp);
    } else if (topic == dds::topics::kLifecycle) {
      RecordedLifecycle l;
      l.process = s.at("process").get<std::string>();
      l.robot = robot;
      l.state = s.at("state").get<std::string>();
      const std::string detail = s.at("detail").get<std::string>();
      l.detail = json::parse(detail, nullptr, false);
      if (l.detail.is_discarded() || !l.detail.is_object()) {
        l.detail = detail;
      }
      r.lifecycle.push_back(std::move(l));
    }
  }
  for (auto& [robot, samples] : r.odometry) {
    std::stable_sort(samples.begin(), samples.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  return r;
}

json latency(const Recording& recording, const std::vector<std::string>& trace_files) {
  std::map<std::string, std::vector<double>> latencies;
  std::map<std::string, std::uint64_t> published;
  std::map<std::string, std::uint64_t> delivered;
  // (robot, stamp) -> publication wall times of odometry (the world republishes the start state
  // until the run starts) and of the motor commands answering them.
  std::map<std::pair<std::uint32_t, double>, std::vector<double>> odometry_wall;
  std::vector<std::pair<std::pair<std::uint32_t, double>, double>> motor_wall;
  for (const std::string& file : trace_files) {
    std::ifstream in(file);
    if (!in) {
      throw std::runtime_error(file + ": cannot open the publication trace");
    }
    std::string line;
    while (std::getline(in, line)) {
      const json j = json::parse(line, nullptr, false);
      if (j.is_discarded()) {
        continue;
      }
      const std::string topic = j.at("topic").get<std::string>();
      if (topic == dds::topics::kOdometry || topic == dds::topics::kMotorSpeeds) {
        const auto robot = j.at("robot").get<std::uint32_t>();
        const auto stamp = recording.stamp_s.find(std::make_tuple(topic, robot, j.at("seq").get<std::uint64_t>()));
        if (stamp != recording.stamp_s.end()) {
          const double wall = j.at("wall_s").get<double>();
          if (topic == dds::topics::kOdometry) {
            odometry_wall[std::make_pair(robot, stamp->second)].push_back(wall);
          } else {
            motor_wall.emplace_back(std::make_pair(robot, stamp->second), wall);
          }
        }
      }
      if (!tracked(topic)) {
        continue;
      }
      ++published[topic];
      const auto it = recording.receive_wall_s.find(
          std::make_tuple(topic, j.at("robot").get<std::uint32_t>(), j.at("seq").get<std::uint64_t>()));
      if (it != recording.receive_wall_s.end()) {
        ++delivered[topic];
        latencies[topic].push_back(1e3 * (it->second - j.at("wall_s").get<double>()));
      }
    }
  }
  json out = json::object();
  for (const auto& [topic, count] : published) {
    json entry = stats(latencies[topic]);
    entry["published"] = count;
    entry["delivered"] = delivered[topic];
    entry["delivery_ratio"] = count == 0 ? 0.0 : double(delivered[topic]) / double(count);
    out[topic] = entry;
  }
  if (!motor_wall.empty()) {
    for (auto& [key, walls] : odometry_wall) {
      std::sort(walls.begin(), walls.end());
    }
    // A command answers the latest publication of its odometry stamp before it.
    std::vector<double> control_ms;
    for (const auto& [key, wall] : motor_wall) {
      const auto it = odometry_wall.find(key);
      if (it == odometry_wall.end()) {
        continue;
      }
      const auto after = std::upper_bound(it->second.begin(), it->second.end(), wall);
      if (after != it->second.begin()) {
        control_ms.push_back(1e3 * (wall - *std::prev(after)));
      }
    }
    json entry = stats(control_ms);
    entry["motor_commands"] = motor_wall.size();
    out["odometry_to_motor_speeds"] = entry;
  }
  return out;
}

json summarize(const service_kit::StackScenario& config, std::uint64_t seed, const std::string& scenario_file,
               const Recording& recording, const json& processes, const json& latency_json) {
  const scenario::Scenario& sc = config.scenario;
  const scenario::RunSetup world = scenario::drawRun(sc, seed);
  const std::size_t n = world.robots.size();

  // The world's own account of the run.
  std::string end_reason = "unknown";
  double end_time = 0.0;
  json world_detail;
  std::map<std::uint32_t, json> planner_detail;
  for (const RecordedLifecycle& l : recording.lifecycle) {
    if (l.process == "world" && (l.state == "stopped" || l.state == "stopping") && l.detail.is_object()) {
      world_detail = l.detail;
      end_reason = l.detail.value("end_reason", end_reason);
      end_time = l.detail.value("end_time_s", end_time);
    }
    if (l.process == "medium_horizon_planner" && l.state == "stopped" && l.detail.is_object()) {
      planner_detail[l.robot] = l.detail;
    }
  }
  double last_stamp = 0.0;
  std::set<double> stamps{0.0};
  for (const auto& [robot, samples] : recording.odometry) {
    for (const auto& [t, p] : samples) {
      stamps.insert(t);
      last_stamp = std::max(last_stamp, t);
    }
  }
  if (world_detail.is_null()) {
    end_time = last_stamp;
  }

  std::vector<metrics::RobotBody> bodies;
  for (const scenario::RobotSetup& r : world.robots) {
    bodies.push_back(metrics::RobotBody{r.task.shape, r.goal});
  }
  metrics::MetricsRecorder metrics(bodies, world.obstacles.get(), sc.metrics);
  static const std::vector<std::pair<double, Vector3>> kNone;
  double previous = -1.0;
  Points positions(n);
  for (double t : stamps) {
    if (t > end_time + kTimeEpsilon || t <= previous + kTimeEpsilon) {
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = recording.odometry.find(static_cast<std::uint32_t>(i));
      positions[i] = interpolate(it == recording.odometry.end() ? kNone : it->second, t, world.robots[i].start);
    }
    metrics.record(t, positions);
    previous = t;
  }

  lab::RunResult run;
  run.index = 0;
  run.seed = seed;
  run.end_time_s = end_time;
  run.end_reason = end_reason;
  run.wall_time_s = recording.last_wall_s - recording.first_wall_s;
  run.prior_is_obstacles = world.prior_is_obstacles;
  run.robots = metrics.outcomes();
  run.collision_events = metrics.collisionEvents();
  std::map<std::string, std::size_t> statuses;
  std::map<std::string, lab::StageStats> stages;
  const std::vector<ContactInterval> world_contacts = contactIntervals(recording.collisions, end_time);
  std::map<std::uint32_t, std::set<std::string>> world_kinds;
  for (const RecordedCollision& c : recording.collisions) {
    world_kinds[c.robot].insert(c.kind);
  }
  for (std::size_t i = 0; i < n; ++i) {
    metrics::RobotOutcome& o = run.robots[i];
    o.id = world.robots[i].task.id;
    o.desired_fallback = world.robots[i].desired_fallback;
    const auto id = static_cast<std::uint32_t>(i);
    // The world samples collisions more densely than odometry is published: its events win.
    for (const RecordedCollision& c : recording.collisions) {
      if (c.robot != id || c.ended) {
        continue;
      }
      o.collided = true;
      o.static_collision = o.static_collision || c.kind == "static_obstacle";
      o.dynamic_collision = o.dynamic_collision || c.kind == "dynamic_obstacle";
      o.teammate_collision = o.teammate_collision || c.kind == "teammate";
    }
    // Durations: the world's contacts for every kind it reported (it samples densely and is the
    // only one to see the dynamic obstacles), the odometry's episodes for the other kinds.
    std::map<std::string, std::vector<std::pair<double, double>>> by_kind;
    for (const ContactInterval& c : world_contacts) {
      if (c.robot == id) {
        by_kind[c.kind].emplace_back(c.start_s, c.end_s);
      }
    }
    for (const metrics::CollisionEpisode& e : metrics.episodes()) {
      const std::string kind = metrics::toString(e.kind);
      if (e.robot == i && world_kinds[id].count(kind) == 0) {
        by_kind[kind].emplace_back(e.start_s, e.ongoing() ? end_time : e.end_s);
      }
    }
    std::vector<std::pair<double, double>> all;
    for (const auto& [kind, intervals] : by_kind) {
      all.insert(all.end(), intervals.begin(), intervals.end());
    }
    o.collision_duration_s = unionLength(all);
    o.static_collision_duration_s = unionLength(by_kind["static_obstacle"]);
    o.dynamic_collision_duration_s = unionLength(by_kind["dynamic_obstacle"]);
    o.teammate_collision_duration_s = unionLength(by_kind["teammate"]);
    if (o.reached_goal) {
      for (const auto& [robot, t] : recording.goals) {
        if (robot == id) {
          o.navigation_duration_s = t;
        }
      }
    }
    o.success = o.reached_goal && !o.collided;
    const auto pd = planner_detail.find(id);
    if (pd == planner_detail.end()) {
      continue;
    }
    const json& d = pd->second;
    o.planning_iterations = d.value("planning_iterations", std::size_t{0});
    o.planning_failures = d.value("planning_failures", std::size_t{0});
    o.planning_fallbacks = d.value("fallback_plans", std::size_t{0});
    o.planning_seconds = d.value("planning_seconds", 0.0);
    run.iterations = std::max(run.iterations, o.planning_iterations);
    const json call_ms = d.value("call_ms", json::array());
    for (const json& ms : call_ms) {
      run.planning.call_seconds.push_back(1e-3 * ms.get<double>());
    }
    const json status_counts = d.value("status_counts", json::object());
    for (const auto& [name, count] : status_counts.items()) {
      statuses[name] += count.get<std::size_t>();
    }
    const json stage_list = d.value("stages", json::array());
    for (const json& st : stage_list) {
      lab::StageStats& s = stages[st.at("stage").get<std::string>()];
      s.stage = st.at("stage").get<std::string>();
      s.calls += st.at("calls").get<std::size_t>();
      s.total_s += st.at("total_s").get<double>();
    }
  }
  run.planning.status_counts.assign(statuses.begin(), statuses.end());
  for (auto& [name, s] : stages) {
    run.planning.stages.push_back(s);
  }
  for (const map::ObstacleBox& b : world.obstacles->boxes()) {
    run.obstacle_boxes.push_back(b.box);
  }

  lab::ExperimentResult result;
  result.runs.push_back(run);
  result.wall_time_s = run.wall_time_s;
  result.jobs = 1;
  const lab::Summary summary = lab::summarize(result);
  json j = json::parse(lab::summaryJson(sc, result, summary, lab::ReportContext{scenario_file, seed, 1}));
  j.erase("files");

  std::map<std::string, std::uint64_t> collisions_by_kind;
  std::size_t collision_begins = 0;
  for (const RecordedCollision& c : recording.collisions) {
    if (!c.ended) {
      ++collisions_by_kind[c.kind];
      ++collision_begins;
    }
  }
  json lifecycle = json::array();
  for (const RecordedLifecycle& l : recording.lifecycle) {
    lifecycle.push_back(json{{"process", l.process}, {"robot", l.robot}, {"state", l.state}});
  }
  json planners = json::object();
  for (const auto& [robot, d] : planner_detail) {
    json copy = d;
    copy.erase("call_ms");
    planners[std::to_string(robot)] = copy;
  }
  std::size_t robots_with_odometry = 0;
  for (std::size_t i = 0; i < n; ++i) {
    robots_with_odometry += recording.odometry.count(static_cast<std::uint32_t>(i));
  }
  j["stack"] = json{{"world", world_detail},
                    {"collision_events", collision_begins},
                    {"collision_end_events", recording.collisions.size() - collision_begins},
                    {"collision_events_by_kind", collisions_by_kind},
                    {"goal_events", recording.goals.size()},
                    {"robots_with_odometry", robots_with_odometry},
                    {"planners_reported", planner_detail.size()},
                    {"planners", planners},
                    {"samples_per_topic", recording.samples_per_topic},
                    {"recorder", recording.recorder_statistics},
                    {"malformed_lines", recording.malformed_lines},
                    {"recorder_restarts", recording.recorder_restarts},
                    {"odometry_superseded", recording.odometry_superseded},
                    {"lifecycle", lifecycle},
                    {"latency", latency_json},
                    {"processes", processes}};
  return j;
}

}  // namespace mrnav::report
