# tools/experiment/failures_after_arrival.py on a hand-made lab output: robot 0 arrives at
# t = 20 s and fails once before and twice after, robot 1 never arrives and fails once.
# A missing directory exits with status 2. Arguments: PYTHON, SCRIPT, OUT.
include("${CMAKE_CURRENT_LIST_DIR}/script_checks.cmake")
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(WRITE "${OUT}/robots.csv"
  "run,robot,reached_goal,navigation_duration_s\n0,0,1,20.0000\n0,1,0,NA\n")
file(WRITE "${OUT}/failures.csv"
  "run,robot,t,status,message\n0,0,5.0,fallback,\"a, b\"\n0,0,20.0,fallback,x\n"
  "0,0,31.5,optimization_failed,x\n0,1,40.0,fallback,x\n")
run_script_ok(stdout "${OUT}")
if(NOT stdout MATCHES "4 failed calls, 2 before the robot's arrival, 2 after it")
  message(FATAL_ERROR "unexpected output:\n${stdout}")
endif()
expect_missing_directory_rejected()
