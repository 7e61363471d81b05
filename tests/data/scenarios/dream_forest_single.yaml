# DREAM smoke scenario: one robot crosses a small random forest (Sec. 6.4.1.4 trees: 6 m high,
# radius 0.5 m, 0.5 m octree, rho = 0.1) with the limits of Sec. 6.4.2.1 (c = 2, 10 m/s,
# 15 m/s^2) and a desired shortest path flown at a third of gamma~_1 (Sec. 6.4.2.1). Static
# obstacles only: the lab's dynamic obstacles come with the DREAM scenario tables.
name: dream_forest_single
description: "DREAM, 1 robot, small forest, static obstacles"
seed: 3
duration: 25.0
replanning_period: 0.1
workspace: {min: [-10, -10, 0], max: [10, 10, 6]}
obstacles:
  kind: forest
  robot_clearance: 0.5
  forest:
    forest_radius: 5.0
    density: 0.1
    tree_radius: 0.5
    tree_height: 6.0
    resolution: 0.5
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 1, radius: 8.0, height: 2.5, phase_deg: 10.0}
  shape: {size: [0.25, 0.25, 0.25]}
  max_derivative: [10.0, 15.0]
  continuity: 2
desired:
  kind: shortest_path
  speed: 1.6667
  grid_step: 0.5
planner:
  name: dream
metrics:
  goal_reach_distance: 0.3
