#pragma once
/// Scenario sections of the Ch. 6 world (Sec. 6.4.1): the dynamic obstacles every run simulates
/// and how robots sense obstacles (noise on dynamic obstacles, imperfections of the static map).
/// The simulators that use them are sim/dynamics (ObstacleSwarm) and the batch lab (sim/lab,
/// docs/lab.md "Dynamic obstacles and sensing").

#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/types.hpp"
#include "prediction/behavior_predictor.hpp"

namespace mrnav::scenario {

/// Axis-aligned box given by its corners [m, world frame].
struct BoxSpec {
  Vector3 min{Vector3::Zero()};  ///< minimum corner [m]
  Vector3 max{Vector3::Zero()};  ///< maximum corner [m], >= min per axis

  template <class V>
  void visitFields(V& v) {
    v("min", min, "minimum corner [m]");
    v("max", max, "maximum corner [m], >= min per axis");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// How dynamic obstacles are drawn (Sec. 6.4.1.4 "Dynamic obstacle randomization"); the lab's
/// `dynamic_obstacles` and the stack's `stack.world.dynamic_obstacles`.
struct DynamicObstaclesConfig {
  int count{0};                                  ///< number of obstacles #D, >= 0
  Vector3 size_min{Vector3::Constant(1.0)};      ///< smallest box edge per axis [m], > 0 (Sec. 6.4.1.4: 1 m)
  Vector3 size_max{Vector3::Constant(4.0)};      ///< largest box edge per axis [m], >= size_min (4 m)
  /// Initial positions are drawn uniformly in this box (Sec. 6.4.1.4: A = [-12,-12,-2]..[12,12,6]).
  BoxSpec spawn{Vector3(-12, -12, -2), Vector3(12, 12, 6)};
  /// Goals of goal attractive obstacles are drawn uniformly in this box (Sec. 6.4.1.4: A).
  BoxSpec goals{Vector3(-12, -12, -2), Vector3(12, 12, 6)};
  /// Rotation centres of rotating obstacles (Sec. 6.4.1.4: [-0.5,-0.5,0]..[0.5,0.5,6]).
  BoxSpec rotation_centers{Vector3(-0.5, -0.5, 0), Vector3(0.5, 0.5, 6)};
  /// Movement models drawn uniformly per obstacle: goal_attractive, constant_velocity, rotating.
  std::vector<std::string> movements{"goal_attractive", "constant_velocity", "rotating"};
  double desired_speed{0.5};       ///< s^ of every movement model [m/s], >= 0
  /// With a value > desired_speed, s^ is drawn per obstacle uniformly in [desired_speed, this]
  /// (Sec. 6.4.2.5: [0.5, 1.0] m/s) [m/s]; 0 (or <= desired_speed) = every obstacle desired_speed.
  double desired_speed_max{0.0};
  /// f^ of the repulsive interaction [m^3/s], finite: > 0 repels, < 0 attracts the obstacle to
  /// the robots (Table 6.4 exp. 19: -0.5), 0 = no interaction.
  double repulsion_strength{0.5};
  /// With a value other than 0 and > repulsion_strength, f^ is drawn per obstacle uniformly in
  /// [repulsion_strength, this] (Sec. 6.4.2.4: [0.2, 0.5]) [m^3/s]; 0 = every obstacle the same.
  double repulsion_strength_max{0.0};
  double decision_period_min{0.1};  ///< [s], > 0 (Sec. 6.4.1.4: 0.1 s)
  double decision_period_max{0.5};  ///< [s], >= decision_period_min (0.5 s)
  /// Cap on the executed speed [m/s], > 0: the 1/d^2 repulsion is unbounded near a robot.
  double max_speed{5.0};
  int seed_offset{7919};  ///< obstacles are drawn with the run seed plus this offset

  template <class V>
  void visitFields(V& v) {
    v("count", count, "number of dynamic obstacles, >= 0");
    v("size_min", size_min, "smallest box edge per axis [m], > 0");
    v("size_max", size_max, "largest box edge per axis [m], >= size_min");
    v("spawn", spawn, "box initial positions are drawn in [m]");
    v("goals", goals, "box goals of goal attractive obstacles are drawn in [m]");
    v("rotation_centers", rotation_centers, "box rotation centres are drawn in [m]");
    v("movements", movements, "movement models drawn from: goal_attractive, constant_velocity, rotating");
    v("desired_speed", desired_speed, "desired speed of the movement models [m/s], >= 0");
    v("desired_speed_max", desired_speed_max,
      "> desired_speed: per-obstacle desired speed uniform in [desired_speed, this] [m/s]; 0 = fixed");
    v("repulsion_strength", repulsion_strength, "repulsive interaction strength [m^3/s], finite; < 0 attracts, 0 = none");
    v("repulsion_strength_max", repulsion_strength_max,
      "!= 0 and > repulsion_strength: per-obstacle strength uniform in [repulsion_strength, this]; 0 = fixed");
    v("decision_period_min", decision_period_min, "shortest decision period [s], > 0");
    v("decision_period_max", decision_period_max, "longest decision period [s], >= decision_period_min");
    v("max_speed", max_speed, "cap on the executed speed [m/s], > 0");
    v("seed_offset", seed_offset, "added to the run seed for the obstacle draw");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// One of the static-map imperfection operations of Sec. 6.4.1.1 (map::ObstacleMap).
enum class MapOperationKind {
  kIncreaseUncertainty,  ///< increaseUncertainty: p -> uniform between 0.5 and p ("I")
  kLeak,                 ///< leakObstacles(p_leak): leak to a neighbour voxel ("L(p)")
  kDelete,               ///< deleteObstacles: delete with the non-existence probability ("D")
};
[[nodiscard]] const char* toString(MapOperationKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, MapOperationKind& kind);

/// One step of the imperfection sequence applied to the map the planners get.
struct MapOperation {
  MapOperationKind kind{MapOperationKind::kLeak};  ///< increase_uncertainty | leak | delete
  double probability{0.2};  ///< p_leak of `leak`, in [0, 1]; unused otherwise
  int repeat{1};            ///< applications in a row (L(p)^n), in [1, 100]

  template <class V>
  void visitFields(V& v) {
    v("kind", kind, "increase_uncertainty | leak | delete (Sec. 6.4.1.1)");
    v("probability", probability, "p_leak of leak, in [0, 1]");
    v("repeat", repeat, "applications in a row, in [1, 100]");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// How every robot senses obstacles (Sec. 6.4.1.1). The defaults are perfect sensing, the
/// setting of every experiment except Tables 6.11-6.13.
struct SensingConfig {
  /// Diagonal of Sigma_i, the covariance of the zero-mean Gaussian noise added to each sensed
  /// dynamic obstacle's position (first three) and velocity (last three) at every observation
  /// [m^2, m^2, m^2, m^2/s^2, ...], each >= 0 (Table 6.11: Sigma_i = s I_6, s in {0, 0.1, 0.2, 0.5}).
  std::vector<double> noise_covariance{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  /// sigma_i: standard deviation of the zero-mean Gaussian by which each robot inflates (or,
  /// negative, deflates) every half-extent of each dynamic obstacle's box, drawn once per robot,
  /// obstacle and axis [m], >= 0 (Table 6.11: 0 .. 0.5).
  double shape_noise_std{0.0};
  /// Margin each robot adds to every half-extent of each sensed dynamic obstacle's box before
  /// planning [m], finite and >= 0: the inflation against unmodelled sensing error of Sec.
  /// 6.4.2.10 (Table 6.12: 0.2 .. 4.0 m), applied after the shape noise; 0 = none. Collisions
  /// are counted against the true boxes.
  double obstacle_inflation{0.0};
  /// Rate of the observations each robot feeds its behaviour predictor and senses dynamic
  /// obstacles at [Hz], in (0, 1000] (the text does not give one; docs/lab.md).
  double rate{10.0};
  /// Operations applied in order to a copy of the real static map; planners get the result,
  /// collisions are counted against the real map (Sec. 6.4.2.11). Empty = the real map.
  std::vector<MapOperation> static_map;
  /// The behaviour predictors every robot runs on its observations (Sec. 6.4.1.2), for planners
  /// that read predictions (planning::DynamicObstacleInput::kPredicted).
  prediction::PredictorConfig predictor;
  int seed_offset{104729};  ///< noise and map operations draw with the run seed plus this offset

  template <class V>
  void visitFields(V& v) {
    v("noise_covariance", noise_covariance,
      "diagonal of Sigma (position x,y,z then velocity x,y,z), each >= 0 [m^2, m^2/s^2]");
    v("shape_noise_std", shape_noise_std, "sigma: std of the per-axis box inflation [m], >= 0");
    v("obstacle_inflation", obstacle_inflation,
      "margin added to every half-extent of each sensed dynamic obstacle box [m], >= 0");
    v("rate", rate, "observation rate of dynamic obstacles [Hz], in (0, 1000]");
    v("static_map", static_map, "imperfection operations applied to the planners' static map");
    v("predictor", predictor, "behaviour predictor parameters (Sec. 6.4.1.2)");
    v("seed_offset", seed_offset, "added to the run seed for sensing noise and map operations");
  }
  void validate(core::Violations& out, const std::string& path) const;
  /// Whether any noise or map operation is configured.
  [[nodiscard]] bool perfect() const;
};

}  // namespace mrnav::scenario
