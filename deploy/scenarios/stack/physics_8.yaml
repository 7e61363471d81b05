# Rigid-body stack (docs/stack.md, "Rigid-body stack"): the kinematic_8 circle swap (8 robots on
# a circle of radius 4 m to antipodal points, two pillars near the straight paths) with Bullet
# quadrotors. Each robot runs async RLSS (RLSS with DSHT teammate constraints, Ch. 5) in its
# medium_horizon_planner process and Lee + SBC in its safe_controller process; the planners
# exchange planning-success signals over the radio and the world steps in lock-step with the
# controllers. The planner's projection tolerance matches the controller's tracking error
# (docs/stack.md). The batch lab flies the same quadrotors (simulation.dynamics: rigid_body, the
# vehicles and controllers of `stack:`): mrnav-experiment run deploy/scenarios/stack/physics_8.yaml.
name: stack_physics_8
description: "Stack: 8-robot circle swap, rigid-body world, async RLSS planners and Lee + SBC controllers over Fast DDS"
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
  # The synchronous RLSS of Ch. 4 (`planner.name: rlss`), for comparison.
  rlss:
    planning_horizon: 3.0
    search_step: 0.5
    safety_duration: 0.11
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 8
# DSHT frames at 10 Hz (every 10th world publication in the stack), as kinematic_8; the lab
# flies rigid bodies too.
simulation:
  dsht: {detection_rate: 10.0}
  dynamics: rigid_body
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false
stack:
  world:
    dynamics: rigid_body
    step_s: 0.01
    real_time_factor: 0.5
    lock_step: true
    odometry_period_s: 0.01
    start_timeout_s: 60.0
    trajectory_topic: reference
    end_linger_s: 1.0
  planner:
    planning_lag_s: 0.1
    projection_tolerance_m: 0.1
    teammate_timeout_s: 2.0
  controller:
    sbc: true
    reference: reference
    safety:
      max_acceleration: 2.0
      gamma: 0.2
      margin: 0.1
      sensing_range: 5.0
