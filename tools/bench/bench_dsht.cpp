// DSHT bookkeeping benchmark (Sec. 5.5, 5.6.2): one robot with 31 teammates sensed at 30 Hz, each
// teammate's success signal arriving once per second with a stamp 0.5 s old, so every trajectory
// holds 15-45 frames in steady state. Teammates move every frame (no two consecutive planes are
// equal, so runs never merge: the worst case for memory and extraction). The per_teammate
// counter is the time per teammate per update.

#include "geometry/aligned_box.hpp"
#include "planning/dsht/hyperplane_trajectories.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

namespace {

using mrnav::RobotId;
using mrnav::Vector3;
using mrnav::geometry::AlignedBox;
namespace dsht = mrnav::planning::dsht;

constexpr int kTeammates = 31;
constexpr double kRate = 30.0;
constexpr int kFramesPerSignal = 30;  // 1 Hz planning
constexpr int kSignalAge = 15;        // 0.5 s between information time and arrival
constexpr int kFramesPerPool = 512;

// Positions of the ego (index 0) and 31 teammates for kFramesPerPool frames: a random walk in a
// 20 m cube, seed 16, 0.3 m cubes.
struct World {
  std::vector<std::vector<AlignedBox>> boxes;  // [frame][robot]
};

const World& world() {
  static const World w = [] {
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> start(0.0, 20.0);
    std::normal_distribution<double> step(0.0, 0.02);
    std::vector<Vector3> p(kTeammates + 1);
    for (Vector3& q : p) {
      q = Vector3(start(rng), start(rng), start(rng));
    }
    World out;
    for (int k = 0; k < kFramesPerPool; ++k) {
      std::vector<AlignedBox> frame;
      for (Vector3& q : p) {
        q += Vector3(step(rng), step(rng), step(rng));
        frame.push_back(AlignedBox::fromCenterSize(q, Vector3::Constant(0.3)));
      }
      out.boxes.push_back(std::move(frame));
    }
    return out;
  }();
  return w;
}

dsht::DshtConfig benchConfig(dsht::SeparatorKind separator) {
  dsht::DshtConfig config;
  config.detection_rate = kRate;
  config.separator = separator;
  return config;
}

// Teammate j's signal, stamped kSignalAge frames ago, arrives at frames = j (mod 30): the
// arrivals are phase-shifted across the team.
void deliverSignal(dsht::HyperplaneTrajectories& book, long frame, int j) {
  if (frame % kFramesPerSignal == j % kFramesPerSignal && frame >= kSignalAge) {
    benchmark::DoNotOptimize(book.onSuccessSignal(
        {RobotId{static_cast<std::uint32_t>(j)}, static_cast<double>(frame - kSignalAge) / kRate}));
  }
}

// One detection frame: every teammate's sample and the success signals due at this frame.
void frameUpdate(dsht::HyperplaneTrajectories& book, long frame) {
  const std::vector<AlignedBox>& boxes =
      world().boxes[static_cast<std::size_t>(frame % kFramesPerPool)];
  const double time = static_cast<double>(frame) / kRate;
  for (int j = 1; j <= kTeammates; ++j) {
    benchmark::DoNotOptimize(
        book.addSample(time, RobotId{static_cast<std::uint32_t>(j)}, boxes[0],
                       boxes[static_cast<std::size_t>(j)]));
    deliverSignal(book, frame, j);
  }
}

void setCounters(benchmark::State& state, double updates_per_iteration) {
  state.counters["per_teammate"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * updates_per_iteration,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Steady state: 120 frames (4 s) of warm-up so that every trajectory is pruned by signals.
long warmUp(dsht::HyperplaneTrajectories& book) {
  long frame = 0;
  for (; frame < 120; ++frame) {
    frameUpdate(book, frame);
  }
  return frame;
}

// Sample + signal handling for 31 teammates per iteration (one frame), Omega included.
void BM_DshtFrameUpdate(benchmark::State& state) {
  const auto separator = static_cast<dsht::SeparatorKind>(state.range(0));
  dsht::HyperplaneTrajectories book(RobotId{0}, benchConfig(separator));
  long frame = warmUp(book);
  for (auto _ : state) {
    frameUpdate(book, frame++);
  }
  state.SetLabel(dsht::toString(separator));
  setCounters(state, kTeammates);
}
BENCHMARK(BM_DshtFrameUpdate)
    ->Arg(static_cast<int>(dsht::SeparatorKind::kSvm))
    ->Arg(static_cast<int>(dsht::SeparatorKind::kVoronoi));

// Bookkeeping alone: addPlane with precomputed planes (Omega excluded) and the signals.
void BM_DshtBookkeeping(benchmark::State& state) {
  dsht::HyperplaneTrajectories book(RobotId{0}, benchConfig(dsht::SeparatorKind::kSvm));
  std::vector<std::vector<mrnav::geometry::Hyperplane>> planes;
  for (int k = 0; k < kFramesPerPool; ++k) {
    std::vector<mrnav::geometry::Hyperplane> frame_planes;
    const auto& boxes = world().boxes[static_cast<std::size_t>(k)];
    for (int j = 1; j <= kTeammates; ++j) {
      frame_planes.push_back(dsht::mutualSeparation(dsht::SeparatorKind::kSvm, RobotId{0}, boxes[0],
                                                    RobotId{static_cast<std::uint32_t>(j)},
                                                    boxes[static_cast<std::size_t>(j)])
                                 .plane);
    }
    planes.push_back(std::move(frame_planes));
  }
  long frame = 0;
  const auto step = [&] {
    const double time = static_cast<double>(frame) / kRate;
    const auto& frame_planes = planes[static_cast<std::size_t>(frame % kFramesPerPool)];
    for (int j = 1; j <= kTeammates; ++j) {
      benchmark::DoNotOptimize(book.addPlane(time, RobotId{static_cast<std::uint32_t>(j)},
                                             frame_planes[static_cast<std::size_t>(j - 1)]));
      deliverSignal(book, frame, j);
    }
    ++frame;
  };
  while (frame < 120) {
    step();
  }
  for (auto _ : state) {
    step();
  }
  setCounters(state, kTeammates);
}
BENCHMARK(BM_DshtBookkeeping);

// Active-set extraction alone (into a reused ActiveSet), in the steady state of the update loop.
void BM_DshtActiveSet(benchmark::State& state) {
  dsht::HyperplaneTrajectories book(RobotId{0}, benchConfig(dsht::SeparatorKind::kSvm));
  const long frame = warmUp(book);
  dsht::ActiveSet out;
  const double now = static_cast<double>(frame - 1) / kRate;
  for (auto _ : state) {
    book.activeSet(now, out);
    benchmark::DoNotOptimize(out.constraints.data());
  }
  state.counters["constraints"] = static_cast<double>(out.constraints.size());
  setCounters(state, kTeammates);
}
BENCHMARK(BM_DshtActiveSet);

// The full 30 Hz cycle: one frame update (31 samples with Omega, signals) and one extraction, as
// a planner service that plans at every frame would do.
void BM_DshtFrameUpdateAndActiveSet(benchmark::State& state) {
  const auto separator = static_cast<dsht::SeparatorKind>(state.range(0));
  dsht::HyperplaneTrajectories book(RobotId{0}, benchConfig(separator));
  long frame = warmUp(book);
  dsht::ActiveSet out;
  std::size_t constraints = 0;
  for (auto _ : state) {
    frameUpdate(book, frame);
    book.activeSet(static_cast<double>(frame) / kRate, out);
    constraints += out.constraints.size();
    ++frame;
  }
  state.SetLabel(dsht::toString(separator));
  state.counters["constraints"] =
      static_cast<double>(constraints) / static_cast<double>(state.iterations());
  setCounters(state, kTeammates);
}
BENCHMARK(BM_DshtFrameUpdateAndActiveSet)
    ->Arg(static_cast<int>(dsht::SeparatorKind::kSvm))
    ->Arg(static_cast<int>(dsht::SeparatorKind::kVoronoi));

}  // namespace
