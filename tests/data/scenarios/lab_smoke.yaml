# Small, fast scenario for tests: 4 robots swap through a small forest.
name: lab_smoke
description: "4 robots, small forest, short duration"
seed: 1
duration: 12.0
replanning_period: 0.1
workspace: {min: [-6, -6, 0], max: [6, 6, 3]}
obstacles:
  kind: forest
  robot_clearance: 0.5
  forest:
    forest_radius: 2.5
    density: 0.1
    tree_radius: 0.5
    resolution: 0.5
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 4, radius: 4.0, height: 1.5, phase_deg: 10.0}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [3.67, 4.88]
  continuity: 1
desired:
  kind: shortest_path
  grid_step: 0.5
planner:
  name: rlss
  rlss:
    bezier_degree: 7
    planning_horizon: 3.0
metrics:
  goal_reach_distance: 0.25
