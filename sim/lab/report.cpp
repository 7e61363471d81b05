#include "lab/report.hpp"

#include "planning/registry.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <locale>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace mrnav::lab {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json vec(const Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

json meanStdJson(const MeanStd& m) {
  return json{{"mean", number(m.mean)}, {"std", number(m.stddev)}, {"runs", m.count}};
}

std::string algorithmLabel(const std::string& planner) {
  const planning::PlannerEntry* entry = planning::findPlanner(planner);
  return entry != nullptr ? entry->label : planner;
}

std::string priorLabel(const scenario::Scenario& s) {
  return s.prior_map.kind == scenario::MapKind::kSame ? scenario::toString(s.obstacles.kind)
                                                      : scenario::toString(s.prior_map.kind);
}

/// RFC 4180 field: quoted, inner quotes doubled, line breaks flattened to spaces.
std::string csvQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') {
      out += "\"\"";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) {
    return "NA";
  }
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed << std::setprecision(digits) << v;
  return out.str();
}

/// A per-run quantity: the value for one run, "mean (std)" for several.
std::string perRun(const MeanStd& m, std::size_t runs, int digits) {
  if (runs <= 1 || !std::isfinite(m.stddev)) {
    return fixed(m.mean, digits);
  }
  return fixed(m.mean, digits) + " (" + fixed(m.stddev, digits) + ")";
}

std::ofstream openFile(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error(path.string() + ": cannot open for writing");
  }
  out.imbue(std::locale::classic());
  out << std::setprecision(10);
  return out;
}

void finish(std::ofstream& out, const std::filesystem::path& path) {
  out.flush();
  if (!out) {
    throw std::runtime_error(path.string() + ": write failed");
  }
}

json table43(const scenario::Scenario& scenario, const Summary& s) {
  return json{{"experiment", scenario.name},
              {"map", scenario::toString(scenario.obstacles.kind)},
              {"prior_map", priorLabel(scenario)},
              {"continuity", continuityLabel(scenario.robots.continuity)},
              {"algorithm", algorithmLabel(scenario.planner.name)},
              {"deadlocks", s.deadlocked_robots},
              {"colliding_robots", s.colliding_not_deadlocked_robots},
              {"avg_collision_duration_s", number(s.avg_collision_duration_not_deadlocked_s)},
              {"avg_navigation_duration_s", number(s.avg_navigation_duration_reached_s)},
              {"avg_computation_time_ms", number(s.avg_planning_ms)},
              {"fail_rate", number(s.planning_fail_rate)}};
}

json robotJson(std::size_t run, const metrics::RobotOutcome& o) {
  return json{{"run", run},
              {"robot", o.id.value},
              {"start", vec(o.start)},
              {"goal", vec(o.goal)},
              {"final_position", vec(o.final_position)},
              {"reached_goal", o.reached_goal},
              {"success", o.success},
              {"navigation_duration_s", number(o.navigation_duration_s)},
              {"deadlocked", o.deadlocked},
              {"stalled", o.stalled},
              {"sync_deadlocked", o.sync_deadlocked},
              {"collided", o.collided},
              {"static_collision", o.static_collision},
              {"dynamic_collision", o.dynamic_collision},
              {"teammate_collision", o.teammate_collision},
              {"collision_duration_s", o.collision_duration_s},
              {"static_collision_duration_s", o.static_collision_duration_s},
              {"dynamic_collision_duration_s", o.dynamic_collision_duration_s},
              {"teammate_collision_duration_s", o.teammate_collision_duration_s},
              {"path_length_m", o.path_length_m},
              {"planning_iterations", o.planning_iterations},
              {"planning_failures", o.planning_failures},
              {"planning_fallbacks", o.planning_fallbacks},
              {"planning_holds", o.planning_holds},
              {"avg_planning_ms",
               o.planning_iterations == 0
                   ? json(nullptr)
                   : json(1e3 * o.planning_seconds / static_cast<double>(o.planning_iterations))},
              {"desired_fallback", o.desired_fallback}};
}

}  // namespace

std::string continuityLabel(int continuity) {
  switch (continuity) {
    case 0:
      return "position";
    case 1:
      return "velocity";
    case 2:
      return "acceleration";
    case 3:
      return "jerk";
    case 4:
      return "snap";
    default:
      return "C" + std::to_string(continuity);
  }
}

