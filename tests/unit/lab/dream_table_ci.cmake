# Short CI version of one Table 6.x scenario (6.1-6.17): one run of SCENARIO with PLANNER for
# DURATION simulated seconds (EXTRA: more --set assignments separated by ';'), then checks that
# summary.json carries the nine Sec. 6.4.1.3 metrics (key table6 and the top-level rates), the
# scenario's dynamic obstacles and ROBOTS robots, and that tools/experiment/dream_tables.py
# prints the run as a lab row beside the dissertation's.
# Arguments: EXE, SCENARIO, OUT, PLANNER, EXPERIMENT, DURATION, ROBOTS, OBSTACLES, PYTHON,
# SCRIPT, EXTRA, NO_REPORT_ROW (ON: the printed report has no Table 6 row - runs without
# dynamic obstacles and with perfect sensing - and only summary.json is checked).
file(REMOVE_RECURSE "${OUT}")
set(sets --set duration=${DURATION})
foreach(assignment IN LISTS EXTRA)
  list(APPEND sets --set "${assignment}")
endforeach()
set(dir "${OUT}/exp${EXPERIMENT}_${PLANNER}")
execute_process(
  COMMAND "${EXE}" run "${SCENARIO}" --runs 1 --jobs 1 --seed 7 --planner ${PLANNER} ${sets}
          --no-trajectories --quiet --out "${dir}"
  RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "mrnav-experiment exited with ${status}\nstdout:\n${stdout}\nstderr:\n${stderr}")
endif()
if(NOT NO_REPORT_ROW AND NOT stdout MATCHES "Table 6 row: ")
  message(FATAL_ERROR "the printed report lacks the Table 6 row:\n${stdout}")
endif()
file(READ "${dir}/summary.json" summary)
foreach(key IN ITEMS succ_rate coll_rate deadl_rate s_coll_rate d_coll_rate t_coll_rate
                     avg_nav_dur_s pl_fail_rate avg_pl_dur_ms)
  string(JSON value ERROR_VARIABLE missing GET "${summary}" table6 ${key})
  if(missing)
    message(FATAL_ERROR "summary.json table6 lacks '${key}': ${missing}")
  endif()
endforeach()
foreach(key IN ITEMS success_rate avg_planning_ms dynamic_collision_rate)
  string(JSON value ERROR_VARIABLE missing GET "${summary}" ${key})
  if(missing)
    message(FATAL_ERROR "summary.json lacks '${key}': ${missing}")
  endif()
endforeach()
string(JSON robots GET "${summary}" robots)
string(JSON obstacles GET "${summary}" dynamic_obstacles)
string(JSON iterations GET "${summary}" planning_iterations)
if(NOT robots EQUAL ROBOTS OR NOT obstacles EQUAL OBSTACLES OR iterations EQUAL 0)
  message(FATAL_ERROR "expected ${ROBOTS} robots, ${OBSTACLES} dynamic obstacles and some planning; got ${robots}, ${obstacles}, ${iterations} iterations")
endif()
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${OUT}"
    RESULT_VARIABLE status OUTPUT_VARIABLE tables ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "dream_tables.py exited with ${status}: ${stderr}")
  endif()
  if(NOT tables MATCHES "\\| ${EXPERIMENT} \\|[^\n]*\\| lab \\| 1 \\|")
    message(FATAL_ERROR "dream_tables.py shows no lab row for exp. ${EXPERIMENT}:\n${tables}")
  endif()
endif()
message(STATUS "exp. ${EXPERIMENT} ${PLANNER}: ${robots} robots, ${obstacles} dynamic obstacles, ${iterations} plans")
