# Replay-page test scenario (tests/viewer): 4 robots swap across a circle of radius 2 m with
# eBVC told to ignore teammates (robot_check_distance 0: only already-overlapping robots give a
# Voronoi face), so they meet in the centre and collide deterministically. One pillar beside the
# paths gives the page an obstacle to draw.
name: viewer_collision
description: "4 robots meet head-on in the centre: deterministic teammate collisions"
seed: 3
duration: 6.0
replanning_period: 0.1
workspace: {min: [-3, -3, 0], max: [3, 3, 3]}
obstacles:
  kind: boxes
  resolution: 0.25
  boxes:
    - {min: [1.0, 1.0, 0.0], max: [1.5, 1.5, 2.5]}
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 4, radius: 2.0, height: 1.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [1.5, 3.0]
  continuity: 1
desired:
  kind: straight
  speed: 1.0
planner:
  name: ebvc
  ebvc:
    horizon_steps: 20
    robot_check_distance: 0.0
metrics:
  goal_reach_distance: 0.25
