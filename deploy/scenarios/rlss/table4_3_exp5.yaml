# Table 4.3, experiment 5: map forest, prior map empty, velocity continuity (Sec. 4.6.3.3).
# 32 robots on a circle of radius 20 m swap to antipodal points; desired trajectories are
# single-agent shortest paths on the prior map (straight lines when it is empty), timed by
# length / maximum speed. Run eBVC on the same scenario with --planner ebvc.
name: table4_3_exp5
description: "Table 4.3 experiment 5: forest map, empty prior map, velocity continuity"
seed: 0
duration: 120.0
replanning_period: 0.1
workspace: {min: [-25, -25, 0], max: [25, 25, 5]}
obstacles:
  kind: forest
  forest:
    forest_radius: 15.0   # Sec. 4.6.3.3: radius-15 m forest
    density: 0.1          # 10 % occupancy
    tree_radius: 0.5      # trees are cylinders of radius 0.5 m
    resolution: 0.5       # octree resolution (Sec. 4.6.1)
prior_map:
  kind: empty
robots:
  formation: circle
  circle: {count: 32, radius: 20.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [3.67, 4.88]
  continuity: 1
desired:
  kind: shortest_path
  speed: 0.0          # 0 = maximum speed gamma_1
  grid_step: 0.77     # RLSS discrete search step
planner:
  name: rlss
  rlss:
    planning_horizon: 5.0
    search_step: 0.77
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 12
    max_search_expansions: 20000  # 5000 left a robot stuck in a tree pocket (docs/rlss.md)
  ebvc:
    horizon_steps: 50
    time_step: 0.1
    first_goal_weight: 120.0
    goal_weight: 20.0
    input_weight: 1.0
    obstacle_check_distance: 2.0
    robot_check_distance: 2.0
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: true
