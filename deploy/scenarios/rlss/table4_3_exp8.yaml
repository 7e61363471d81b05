# Table 4.3, experiment 8: map maze, prior map maze, acceleration continuity (Sec. 4.6.3.3).
# 32 robots on a circle of radius 20 m swap to antipodal points; desired trajectories are
# single-agent shortest paths on the prior map (straight lines when it is empty), timed by
# length / maximum speed. Run eBVC on the same scenario with --planner ebvc.
name: table4_3_exp8
description: "Table 4.3 experiment 8: maze map, maze prior map, acceleration continuity"
seed: 0
duration: 120.0
replanning_period: 0.1
workspace: {min: [-25, -25, 0], max: [25, 25, 5]}
obstacles:
  kind: maze             # maze-like environment with choke regions
  maze:
    cell_count: 10
    cell_size: 3.0
    wall_thickness: 0.5
    door_width: 1.0
    # 3D maze ("3D maze like environments", Sec. 4.6.2): half the wall segments are 3.5 m
    # high and can be flown over; shortest paths average 45.5 m against 40 m straight
    # (docs/map.md "3D mazes"). low_wall_probability: 0 gives the harder 2D maze.
    low_wall_probability: 0.5
    low_wall_height: 3.5
    resolution: 0.5
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 32, radius: 20.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [3.67, 4.88]
  continuity: 2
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
