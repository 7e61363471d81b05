# Compose smoke-test scenario (deploy/compose-smoke.sh, docs/deploy.md): 2 robots on a circle
# of radius 3 m swap to antipodal points in the kinematic world, each running RLSS in its own
# container; the two pillars of kinematic_8.yaml stay near the straight paths.
name: stack_kinematic_2
description: "Stack: 2-robot circle swap, kinematic world, RLSS planners over Fast DDS"
seed: 0
duration: 40.0
replanning_period: 0.1
workspace: {min: [-6, -6, 0], max: [6, 6, 5]}
obstacles:
  kind: boxes
  resolution: 0.1
  boxes:
    - {min: [1.6, 0.7, 0.0], max: [2.0, 1.1, 4.0]}
    - {min: [-2.0, -1.1, 0.0], max: [-1.6, -0.7, 4.0]}
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 2, radius: 3.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [2.0, 4.0]
  continuity: 1
desired:
  kind: straight
  speed: 1.2
planner:
  name: rlss
  rlss:
    planning_horizon: 3.0
    search_step: 0.5
    safety_duration: 0.11
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 8
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false
stack:
  world:
    step_s: 0.01
    real_time_factor: 0.5
    odometry_period_s: 0.02
    start_timeout_s: 60.0
    trajectory_topic: reference
    end_linger_s: 1.0
  planner:
    planning_lag_s: 0.1
    projection_tolerance_m: 0.05
    teammate_timeout_s: 2.0
