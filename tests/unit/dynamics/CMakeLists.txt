mrnav_unit_test(NAME dynamics
  SOURCES robot_motion_test.cpp kinematic_dynamics_test.cpp motor_model_test.cpp rigid_body_dynamics_test.cpp
          dynamic_obstacles_test.cpp box_merge_test.cpp collision_accounting_test.cpp
          checkpoint_test.cpp rigid_body_checkpoint_test.cpp
  DEPS mrnav::dynamics mrnav::metrics mrnav::prediction mrnav::scenario mrnav::map)
