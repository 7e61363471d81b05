# Table 5.2 experiment 3: AsyncBVC under a best-effort medium (Sec. 5.6.6), planning at
# 1 Hz with random phases, mean delay 1 s, drop probability 0.1. U = infinity as in the text
# (--set simulation.dsht.max_success_interval=U sets a bound).
name: table5_2_exp3
description: "Table 5.2 experiment 3: mean delay 1 s, drop probability 0.1"
seed: 0
duration: 300.0
replanning_period: 1.0
workspace: {min: [-15, -15, 0], max: [15, 15, 10]}
obstacles: {kind: empty}
robots:
  # Sec. 5.6.3: four robots on a square, opposite robots swap. The true shape is a 0.31 m cube
  # (inside the 0.27 m AscTec Hummingbird sphere); the planners' spheres are 0.4 m.
  formation: circle
  circle: {count: 4, radius: 10.0, height: 5.0, start_jitter: 0.05}  # breaks the exact symmetry
  shape: {size: [0.31, 0.31, 0.31]}
  # Norm limits whose inscribed boxes are the text's per-axis 2 m/s and 5 m/s^2 (x sqrt 3).
  max_derivative: [3.4642, 8.6603]
  continuity: 1       # double integrator (Sec. 5.6.3)
desired:
  kind: straight
  speed: 2.0
planner:
  name: async_bvc
  bvc: {robot_radius: 0.4, right_hand_offset: 2.0}
  # stall_climb (not in the text) opens the standoffs the right-hand rule leaves: docs/ebvc.md
  async_bvc: {robot_radius: 0.4, right_hand_offset: 3.0, stall_climb: 1.5, relax_violated_buffers: true}
  rlss: {safety_duration: 1.1}        # RLSS needs >= replanning_period
  # no route reuse while stalled: with the first piece covering the whole period, a reused
  # route can hold a late robot in a fixed point of the replanning (docs/results/dsht.md)
  async_rlss: {safety_duration: 1.1, stall_path_hysteresis: 0.0}
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false   # a robot may wait long for signals and then go on (Table 5.2)
simulation:
  asynchrony:
    enabled: true
    period_min: 0.0        # = replanning_period for every robot
    period_max: 0.0
    phase: random          # start mismatch up to one period (Sec. 5.6.5)
    planning_duration: 0.1 # the text's planning never took longer than 100 ms
  communication: {mean_delay: 1.0, drop_probability: 0.1}
  dsht: {detection_rate: 30.0, capacity_per_teammate: 900, max_success_interval: 0.0, repeat_signals: false}
stack:
  # The multi-process stack (deploy/launch.sh, docs/results/dsht.md "Table 5.1 and 5.2 in the
  # stack"): kinematic world (robots execute their plans exactly, as in the lab) in real time;
  # planning at the row's rate with the lab's seeded random phases (simulation.asynchrony), plans
  # in effect 0.1 s after they start (the lab's planning_duration: the text's plans never took
  # longer than 100 ms; a plan that finishes later is dropped as late); DSHT frames every second
  # world publication (25 Hz; the lab's 30 Hz is not a divisor of the 50 Hz publications); the
  # success signals on the radio (--link: the row's profile in deploy/qos/link_table5_2.xml).
  world:
    dynamics: kinematic
    step_s: 0.01
    real_time_factor: 1.0
    odometry_period_s: 0.02
    start_timeout_s: 60.0
    trajectory_topic: reference
    end_linger_s: 1.0
  planner:
    planning_lag_s: 0.1
    projection_tolerance_m: 0.05
    teammate_timeout_s: 2.0
