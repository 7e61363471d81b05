# Process-level system tests (conventions, "Tests"): deploy/launch.sh runs the stack, the test
# asserts on launch.json, processes.json, summary.json and the recording. The runs share the
# machine's CPU, so they hold one resource lock and never overlap each other. Every test runs
# through clean_shutdown.py, which fails it when it leaves a process of the build's executables
# or a stale Fast DDS shared-memory file behind (docs/faults.md, "Clean shutdown").
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(MRNAV_STACK_TARGETS mrnav-world mrnav-medium-horizon-planner mrnav-safe-controller mrnav-record mrnav-report)
foreach(target IN LISTS MRNAV_STACK_TARGETS)
  if(NOT TARGET ${target})
    message(STATUS "tests/system: ${target} not built in this tree; stack system tests skipped")
    return()
  endif()
endforeach()
set(MRNAV_CHECKED ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/clean_shutdown.py
    --bin $<TARGET_FILE_DIR:mrnav-world> -- ${Python3_EXECUTABLE})
foreach(case IN ITEMS exit_codes clean_udp lossy_udp planner_killed multihost)
  add_test(NAME system.stack_${case}
    COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/stack_test.py ${case}
            --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/stack_${case})
  set_tests_properties(system.stack_${case} PROPERTIES
    TIMEOUT 400 SKIP_RETURN_CODE 77 RESOURCE_LOCK mrnav_stack LABELS "system")
endforeach()
# DSHT (Ch. 5): 4 robots, AsyncBVC, signals over UDP with 50 % drops; no collision, all at goal.
add_test(NAME system.stack_async_bvc_drop50
  COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/dsht_stack_test.py
          --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/stack_async_bvc_drop50)
set_tests_properties(system.stack_async_bvc_drop50 PROPERTIES
  TIMEOUT 400 RESOURCE_LOCK mrnav_stack LABELS "system")
# DREAM (Ch. 6): dream_8.yaml, 8 robots with DREAM planners and behaviour predictors among 25
# interactive dynamic obstacles, signals over the lossy radio; all at goal, no teammate collision.
if(TARGET mrnav-behavior-predictor)
  add_test(NAME system.stack_dream_8
    COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/dream_stack_test.py
            --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/stack_dream_8 --domain 150)
  set_tests_properties(system.stack_dream_8 PROPERTIES
    TIMEOUT 600 RESOURCE_LOCK mrnav_stack LABELS "system")
endif()
foreach(case IN ITEMS physics_1 physics_8)
  add_test(NAME system.stack_${case}
    COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/safe_controller_test.py --case ${case}
            --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/stack_${case})
  set_tests_properties(system.stack_${case} PROPERTIES
    TIMEOUT 600 RESOURCE_LOCK mrnav_stack LABELS "system")
endforeach()
add_test(NAME system.safe_controller_headon
  COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/safe_controller_test.py
          --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/safe_controller_headon)
set_tests_properties(system.safe_controller_headon PROPERTIES
  TIMEOUT 700 RESOURCE_LOCK mrnav_stack LABELS "system")

# DDS Security (docs/security.md): label `security`, and `system` so that tests/run.sh retries them.
if(TARGET mrnav-dds-probe)
  foreach(case IN ITEMS unauthenticated foreign_trajectory tampered_credentials malformed_files secure_run)
    add_test(NAME security.${case}
      COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py ${case}
              --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/security_${case})
    set_tests_properties(security.${case} PROPERTIES
      TIMEOUT 400 RESOURCE_LOCK mrnav_stack LABELS "security;system")
  endforeach()
endif()

# Process faults (docs/faults.md): label `faults`, and `system`. Domains 160-179 keep them apart
# from the other system tests' free-domain picks.
set(MRNAV_FAULT_DOMAIN 170)
foreach(case IN ITEMS planner_kill controller_kill partition frozen world_recorder_kill physics_world_kill)
  add_test(NAME faults.${case}
    COMMAND ${MRNAV_CHECKED} ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.py ${case} --domain ${MRNAV_FAULT_DOMAIN}
            --bin $<TARGET_FILE_DIR:mrnav-world> --work ${CMAKE_CURRENT_BINARY_DIR}/faults_${case})
  set_tests_properties(faults.${case} PROPERTIES
    TIMEOUT 400 SKIP_RETURN_CODE 77 RESOURCE_LOCK mrnav_stack LABELS "faults;system")
  math(EXPR MRNAV_FAULT_DOMAIN "${MRNAV_FAULT_DOMAIN} + 1")
endforeach()
add_test(NAME faults.spec_and_policy
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/faults_spec_test.py)
set_tests_properties(faults.spec_and_policy PROPERTIES TIMEOUT 60 LABELS "unit")
