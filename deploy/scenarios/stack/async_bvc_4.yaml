# Stack system-test scenario of the DSHT issue (tests/system/dsht_stack_test.py): 4 robots on a
# circle of radius 4 m swap to antipodal points through the centre in the kinematic world, each
# running AsyncBVC (BVC with DSHT teammate constraints, Sec. 5.6.2) in its own
# medium_horizon_planner process; the planning-success signals cross the radio (--link, the test
# uses the 50 %-drop profile deploy/qos/link_drop50.xml). No static obstacles (BVC has none).
name: stack_async_bvc_4
description: "Stack: 4-robot circle swap, kinematic world, AsyncBVC planners over Fast DDS"
seed: 0
duration: 40.0
replanning_period: 0.2
workspace: {min: [-6, -6, 0], max: [6, 6, 5]}
obstacles: {kind: empty}
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 4, radius: 4.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [2.0, 4.0]
  continuity: 1
desired:
  kind: straight
  speed: 1.2
planner:
  name: async_bvc
  # Sec. 5.6.3's MPC (20 steps of 0.2 s, lambda = 2, theta = 1); spheres of 0.25 m around the
  # 0.17 m enclosing sphere of the cube leave a tracking margin; the right-hand rule and the
  # buffer relaxation as in the Table 5.2 scenarios (docs/results/dsht.md).
  async_bvc: {robot_radius: 0.25, right_hand_offset: 1.5, relax_violated_buffers: true}
  # For comparison runs with planner.name rlss or async_rlss (RLSS needs safety_duration >=
  # replanning_period).
  rlss: {safety_duration: 0.2}
  async_rlss: {safety_duration: 0.2}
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
