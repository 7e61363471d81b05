# Runs `mrnav-experiment run` on the smoke scenario (2 runs on 2 threads) and checks the exit
# status, the summary.json keys and the CSV files. Arguments: EXE, SCENARIO, OUT, PLANNER.
file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND "${EXE}" run "${SCENARIO}" --runs 2 --jobs 2 --planner ${PLANNER} --out "${OUT}"
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mrnav-experiment exited with ${status}\nstdout:\n${stdout}\nstderr:\n${stderr}")
endif()
if(NOT stdout MATCHES "# Deadlocks")
  message(FATAL_ERROR "no Table 4.3 header on stdout:\n${stdout}")
endif()
if(NOT stderr MATCHES "runs 2/2 done")
  message(FATAL_ERROR "no progress line on stderr:\n${stderr}")
endif()
file(READ "${OUT}/summary.json" summary)
foreach(key IN ITEMS runs robots success_rate collision_rate deadlock_rate static_collision_rate
                     dynamic_collision_rate teammate_collision_rate colliding_robots deadlocked_robots
                     avg_collision_duration_s avg_navigation_duration_s makespan_s planning_fail_rate
                     planning_iterations avg_planning_ms p50_planning_ms p99_planning_ms max_planning_ms
                     wall_time_s stages table4_3 per_run per_robot)
  string(JSON value ERROR_VARIABLE missing GET "${summary}" ${key})
  if(missing)
    message(FATAL_ERROR "summary.json lacks '${key}': ${missing}")
  endif()
endforeach()
string(JSON runs GET "${summary}" runs)
string(JSON robots GET "${summary}" robots)
string(JSON planner GET "${summary}" planner)
if(NOT runs EQUAL 2 OR NOT robots EQUAL 4 OR NOT planner STREQUAL "${PLANNER}")
  message(FATAL_ERROR "summary.json: runs ${runs}, robots ${robots}, planner ${planner}")
endif()
foreach(file IN ITEMS robots.csv runs.csv failures.csv trajectories.csv desired.csv obstacles.csv
                     scenario.yaml)
  if(NOT EXISTS "${OUT}/${file}")
    message(FATAL_ERROR "missing ${OUT}/${file}")
  endif()
endforeach()
file(STRINGS "${OUT}/trajectories.csv" rows LIMIT_COUNT 2)
list(GET rows 0 header)
if(NOT header STREQUAL "run,robot,t,x,y,z")
  message(FATAL_ERROR "trajectories.csv header: ${header}")
endif()
