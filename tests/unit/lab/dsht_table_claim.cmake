# Runs one Table 5.1 / 5.2 scenario for one run and checks the table's claim for the planner.
# Arguments: EXE, SCENARIO, OUT, PLANNER, SEED, DURATION and CLAIM:
#   safe        (AsyncBVC rows): no robot collides, none deadlocks, every robot reaches its goal
#   mismatched  (BVC at 0.5 Hz): collisions + synchronization-induced deadlocks > 0
file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND "${EXE}" run "${SCENARIO}" --runs 1 --jobs 1 --seed ${SEED} --planner ${PLANNER}
          --set duration=${DURATION} --no-trajectories --quiet --out "${OUT}"
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mrnav-experiment exited with ${status}\nstdout:\n${stdout}\nstderr:\n${stderr}")
endif()
file(READ "${OUT}/summary.json" summary)
foreach(key IN ITEMS colliding_robots deadlocked_robots sync_deadlocked_robots reached_robots)
  string(JSON ${key} ERROR_VARIABLE missing GET "${summary}" ${key})
  if(missing)
    message(FATAL_ERROR "summary.json lacks '${key}': ${missing}")
  endif()
endforeach()
set(result "colliding ${colliding_robots}, deadlocked ${deadlocked_robots} (synchronization-induced ${sync_deadlocked_robots}), reached ${reached_robots}")
if(CLAIM STREQUAL "safe")
  if(NOT colliding_robots EQUAL 0 OR NOT deadlocked_robots EQUAL 0 OR NOT reached_robots EQUAL 4)
    message(FATAL_ERROR "${PLANNER} on ${SCENARIO}: ${result}; the table claims 0, 0, 4\n${stdout}")
  endif()
elseif(CLAIM STREQUAL "mismatched")
  math(EXPR bad "${colliding_robots} + ${sync_deadlocked_robots}")
  if(bad EQUAL 0)
    message(FATAL_ERROR "${PLANNER} on ${SCENARIO}: ${result}; the table claims collisions or synchronization-induced deadlocks\n${stdout}")
  endif()
else()
  message(FATAL_ERROR "unknown CLAIM '${CLAIM}'")
endif()
message(STATUS "${PLANNER}: ${result}")
