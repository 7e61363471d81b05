#pragma once
/// Scene recordings of lab runs (docs/viewer.md): for every run r, DIR/scene_<r>.mcap (Foxglove
/// SceneUpdate channels, recording/scene.hpp) and DIR/scene_<r>.json (the replay page's input),
/// filled by a RunObserver as the run is simulated.

#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "lab/simulation.hpp"
#include "recording/mcap_writer.hpp"
#include "recording/scene.hpp"

namespace mrnav::lab {

/// Records one run's scene: one frame per replanning period (t = k * period), a robot drawn as
/// colliding when any collision sample since the previous frame had it in contact, the active
/// plan from the frame's time on, every plan and failed call for the page. Identity type.
class SceneRecorder final : public RunObserver {
 public:
  /// Writes `mcap_path` (when not empty) during the run and `json_path` (when not empty) when
  /// it finishes. Throws std::runtime_error when `mcap_path` cannot be opened.
  SceneRecorder(const scenario::Scenario& scenario, std::size_t run, std::uint64_t seed,
                std::string mcap_path, std::string json_path);
  ~SceneRecorder() override;
  SceneRecorder(const SceneRecorder&) = delete;
  SceneRecorder& operator=(const SceneRecorder&) = delete;

  void started(const scenario::RunSetup& world) override;
  void planned(std::uint32_t robot, double t, const planning::PlanResult& plan) override;
  void sampled(double t, const Points& positions, const metrics::MetricsRecorder& metrics) override;
  void finished(const RunResult& result) override;

  /// Frames recorded so far.
  [[nodiscard]] std::size_t frames() const;

 private:
  const scenario::Scenario& scenario_;
  std::size_t run_;
  std::uint64_t seed_;
  std::string mcap_path_;
  std::string json_path_;
  std::ofstream mcap_file_;
  std::unique_ptr<recording::McapWriter> mcap_;
  std::unique_ptr<recording::SceneRecording> scene_;
  std::vector<recording::TimedPolyline> active_;
  std::vector<bool> has_plan_;
  std::vector<bool> last_failed_;
  std::vector<bool> collided_;
};

/// SceneRecorders for every run of an experiment, writing DIR/scene_<r>.{mcap,json}; the
/// observer_for_run of ExperimentOptions. Thread-safe.
class SceneRecorders {
 public:
  SceneRecorders(const scenario::Scenario& scenario, std::string dir, bool mcap);
  /// The recorder of run r (created on first use; lives as long as this object).
  RunObserver* forRun(std::size_t run, std::uint64_t seed);

 private:
  const scenario::Scenario& scenario_;
  std::string dir_;
  bool mcap_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<SceneRecorder>> recorders_;
};

}  // namespace mrnav::lab