/// Forest density rho of the real map (0 for other kinds), Table 6.16's column.
double forestDensity(const scenario::Scenario& s) {
  return s.obstacles.kind == scenario::MapKind::kForest ? s.obstacles.forest.density : 0.0;
}

/// The nine metrics of Sec. 6.4.1.3 in the column order of Tables 6.1-6.17, with the row keys.
json table6(const scenario::Scenario& scenario, const Summary& s) {
  return json{{"experiment", scenario.name},
              {"rho", forestDensity(scenario)},
              {"dynamic_obstacles", scenario.dynamic_obstacles.count},
              {"robots", s.robots},
              {"algorithm", algorithmLabel(scenario.planner.name)},
              {"succ_rate", number(s.success_rate)},
              {"coll_rate", number(s.collision_rate)},
              {"deadl_rate", number(s.deadlock_rate)},
              {"s_coll_rate", number(s.static_collision_rate)},
              {"d_coll_rate", number(s.dynamic_collision_rate)},
              {"t_coll_rate", number(s.teammate_collision_rate)},
              {"avg_nav_dur_s", number(s.avg_navigation_duration_s)},
              {"pl_fail_rate", number(s.planning_fail_rate)},
              {"avg_pl_dur_ms", number(s.avg_planning_ms)}};
}

