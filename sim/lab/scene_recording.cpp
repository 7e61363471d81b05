#include "lab/scene_recording.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "map/obstacle_map.hpp"

namespace mrnav::lab {

using recording::RobotDisplayState;

SceneRecorder::SceneRecorder(const scenario::Scenario& scenario, std::size_t run,
                             std::uint64_t seed, std::string mcap_path, std::string json_path)
    : scenario_(scenario),
      run_(run),
      seed_(seed),
      mcap_path_(std::move(mcap_path)),
      json_path_(std::move(json_path)) {
  if (!mcap_path_.empty()) {
    mcap_file_.open(mcap_path_, std::ios::binary | std::ios::trunc);
    if (!mcap_file_) {
      throw std::runtime_error(mcap_path_ + ": cannot open for writing");
    }
    mcap_ = std::make_unique<recording::McapWriter>(mcap_file_);
  }
}

SceneRecorder::~SceneRecorder() = default;

void SceneRecorder::started(const scenario::RunSetup& world) {
  recording::SceneSetup setup;
  setup.source = "lab";
  setup.name = scenario_.name;
  setup.run = run_;
  setup.seed = seed_;
  setup.period_s = scenario_.replanning_period;
  setup.workspace = geometry::AlignedBox(scenario_.workspace.min, scenario_.workspace.max);
  for (const map::ObstacleBox& b : world.obstacles->boxes()) {
    setup.obstacles.push_back(b.box);
  }
  for (const scenario::RobotSetup& r : world.robots) {
    setup.robots.push_back(recording::SceneRobotSetup{r.task.id.value, r.task.shape, r.start, r.goal});
  }
  const std::size_t n = setup.robots.size();
  scene_ = std::make_unique<recording::SceneRecording>(std::move(setup), mcap_.get());
  active_.assign(n, recording::TimedPolyline{});
  has_plan_.assign(n, false);
  last_failed_.assign(n, false);
  collided_.assign(n, false);
}

void SceneRecorder::planned(std::uint32_t robot, double t, const planning::PlanResult& plan) {
  if (plan.ok()) {
    active_.at(robot) = recording::samplePlan(plan.trajectory, t);
    has_plan_[robot] = true;
    scene_->addPlan(robot, active_[robot]);
  }
  last_failed_.at(robot) = !plan.ok() || plan.fallback;
  if (last_failed_[robot]) {
    scene_->addFailure(robot, t, plan.ok() ? "fallback" : planning::toString(plan.status),
                       plan.message);
  }
}

void SceneRecorder::sampled(double t, const Points& positions, const metrics::MetricsRecorder& metrics) {
  const std::size_t n = positions.size();
  for (std::size_t i = 0; i < n; ++i) {
    collided_[i] = collided_[i] || metrics.collisions(i).any();
  }
  // Frames at the period boundaries only (the simulation samples every period's end exactly).
  const double k = t / scenario_.replanning_period;
  if (std::fabs(k - std::round(k)) > 1e-6) {
    return;
  }
  recording::SceneFrame frame;
  frame.t = t;
  frame.positions = positions;
  frame.states.resize(n);
  frame.plans.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (collided_[i]) {
      frame.states[i] = RobotDisplayState::kColliding;
    } else if (last_failed_[i]) {
      frame.states[i] = RobotDisplayState::kPlanFailed;
    } else if (metrics.atGoal(i)) {
      frame.states[i] = RobotDisplayState::kAtGoal;
    } else {
      frame.states[i] = has_plan_[i] ? RobotDisplayState::kMoving : RobotDisplayState::kWaiting;
    }
    frame.plans[i] = active_[i].from(t);
    collided_[i] = false;
  }
  scene_->addFrame(frame);
}

void SceneRecorder::finished(const RunResult& /*result*/) {
  if (mcap_) {
    mcap_->close();
    mcap_file_.close();
    if (!mcap_file_) {
      throw std::runtime_error(mcap_path_ + ": write failed");
    }
  }
  if (!json_path_.empty()) {
    scene_->writeViewerJson(json_path_);
  }
  // The run's data is on disk: free it (an experiment may hold many recorders).
  scene_.reset();
  mcap_.reset();
  active_.clear();
}

std::size_t SceneRecorder::frames() const { return scene_ ? scene_->frames() : 0; }

SceneRecorders::SceneRecorders(const scenario::Scenario& scenario, std::string dir, bool mcap)
    : scenario_(scenario), dir_(std::move(dir)), mcap_(mcap) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) {
    throw std::runtime_error(dir_ + ": cannot create directory: " + ec.message());
  }
}

RunObserver* SceneRecorders::forRun(std::size_t run, std::uint64_t seed) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::string stem = dir_ + "/scene_" + std::to_string(run);
  recorders_.push_back(std::make_unique<SceneRecorder>(scenario_, run, seed,
                                                       mcap_ ? stem + ".mcap" : std::string(),
                                                       stem + ".json"));
  return recorders_.back().get();
}

}  // namespace mrnav::lab
