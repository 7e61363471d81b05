# Table 6.16 exp. 93: single robot, rho 0.0, 15 dynamic obstacles
# (Sec. 6.4.3). Rows: --planner dream | sbc | rlss (RMADER is quoted from the text,
# docs/results/dream.md). The dissertation ran this experiment 250 times: --runs 250.
# SBC rows use robots of [0.1, 0.2] m (Sec. 6.4.3.3): add
#   --set robots.shape.size=[0.1,0.1,0.1] --set robots.shape.size_max=[0.2,0.2,0.2]
# (tools/experiment/reproduce_dream.sh does). Baseline comparisons use non-interactive dynamic
# obstacles (Sec. 6.4.3.1), so the repulsion strength is 0.
name: table6_16_exp93
description: "Table 6.16 exp. 93: single robot, rho 0.0, 15 dynamic obstacles"
seed: 0
duration: 120.0
replanning_period: 0.4     # the longest per-robot period (RLSS's safety duration covers it)
workspace: {min: [-25, -25, 0], max: [25, 25, 6]}
obstacles:
  kind: empty
  resolution: 0.5
prior_map:
  kind: same
robots:
  formation: circle
  # Sec. 6.4.1.4: robot 0 at a random angle on the 21.5 m circle at 2.5 m, the others equally
  # spaced, goals antipodal.
  circle: {count: 1, radius: 21.5, height: 2.5, random_phase: true}
  shape: {size: [0.2, 0.2, 0.2], size_max: [0.3, 0.3, 0.3]}  # each edge uniform in [0.2, 0.3] m
  max_derivative: [10.0, 15.0]   # gamma_1 = 10 m/s, gamma_2 = 15 m/s^2 (Sec. 6.4.2.3)
  continuity: 2                  # c = 2 (Sec. 6.4.2.2)
desired:
  kind: shortest_path            # the "with prior" strategy (Sec. 6.4.2.1)
  speed: 1.6667                  # a third of the search's maximum speed 5 m/s
  grid_step: 0.5
  shortcut: true
  clearance: 0.3                 # margin around the robot shape: paths hugging trees stall the planners
dynamic_obstacles:
  count: 15
  size_min: [1.0, 1.0, 1.0]      # edges uniform in [1, 4] m (Sec. 6.4.1.4)
  size_max: [4.0, 4.0, 4.0]
  spawn: {min: [-12, -12, -2], max: [12, 12, 6]}
  goals: {min: [-12, -12, -2], max: [12, 12, 6]}
  rotation_centers: {min: [-0.5, -0.5, 0], max: [0.5, 0.5, 6]}
  movements: [goal_attractive, constant_velocity, rotating]
  desired_speed: 0.5             # s^ uniform in [0.5, 1.0] m/s (Sec. 6.4.2.5)
  desired_speed_max: 1.0
  repulsion_strength: 0.0        # not interactive (Sec. 6.4.3.1)
  decision_period_min: 0.1       # re-decision period uniform in [0.1, 0.5] s
  decision_period_max: 0.5
sensing:
  noise_covariance: [0, 0, 0, 0, 0, 0]   # Sigma = 0 (Table 6.11 studies it)
  shape_noise_std: 0.0                   # sigma = 0
  rate: 10.0
  static_map: []                         # the real map (Table 6.13 studies imperfections)
planner:
  name: rlss
  rlss:
    planning_horizon: 2.5          # tau = 2.5 s (Sec. 6.4.2.9)
    search_step: 0.5
    obstacle_check_distance: 2.0
    robot_check_distance: 6.0      # dynamic obstacles are sensed as robots up to 4 m wide
    bezier_degree: 12
    safety_duration: 0.44          # >= the longest planning period 0.4 s
    max_search_expansions: 20000
  async_rlss: {safety_duration: 0.44}   # not a row of these tables; loadable with the same period
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false         # deadlock = not at the goal when the run ends (Sec. 6.4.1.3)
simulation:
  asynchrony:
    enabled: true
    period_min: 0.2                # per-robot replanning period uniform in [0.2, 0.4] s
    period_max: 0.4
    phase: random
    planning_duration: 0.0         # planning time does not delay execution
  communication: {mean_delay: 0.0, drop_probability: 0.0}