std::string summaryJson(const scenario::Scenario& scenario, const ExperimentResult& result,
                        const Summary& s, const ReportContext& context) {
  json j;
  j["scenario"] = scenario.name;
  j["scenario_file"] = context.scenario_file;
  j["planner"] = scenario.planner.name;
  const planning::PlannerEntry* entry = planning::findPlanner(scenario.planner.name);
  j["planner_uses_dsht"] = entry != nullptr && entry->dsht_separator.has_value();
  j["seed"] = context.seed;
  j["jobs"] = context.jobs;
  j["runs"] = s.runs;
  j["robots"] = s.robots;
  j["robot_runs"] = s.robot_runs;
  j["workspace"] = json{{"min", vec(scenario.workspace.min)}, {"max", vec(scenario.workspace.max)}};

  j["success_rate"] = number(s.success_rate);
  j["collision_rate"] = number(s.collision_rate);
  j["deadlock_rate"] = number(s.deadlock_rate);
  j["static_collision_rate"] = number(s.static_collision_rate);
  j["dynamic_collision_rate"] = number(s.dynamic_collision_rate);
  j["teammate_collision_rate"] = number(s.teammate_collision_rate);

  j["successes"] = s.successes;
  j["colliding_robots"] = s.colliding_robots;
  j["colliding_not_deadlocked_robots"] = s.colliding_not_deadlocked_robots;
  j["deadlocked_robots"] = s.deadlocked_robots;
  j["stalled_robots"] = s.stalled_robots;
  j["sync_deadlocked_robots"] = s.sync_deadlocked_robots;
  j["reached_robots"] = s.reached_robots;
  j["desired_fallbacks"] = s.desired_fallbacks;

  j["avg_collision_duration_s"] = number(s.avg_collision_duration_s);
  j["avg_collision_duration_not_deadlocked_s"] = number(s.avg_collision_duration_not_deadlocked_s);
  j["avg_navigation_duration_s"] = number(s.avg_navigation_duration_s);
  j["avg_navigation_duration_reached_s"] = number(s.avg_navigation_duration_reached_s);
  j["makespan_s"] = number(s.makespan_s);

  j["planning_iterations"] = s.planning_iterations;
  j["planning_failures"] = s.planning_failures;
  j["planning_fallbacks"] = s.planning_fallbacks;
  j["planning_holds"] = s.planning_holds;
  j["planning_fail_rate"] = number(s.planning_fail_rate);
  j["avg_planning_ms"] = number(s.avg_planning_ms);
  j["p50_planning_ms"] = number(s.p50_planning_ms);
  j["p99_planning_ms"] = number(s.p99_planning_ms);
  j["max_planning_ms"] = number(s.max_planning_ms);
  json stages = json::array();
  json stage_means = json::object();
  for (const StageStats& st : s.stages) {
    const double mean_ms =
        st.calls == 0 ? metrics::kNotAvailable : 1e3 * st.total_s / static_cast<double>(st.calls);
    const double per_iteration_ms =
        s.planning_iterations == 0 ? metrics::kNotAvailable
                                   : 1e3 * st.total_s / static_cast<double>(s.planning_iterations);
    stages.push_back(json{{"stage", st.stage},
                          {"calls", st.calls},
                          {"mean_ms", number(mean_ms)},
                          {"per_iteration_ms", number(per_iteration_ms)},
                          {"max_ms", number(1e3 * st.max_s)},
                          {"total_s", st.total_s}});
    stage_means[st.stage] = number(per_iteration_ms);
  }
  j["stages"] = stages;
  j["stage_per_iteration_ms"] = stage_means;
  json statuses = json::object();
  for (const auto& [name, count] : s.status_counts) {
    statuses[name] = count;
  }
  j["planning_status_counts"] = statuses;

  j["per_run_stats"] =
      json{{"deadlocked_robots", meanStdJson(s.deadlocks_per_run)},
           {"sync_deadlocked_robots", meanStdJson(s.sync_deadlocks_per_run)},
           {"colliding_robots", meanStdJson(s.colliding_per_run)},
           {"colliding_not_deadlocked_robots", meanStdJson(s.colliding_not_deadlocked_per_run)},
           {"planning_failures", meanStdJson(s.failures_per_run)},
           {"planning_iterations", meanStdJson(s.iterations_per_run)},
           {"avg_navigation_duration_reached_s", meanStdJson(s.navigation_duration_per_run)},
           {"avg_collision_duration_not_deadlocked_s", meanStdJson(s.collision_duration_per_run)},
           {"avg_planning_ms", meanStdJson(s.planning_ms_per_run)}};
  j["table4_3"] = table43(scenario, s);
  j["table6"] = table6(scenario, s);
  j["dynamic_obstacles"] = scenario.dynamic_obstacles.count;
  j["predictor_observations"] = s.predictor_observations;
  j["sensing_perfect"] = scenario.sensing.perfect();
  // Tables 5.1 / 5.2 (Sec. 5.6.4): robots in at least one collision, deadlocked robots (did
  // not reach the goal; Table 5.1 counts the synchronization-induced ones), goal reaching,
  // makespan; means over runs.
  j["table5"] = json{{"collisions", meanStdJson(s.colliding_per_run)},
                     {"deadlocks", meanStdJson(s.deadlocks_per_run)},
                     {"sync_deadlocks", meanStdJson(s.sync_deadlocks_per_run)},
                     {"goal_reaching", meanStdJson(s.reached_per_run)},
                     {"makespan_s", meanStdJson(s.makespan_per_run)}};
  if (s.dsht.used) {
    j["dsht"] = json{
        {"signals_broadcast", s.dsht.signals_broadcast},
        {"signals_repeated", s.dsht.signals_repeated},
        {"signals_dropped", s.dsht.signals_dropped},
        {"signal_deliveries", s.dsht.signal_deliveries},
        {"signals_stale", s.dsht.signals_stale},
        {"holds", s.dsht.holds},
        {"gaps", s.dsht.gaps},
        {"capacity_resets", s.dsht.capacity_resets},
        {"bound_violations", s.dsht.bound_violations},
        {"active_sets", s.dsht.active_sets},
        {"max_constraints", s.dsht.max_constraints},
        {"mean_constraints",
         number(s.dsht.active_sets == 0
                    ? metrics::kNotAvailable
                    : s.dsht.constraints_sum / static_cast<double>(s.dsht.active_sets))}};
  }
  j["simulated_time_s"] = s.simulated_time_s;
  j["wall_time_s"] = s.wall_time_s;

  json runs = json::array();
  json robots = json::array();
  json events = json::array();
  for (const RunResult& run : result.runs) {
    const metrics::RunMetrics m = metrics::computeRunMetrics(run.robots);
    runs.push_back(
        json{{"run", run.index},
             {"seed", run.seed},
             {"end_time_s", run.end_time_s},
             {"end_reason", run.end_reason},
             {"iterations", run.iterations},
             {"wall_time_s", run.wall_time_s},
             {"robots", m.robots},
             {"reached", m.reached},
             {"successes", m.successes},
             {"deadlocked_robots", m.deadlocked},
             {"stalled_robots", m.stalled},
             {"sync_deadlocked_robots", m.sync_deadlocked},
             {"colliding_robots", m.colliding},
             {"colliding_not_deadlocked_robots", m.colliding_not_deadlocked},
             {"static_colliding_robots", m.static_colliding},
             {"dynamic_colliding_robots", m.dynamic_colliding},
             {"teammate_colliding_robots", m.teammate_colliding},
             {"avg_collision_duration_s", number(m.avg_collision_duration_s)},
             {"avg_navigation_duration_s", number(m.avg_navigation_duration_s)},
             {"avg_navigation_duration_reached_s", number(m.avg_navigation_duration_reached_s)},
             {"makespan_s", number(m.makespan_s)},
             {"planning_iterations", m.planning_iterations},
             {"planning_failures", m.planning_failures},
             {"obstacle_boxes", run.obstacle_boxes.size()}});
    if (run.rigid_body.used) {
      const RigidBodyRunStats& rb = run.rigid_body;
      runs.back()["rigid_body"] = json{{"physics_steps", rb.physics_steps},
                                       {"control_steps", rb.control_steps},
                                       {"max_tracking_error_m", rb.max_tracking_error_m},
                                       {"rms_tracking_error_m", rb.rms_tracking_error_m},
                                       {"sbc_modified", rb.sbc_modified},
                                       {"sbc_braking", rb.sbc_braking},
                                       {"sbc_inside", rb.sbc_inside},
                                       {"open_loop_projections", rb.open_loop_projections},
                                       {"closed_loop_projections", rb.closed_loop_projections}};
    }
    for (const metrics::RobotOutcome& o : run.robots) {
      robots.push_back(robotJson(run.index, o));
    }
    for (const metrics::CollisionEvent& e : run.collision_events) {
      json robots_of = e.kind == metrics::CollisionKind::kTeammate ? json::array({e.robot, e.other})
                                                          : json::array({e.robot});
      json event{{"run", run.index},
                 {"kind", toString(e.kind)},
                 {"robots", robots_of},
                 {"start_s", e.start_s},
                 {"end_s", e.end_s}};
      if (e.kind == metrics::CollisionKind::kDynamicObstacle) {
        event["obstacle"] = e.other;
      }
      events.push_back(std::move(event));
    }
  }
  j["per_run"] = runs;
  j["per_robot"] = robots;
  j["collision_events"] = events;
  j["files"] = json{{"robots", "robots.csv"},
                    {"runs", "runs.csv"},
                    {"failures", "failures.csv"},
                    {"trajectories", "trajectories.csv"},
                    {"desired", "desired.csv"},
                    {"obstacles", "obstacles.csv"},
                    {"scenario", "scenario.yaml"}};
  return j.dump(2) + "\n";
}

