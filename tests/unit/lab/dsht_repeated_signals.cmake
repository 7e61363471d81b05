# Lab run of the stack's kinematic_8 scenario (8 robots, async RLSS) with the lossy_fast radio
# of the stack (25 % drops, 20 ms mean delay) and asynchronous planning, one seed, with or
# without repeated success signals (docs/dsht.md "Repeated signals").
# Arguments: EXE, SCENARIO, OUT, SEED, REPEAT (true|false), DURATION and EXPECT:
#   all_at_goal  every robot reaches its goal, none collides
#   stuck        no collision, and at least one robot has not reached its goal at the end
file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND "${EXE}" run "${SCENARIO}" --runs 1 --jobs 1 --seed ${SEED} --no-trajectories --quiet
          --set duration=${DURATION} --set simulation.asynchrony.enabled=true
          --set simulation.asynchrony.planning_duration=0.09
          --set simulation.communication.drop_probability=0.25
          --set simulation.communication.mean_delay=0.02
          --set simulation.dsht.repeat_signals=${REPEAT} --out "${OUT}"
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mrnav-experiment exited with ${status}\nstdout:\n${stdout}\nstderr:\n${stderr}")
endif()
file(READ "${OUT}/summary.json" summary)
foreach(key IN ITEMS colliding_robots reached_robots)
  string(JSON ${key} ERROR_VARIABLE missing GET "${summary}" ${key})
  if(missing)
    message(FATAL_ERROR "summary.json lacks '${key}': ${missing}")
  endif()
endforeach()
set(result "seed ${SEED}, repeat_signals ${REPEAT}: colliding ${colliding_robots}, reached ${reached_robots} of 8")
if(NOT colliding_robots EQUAL 0)
  message(FATAL_ERROR "${result}: a DSHT planner let robots collide\n${stdout}")
endif()
if(EXPECT STREQUAL "all_at_goal")
  if(NOT reached_robots EQUAL 8)
    message(FATAL_ERROR "${result}; expected all 8 at their goals\n${stdout}")
  endif()
elseif(EXPECT STREQUAL "stuck")
  if(reached_robots EQUAL 8)
    message(FATAL_ERROR "${result}; expected lost signals to keep robots from their goals\n${stdout}")
  endif()
else()
  message(FATAL_ERROR "unknown EXPECT '${EXPECT}'")
endif()
message(STATUS "${result}")
