# Safety-filter check (docs/control.md): two quadrotors in the rigid-body world fly straight
# desired trajectories through each other (references 0.1 m apart laterally, so their 0.2 m boxes
# would overlap); the planner is bypassed (stack.controller.reference: desired) and only the
# safe controller's SBC keeps them apart. sbc_headon_2_off.yaml is the same run without SBC.
name: stack_sbc_headon_2
description: "Stack: 2 quadrotors head-on in the rigid-body world, planner bypassed, SBC on"
seed: 0
duration: 25.0
replanning_period: 0.1
workspace: {min: [-6, -6, 0], max: [6, 6, 5]}
obstacles:
  kind: empty
prior_map:
  kind: same
robots:
  formation: list
  list:
    - {start: [-3.0, 0.0, 2.0], goal: [3.0, 0.0, 2.0]}
    - {start: [3.0, 0.1, 2.0], goal: [-3.0, 0.1, 2.0]}
  shape: {size: [0.2, 0.2, 0.2]}
  max_derivative: [2.0, 4.0]
  continuity: 1
desired:
  kind: straight
  speed: 1.0
planner:
  name: rlss
metrics:
  goal_reach_distance: 0.25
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
    end_linger_s: 1.0
  controller:
    sbc: true
    reference: desired
    safety:
      max_acceleration: 2.0
      gamma: 0.2
      margin: 0.1
      sensing_range: 5.0