void writeResults(const std::string& dir, const scenario::Scenario& scenario,
                  const ExperimentResult& result, const Summary& summary,
                  const ReportContext& context) {
  const std::filesystem::path root(dir);
  std::error_code ec;
  std::filesystem::create_directories(root, ec);
  if (ec) {
    throw std::runtime_error(dir + ": cannot create directory: " + ec.message());
  }

  {
    const auto path = root / "summary.json";
    auto out = openFile(path);
    out << summaryJson(scenario, result, summary, context);
    finish(out, path);
  }
  {
    const auto path = root / "scenario.yaml";
    auto out = openFile(path);
    out << scenario::describeScenario(scenario) << "\n";
    finish(out, path);
  }
  {
    const auto path = root / "robots.csv";
    auto out = openFile(path);
    out << "run,robot,start_x,start_y,start_z,goal_x,goal_y,goal_z,final_x,final_y,final_z,reached_"
           "goal,"
           "success,navigation_duration_s,deadlocked,stalled,collided,static_collision,dynamic_"
           "collision,"
           "teammate_collision,collision_duration_s,path_length_m,planning_iterations,planning_"
           "failures,"
           "avg_planning_ms,desired_fallback\n";
    for (const RunResult& run : result.runs) {
      for (const metrics::RobotOutcome& o : run.robots) {
        out << run.index << ',' << o.id.value << ',' << o.start.x() << ',' << o.start.y() << ','
            << o.start.z() << ',' << o.goal.x() << ',' << o.goal.y() << ',' << o.goal.z() << ','
            << o.final_position.x() << ',' << o.final_position.y() << ',' << o.final_position.z()
            << ',' << int(o.reached_goal) << ',' << int(o.success) << ','
            << (std::isfinite(o.navigation_duration_s) ? fixed(o.navigation_duration_s, 4) : "")
            << ',' << int(o.deadlocked) << ',' << int(o.stalled) << ',' << int(o.collided) << ','
            << int(o.static_collision) << ',' << int(o.dynamic_collision) << ','
            << int(o.teammate_collision) << ',' << o.collision_duration_s << ',' << o.path_length_m
            << ',' << o.planning_iterations << ',' << o.planning_failures << ','
            << (o.planning_iterations == 0
                    ? std::string()
                    : fixed(1e3 * o.planning_seconds / static_cast<double>(o.planning_iterations),
                            4))
            << ',' << int(o.desired_fallback) << '\n';
      }
    }
    finish(out, path);
  }
  {
    const auto path = root / "runs.csv";
    auto out = openFile(path);
    out << "run,seed,end_time_s,end_reason,iterations,wall_time_s,reached,successes,deadlocked,"
           "stalled,"
           "colliding,colliding_not_deadlocked,planning_iterations,planning_failures\n";
    for (const RunResult& run : result.runs) {
      const metrics::RunMetrics m = metrics::computeRunMetrics(run.robots);
      out << run.index << ',' << run.seed << ',' << run.end_time_s << ',' << run.end_reason << ','
          << run.iterations << ',' << run.wall_time_s << ',' << m.reached << ',' << m.successes
          << ',' << m.deadlocked << ',' << m.stalled << ',' << m.colliding << ','
          << m.colliding_not_deadlocked << ',' << m.planning_iterations << ','
          << m.planning_failures << '\n';
    }
    finish(out, path);
  }
  {
    const auto path = root / "failures.csv";
    auto out = openFile(path);
    out << "run,robot,t,status,message\n";
    for (const RunResult& run : result.runs) {
      for (const PlanFailure& f : run.failures) {
        out << run.index << ',' << f.robot << ',' << fixed(f.t, 4) << ',' << f.status << ','
            << csvQuoted(f.message) << '\n';
      }
    }
    finish(out, path);
  }
  for (const char* name : {"trajectories.csv", "desired.csv"}) {
    const auto path = root / name;
    auto out = openFile(path);
    out << "run,robot,t,x,y,z\n";
    const bool executed = std::string(name) == "trajectories.csv";
    for (const RunResult& run : result.runs) {
      for (const TrajectorySample& sample : executed ? run.executed : run.desired) {
        out << run.index << ',' << sample.robot << ',' << fixed(sample.t, 4) << ','
            << fixed(sample.position.x(), 4) << ',' << fixed(sample.position.y(), 4) << ','
            << fixed(sample.position.z(), 4) << '\n';
      }
    }
    finish(out, path);
  }
  {
    const auto path = root / "obstacles.csv";
    auto out = openFile(path);
    out << "run,map,min_x,min_y,min_z,max_x,max_y,max_z\n";
    for (const RunResult& run : result.runs) {
      for (const auto& [label, boxes] :
           {std::pair<const char*, const std::vector<geometry::AlignedBox>*>{"obstacles",
                                                                             &run.obstacle_boxes},
            std::pair<const char*, const std::vector<geometry::AlignedBox>*>{"prior",
                                                                             &run.prior_boxes}}) {
        for (const geometry::AlignedBox& b : *boxes) {
          out << run.index << ',' << label << ',' << b.min().x() << ',' << b.min().y() << ','
              << b.min().z() << ',' << b.max().x() << ',' << b.max().y() << ',' << b.max().z()
              << '\n';
        }
      }
    }
    finish(out, path);
  }
}

