# Rigid-body check (docs/physics.md, docs/stack.md): one quadrotor starts resting on the floor
# plane (its 0.2 m box touches z = 0), takes off over a 0.6 m wall (0.2 m thick) that spans the
# workspace, and lands behind it. RLSS plans in its medium_horizon_planner process from the
# projected odometry (App. C.5.1) along the desired trajectory (the shortest path over the wall,
# timed at 0.5 m/s); the safe controller (Lee + SBC) flies the plans on the Bullet dynamics.
# Landing: the goal is 2 cm above resting on the floor (box bottom at z = 0.02 m), because RLSS
# selects goals at least planner.rlss.safety_distance from the workspace faces (goal selection,
# eq. 4.9) and the floor is the workspace's bottom face; safety_distance is 0.01 m here.
# tests/system/safe_controller_test.py (`--case physics_1`) asserts on the run. The batch lab
# flies the same quadrotor: mrnav-experiment run deploy/scenarios/stack/physics_1.yaml.
name: stack_physics_1
description: "Stack: 1 quadrotor, rigid-body world, RLSS planner, take-off from the floor, over a wall, landing"
seed: 0
duration: 30.0
replanning_period: 0.1
workspace: {min: [-4, -2, 0], max: [4, 2, 3]}
obstacles:
  kind: boxes
  resolution: 0.1
  boxes:
    - {min: [-0.1, -2.0, 0.0], max: [0.1, 2.0, 0.6]}
prior_map:
  kind: same
robots:
  formation: list
  list:
    - {start: [-2.5, 0.0, 0.1], goal: [2.5, 0.0, 0.12]}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [2.0, 4.0]
  continuity: 1
desired:
  kind: shortest_path
  speed: 0.5
  grid_step: 0.5
  clearance: 0.0
  shortcut: true
planner:
  name: rlss
  rlss:
    planning_horizon: 3.0
    search_step: 0.5
    safety_duration: 0.11
    safety_distance: 0.01
    obstacle_check_distance: 1.0
    robot_check_distance: 2.0
    bezier_degree: 8
simulation:
  dynamics: rigid_body
metrics:
  # At the goal = within 5 cm of the goal 2 cm above the floor, i.e. landed.
  goal_reach_distance: 0.05
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false
stack:
  world:
    dynamics: rigid_body
    step_s: 0.01
    real_time_factor: 1.0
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
