# Stack system-test scenario (tests/system, docs/deploy.md): 8 robots on a circle of radius 4 m
# swap to antipodal points through the centre in the kinematic world, each running async RLSS
# (RLSS with DSHT teammate constraints, Ch. 5) in its own medium_horizon_planner process; the
# planners exchange planning-success signals over the radio (--link). Two pillars near the straight paths make the planners use
# the static map. Small enough to finish in well under a minute of wall time on 2 cores.
name: stack_kinematic_8
description: "Stack: 8-robot circle swap, kinematic world, async RLSS planners over Fast DDS"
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
  circle: {count: 8, radius: 4.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [2.0, 4.0]
  continuity: 1
desired:
  kind: straight
  speed: 1.2
planner:
  name: async_rlss
  async_rlss:
    planning_horizon: 3.0
    search_step: 0.5
    safety_duration: 0.11
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 8
  # The synchronous RLSS of Ch. 4 (`--set planner.name=rlss`), for comparison.
  rlss:
    planning_horizon: 3.0
    search_step: 0.5
    safety_duration: 0.11
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 8
# DSHT frames at 10 Hz, in the lab and the stack (there every 5th world publication): fewer
# planes per QP than at 30 or 50 Hz.
simulation:
  dsht: {detection_rate: 10.0}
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
