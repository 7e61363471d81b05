# Table 4.2 ablation: RLSS w/o pref. dist. (Sec. 4.6.2). Ten random mazes: run with --runs 10
# (run r uses seed 0 + r). Straight desired trajectories timed by length / maximum speed,
# continuity up to velocity, sigma = 0.77 m, o~ = 1.0 m, r~ = 2.0 m, h = 12.
name: table4_2_no_pref
description: "Table 4.2: RLSS w/o pref. dist."
seed: 0
duration: 120.0
replanning_period: 0.1
workspace: {min: [-25, -25, 0], max: [25, 25, 5]}
obstacles:
  kind: maze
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
  kind: empty
robots:
  formation: circle
  circle: {count: 32, radius: 20.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [3.67, 4.88]
  continuity: 1
desired:
  kind: straight
  speed: 0.0
planner:
  name: rlss
  rlss:
    planning_horizon: 5.0
    search_step: 0.77
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 12
    prepend: true
    preferred_distance_cost: false
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: true
