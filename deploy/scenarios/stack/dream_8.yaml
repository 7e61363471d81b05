# DREAM stack scenario (docs/stack.md, "DREAM stack"; docs/dream.md, "In the stack"): 8 robots
# on a circle of radius 11 m swap to antipodal points through a forest with 25 interactive dynamic
# obstacles. Each robot runs DREAM (Ch. 6) in its medium_horizon_planner process, fed by its own
# behavior_predictor process; teammates are avoided through SVM DSHTs (Sec. 5.5) whose success
# signals travel over the radio. Made for
#   deploy/launch.sh deploy/scenarios/stack/dream_8.yaml --transport udp --link lossy
# (mean delay 1 s, drop probability 0.25 on the radio, Sec. 6.4.1.5); the batch lab runs the same
# world with the same communication model:
#   build/bin/mrnav-experiment run deploy/scenarios/stack/dream_8.yaml --runs 3 --jobs 1
# The lab's obstacles (`dynamic_obstacles`) and the stack world's (`stack.world.dynamic_obstacles`)
# are one YAML anchor, as are the lab's predictor (`sensing.predictor`) and the stack's
# (`stack.predictor.fit`), so both simulate and predict the same obstacles.
name: stack_dream_8
description: "Stack: 8-robot antipodal swap through a forest with 25 interactive dynamic obstacles, DREAM planners and behaviour predictors over Fast DDS"
seed: 0
duration: 45.0
replanning_period: 0.2
workspace: {min: [-14, -14, 0], max: [14, 14, 6]}
obstacles:
  kind: forest
  forest:
    forest_radius: 8.0
    density: 0.1          # rho (Sec. 6.4.1.4 studies 0.1 - 0.3)
    tree_radius: 0.5
    tree_height: 6.0
    resolution: 0.5
prior_map:
  kind: same
robots:
  formation: circle
  circle: {count: 8, radius: 11.0, height: 2.5}
  shape: {size: [0.2, 0.2, 0.2], size_max: [0.3, 0.3, 0.3]}  # each edge uniform in [0.2, 0.3] m
  max_derivative: [10.0, 15.0]   # gamma_1, gamma_2 (Sec. 6.4.2.3)
  continuity: 2
desired:
  kind: shortest_path
  speed: 1.6667
  grid_step: 0.5
  shortcut: true
  clearance: 0.3
# Interactive obstacles: every one is repelled by the robots (Sec. 6.4.1.1, repulsion f in [1, 3]).
dynamic_obstacles: &dynamic_obstacles
  count: 25
  size_min: [1.0, 1.0, 1.0]
  size_max: [2.0, 2.0, 2.0]
  spawn: {min: [-7, -7, 0], max: [7, 7, 5]}
  goals: {min: [-7, -7, 0], max: [7, 7, 5]}
  rotation_centers: {min: [-0.5, -0.5, 0], max: [0.5, 0.5, 5]}
  movements: [goal_attractive, constant_velocity, rotating]
  desired_speed: 0.5
  desired_speed_max: 1.0
  repulsion_strength: 1.0
  repulsion_strength_max: 3.0
  decision_period_min: 0.1
  decision_period_max: 0.5
sensing:
  noise_covariance: [0, 0, 0, 0, 0, 0]   # the stack's world publishes true states
  shape_noise_std: 0.0
  rate: 10.0                             # = 1 / stack.predictor.sensing_period_s
  static_map: []
  predictor: &predictor
    goal_box_min: [-7, -7, 0]            # the obstacles' goal box
    goal_box_max: [7, 7, 5]
    rotation_center_box_min: [-7, -7, 0]
    rotation_center_box_max: [7, 7, 5]
planner:
  name: dream
  # For comparison runs with planner.name rlss or async_rlss (RLSS needs safety_duration >=
  # replanning_period).
  rlss: {safety_duration: 0.2}
  async_rlss: {safety_duration: 0.2}
metrics:
  goal_reach_distance: 0.25
  deadlock_window: 1.0
  deadlock_distance: 0.01
  stop_when_settled: false
simulation:
  # The radio of --link lossy: delta = 1 s, kappa = 0.25 (deploy/qos/link_lossy.xml).
  communication: {mean_delay: 1.0, drop_probability: 0.25}
  # The stack's planners all start at k * replanning_period on the sim clock and plan from the
  # state one planning lag (stack.planner.planning_lag_s, 0.2 s) ahead with what they sensed at
  # the start; the lab models that lag with d = 0.19 s (d must stay below the period).
  asynchrony: {enabled: true, phase: zero, planning_duration: 0.19}
stack:
  world:
    dynamics: kinematic
    step_s: 0.01
    real_time_factor: 0.2
    odometry_period_s: 0.02
    start_timeout_s: 120.0
    trajectory_topic: reference
    end_linger_s: 1.0
    dynamic_obstacles: *dynamic_obstacles
  planner:
    planning_lag_s: 0.2
    projection_tolerance_m: 0.05
    teammate_timeout_s: 2.0
    prediction_timeout_s: 0.5
  predictor:
    sensing_period_s: 0.1
    fit: *predictor
