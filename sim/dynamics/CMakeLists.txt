# World dynamics (docs/physics.md): the Dynamics interface, kinematic and rigid-body (Bullet)
# implementations, simulated dynamic obstacles. Headers are included as "dynamics/<file>.hpp".
mrnav_library(NAME dynamics
  INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/sim
  SOURCES
    dynamics.cpp
    robot_motion.cpp
    kinematic_dynamics.cpp
    dynamic_obstacles.cpp
    motor_model.cpp
    box_merge.cpp
    rigid_body_dynamics.cpp
    make_dynamics.cpp
    checkpoint.cpp
    state_json.cpp
  PUBLIC_DEPS mrnav::scenario mrnav::planning mrnav::splines mrnav::geometry mrnav::map mrnav::core
    nlohmann_json::nlohmann_json
  PRIVATE_DEPS mrnav::prediction mrnav::recording PkgConfig::BULLET)