std::string formatTable(const scenario::Scenario& scenario, const Summary& s) {
  const std::size_t runs = s.runs;
  const std::vector<std::string> header{"Experiment",         "Map",
                                        "Prior Map",          "Continuity",
                                        "Algorithm",          "# Deadlocks",
                                        "# Coll. Robots",     "Avg. Collision Dur. [s]",
                                        "Avg. Nav. Dur. [s]", "Avg. Comp. Time [ms]",
                                        "Fail Rate"};
  const std::string fail_rate = perRun(s.failures_per_run, runs, runs > 1 ? 2 : 0) + " / " +
                                perRun(s.iterations_per_run, runs, 0);
  const std::vector<std::string> row{
      scenario.name,
      scenario::toString(scenario.obstacles.kind),
      priorLabel(scenario),
      continuityLabel(scenario.robots.continuity),
      algorithmLabel(scenario.planner.name),
      perRun(s.deadlocks_per_run, runs, runs > 1 ? 2 : 0),
      perRun(s.colliding_not_deadlocked_per_run, runs, runs > 1 ? 2 : 0),
      runs > 1 ? perRun(s.collision_duration_per_run, runs, 2)
               : fixed(s.avg_collision_duration_not_deadlocked_s, 2),
      runs > 1 ? perRun(s.navigation_duration_per_run, runs, 2)
               : fixed(s.avg_navigation_duration_reached_s, 2),
      fixed(s.avg_planning_ms, 0),
      fail_rate};
  std::vector<std::size_t> widths(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    widths[c] = std::max(header[c].size(), row[c].size());
  }
  std::ostringstream out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (std::size_t c = 0; c < cells.size(); ++c) {
      out << (c == 0 ? "" : " | ");
      if (c + 1 < cells.size()) {
        out << std::left << std::setw(static_cast<int>(widths[c]));
      }
      out << cells[c];
    }
    out << "\n";
  };
  line(header);
  std::vector<std::string> rule;
  for (std::size_t w : widths) {
    rule.emplace_back(w, '-');
  }
  line(rule);
  line(row);
  out << "\n"
      << "runs " << runs << ", robots " << s.robots << ": success rate " << fixed(s.success_rate, 3)
      << ", collision rate " << fixed(s.collision_rate, 3) << " (static "
      << fixed(s.static_collision_rate, 3) << ", dynamic " << fixed(s.dynamic_collision_rate, 3)
      << ", teammate " << fixed(s.teammate_collision_rate, 3) << "), deadlock rate "
      << fixed(s.deadlock_rate, 3) << " (" << s.sync_deadlocked_robots
      << " synchronization-induced, Sec. 5.6.4)\n"
      << "avg. navigation duration " << fixed(s.avg_navigation_duration_s, 2)
      << " s (successful robots), makespan " << fixed(s.makespan_s, 2) << " s, planning fail rate "
      << fixed(s.planning_fail_rate, 4) << " (" << s.planning_failures << " / "
      << s.planning_iterations << ", " << s.planning_fallbacks << " recovered by a fallback plan)\n"
      << "planning time per call: mean " << fixed(s.avg_planning_ms, 2) << " ms, p50 "
      << fixed(s.p50_planning_ms, 2) << " ms, p99 " << fixed(s.p99_planning_ms, 2) << " ms, max "
      << fixed(s.max_planning_ms, 2) << " ms";
  for (const StageStats& st : s.stages) {
    out << "; " << st.stage << " "
        << fixed(s.planning_iterations == 0
                     ? metrics::kNotAvailable
                     : 1e3 * st.total_s / static_cast<double>(s.planning_iterations),
                 2)
        << " ms";
  }
  if (scenario.dynamic_obstacles.count > 0 || !scenario.sensing.perfect()) {
    // Tables 6.1-6.17: Exp., rho, #D, #R, Alg. and the nine metrics of Sec. 6.4.1.3.
    out << "\nTable 6 row: " << scenario.name << " | rho " << fixed(forestDensity(scenario), 1)
        << " | #D " << scenario.dynamic_obstacles.count << " | #R " << s.robots << " | "
        << algorithmLabel(scenario.planner.name) << " | " << fixed(s.success_rate, 3) << " "
        << fixed(s.collision_rate, 3) << " " << fixed(s.deadlock_rate, 3) << " "
        << fixed(s.static_collision_rate, 3) << " " << fixed(s.dynamic_collision_rate, 3) << " "
        << fixed(s.teammate_collision_rate, 3) << " " << fixed(s.avg_navigation_duration_s, 2)
        << " " << fixed(s.planning_fail_rate, 3) << " " << fixed(s.avg_planning_ms, 2)
        << "  (succ., coll., deadl., s./d./t. coll. rates, avg. nav. dur. [s], pl. fail rate, "
           "avg. pl. dur. [ms])";
  }
  if (s.dsht.used) {
    out << "\nDSHT: " << s.dsht.signals_broadcast << " success signals, "
        << s.dsht.signals_dropped << " dropped, " << s.dsht.signal_deliveries
        << " deliveries (" << s.dsht.signals_stale << " stale), " << s.dsht.holds
        << " holds; active set mean "
        << fixed(s.dsht.active_sets == 0
                     ? metrics::kNotAvailable
                     : s.dsht.constraints_sum / static_cast<double>(s.dsht.active_sets),
                 1)
        << ", max " << s.dsht.max_constraints << " hyperplanes";
  }
  out << "\n"
      << "simulated " << fixed(s.simulated_time_s, 1) << " s in " << fixed(s.wall_time_s, 1)
      << " s wall time\n";
  return out.str();
}

}  // namespace mrnav::lab
