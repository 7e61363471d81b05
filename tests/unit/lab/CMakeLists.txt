mrnav_unit_test(NAME lab
  SOURCES simulation_test.cpp experiment_test.cpp obstacle_world_test.cpp rigid_body_lab_test.cpp
  DEPS mrnav::lab mrnav::scenario nlohmann_json::nlohmann_json)

# The command line, end to end: a finished experiment exits 0 and writes summary.json; invalid
# input exits 2 with a one-line message.
if(MRNAV_BUILD_TESTS AND TARGET mrnav-experiment)
  add_test(NAME lab.cli_run_smoke
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/tests/data/scenarios/lab_smoke.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run_smoke
      -DPLANNER=rlss
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_smoke.cmake)
  add_test(NAME lab.cli_run_smoke_ebvc
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/tests/data/scenarios/lab_smoke.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_run_smoke_ebvc
      -DPLANNER=ebvc
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_run_smoke.cmake)
  add_test(NAME lab.cli_invalid_input_exits_2
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DDATA=${PROJECT_SOURCE_DIR}/tests/data/scenarios
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_invalid_input
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_invalid_input.cmake)
  set_tests_properties(lab.cli_run_smoke lab.cli_run_smoke_ebvc PROPERTIES TIMEOUT 600)
  # What Tables 5.1 / 5.2 claim, on one seed each (docs/results/dsht.md).
  add_test(NAME lab.dsht_table5_1_05hz_bvc_mismatch
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/dsht/table5_1_05hz.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dsht_table5_1_05hz_bvc
      -DPLANNER=bvc -DSEED=1 -DDURATION=60 -DCLAIM=mismatched
      -P ${CMAKE_CURRENT_SOURCE_DIR}/dsht_table_claim.cmake)
  add_test(NAME lab.dsht_table5_2_exp8_async_bvc_safe
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/dsht/table5_2_exp8.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dsht_table5_2_exp8_async_bvc
      -DPLANNER=async_bvc -DSEED=0 -DDURATION=150 -DCLAIM=safe
      -P ${CMAKE_CURRENT_SOURCE_DIR}/dsht_table_claim.cmake)
  set_tests_properties(lab.dsht_table5_1_05hz_bvc_mismatch lab.dsht_table5_2_exp8_async_bvc_safe
    PROPERTIES TIMEOUT 900)
  # docs/dsht.md "Repeated signals": kinematic_8 (8 robots, async RLSS) with 25 % drops; seeds
  # whose lost signals deadlock the swap without repeats reach every goal with them, and seed 37
  # without repeats (20 s) is the control. Each case: name, seed, repeat_signals, duration, claim.
  set(lossy "simulation.asynchrony.enabled=true|simulation.asynchrony.planning_duration=0.09|simulation.communication.drop_probability=0.25|simulation.communication.mean_delay=0.02")
  foreach(case IN ITEMS repeated_signals_seed23:23:true:40:safe repeated_signals_seed29:29:true:40:safe
                        repeated_signals_seed37:37:true:40:safe without_repeats_seed37_stuck:37:false:20:stuck)
    string(REPLACE ":" ";" fields "${case}")
    list(GET fields 0 name)
    list(GET fields 1 seed)
    list(GET fields 2 repeat)
    list(GET fields 3 duration)
    list(GET fields 4 claim)
    add_test(NAME lab.dsht_${name}
      COMMAND ${CMAKE_COMMAND}
        -DEXE=$<TARGET_FILE:mrnav-experiment>
        -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/stack/kinematic_8.yaml
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dsht_${name} -DSEED=${seed} -DDURATION=${duration}
        -DROBOTS=8 "-DSETS=${lossy}|simulation.dsht.repeat_signals=${repeat}" -DCLAIM=${claim}
        -P ${CMAKE_CURRENT_SOURCE_DIR}/dsht_table_claim.cmake)
    set_tests_properties(lab.dsht_${name} PROPERTIES TIMEOUT 600)
  endforeach()
  # Short CI versions of Tables 6.16 / 6.17 (docs/results/dream.md): exp. 94 for 60 s, exp. 99
  # with 4 of its 16 robots for 20 s, RLSS rows.
  find_package(Python3 COMPONENTS Interpreter)
  set(dream_python "")
  if(Python3_Interpreter_FOUND)
    set(dream_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME lab.dream_table6_16_exp94_ci
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/dream/table6_16_exp94.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dream_exp94_ci
      -DPLANNER=rlss -DEXPERIMENT=94 -DDURATION=60 -DROBOTS=1 -DOBSTACLES=15
      -DPYTHON=${dream_python}
      -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/dream_tables.py
      -P ${CMAKE_CURRENT_SOURCE_DIR}/dream_table_ci.cmake)
  add_test(NAME lab.dream_table6_17_exp99_ci
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment>
      -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/dream/table6_17_exp99.yaml
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dream_exp99_ci
      -DPLANNER=rlss -DEXPERIMENT=99 -DDURATION=20 -DROBOTS=4 -DOBSTACLES=25
      "-DEXTRA=robots.circle.count=4"
      -DPYTHON=${dream_python}
      -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/dream_tables.py
      -P ${CMAKE_CURRENT_SOURCE_DIR}/dream_table_ci.cmake)
  set_tests_properties(lab.dream_table6_16_exp94_ci lab.dream_table6_17_exp99_ci PROPERTIES TIMEOUT 600)
  # Short CI versions of DREAM's parameter studies, one experiment per table (Tables 6.1-6.15,
  # docs/results/dream_studies.md): TABLE:EXPERIMENT:DURATION:ROBOTS:OBSTACLES; the 16-robot
  # Tables 6.14 / 6.15 with 3 robots.
  foreach(ci IN ITEMS 1:3:20:1:25 2:12:20:1:25 3:13:20:1:25 4:24:20:1:50 5:30:20:1:50
                      6:35:20:1:100 7:42:20:1:0 8:44:10:1:100 9:50:10:1:100 10:60:20:1:25
                      11:66:20:1:50 12:72:20:1:50 13:78:20:1:0 14:84:10:3:50 15:88:10:3:50)
    string(REPLACE ":" ";" ci "${ci}")
    list(GET ci 0 table)
    list(GET ci 1 exp)
    list(GET ci 2 duration)
    list(GET ci 3 robots)
    list(GET ci 4 obstacles)
    set(no_row OFF)
    if(obstacles EQUAL 0 AND NOT table EQUAL 13)
      set(no_row ON)  # the report prints its Table 6 row only with dynamic obstacles or noise
    endif()
    add_test(NAME lab.dream_table6_${table}_exp${exp}_ci
      COMMAND ${CMAKE_COMMAND}
        -DEXE=$<TARGET_FILE:mrnav-experiment>
        -DSCENARIO=${PROJECT_SOURCE_DIR}/deploy/scenarios/dream/table6_${table}_exp${exp}.yaml
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dream_exp${exp}_ci
        -DPLANNER=dream -DEXPERIMENT=${exp} -DDURATION=${duration} -DROBOTS=${robots}
        -DOBSTACLES=${obstacles} "-DEXTRA=robots.circle.count=${robots}" -DNO_REPORT_ROW=${no_row}
        -DPYTHON=${dream_python}
        -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/dream_tables.py
        -P ${CMAKE_CURRENT_SOURCE_DIR}/dream_table_ci.cmake)
    set_tests_properties(lab.dream_table6_${table}_exp${exp}_ci PROPERTIES TIMEOUT 300)
  endforeach()
  add_test(NAME lab.dream_study_scenarios_generated
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:mrnav-experiment> -DPYTHON=${dream_python}
      -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/dream_study_scenarios.py
      -DDIR=${PROJECT_SOURCE_DIR}/deploy/scenarios/dream
      -P ${CMAKE_CURRENT_SOURCE_DIR}/dream_study_scenarios.cmake)
  # The reproduction table script reads what the two smoke runs wrote (as exp1 and exp1_ebvc).
  if(Python3_Interpreter_FOUND)
    add_test(NAME lab.rlss_tables_script
      COMMAND ${CMAKE_COMMAND}
        -DPYTHON=${Python3_EXECUTABLE}
        -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/rlss_tables.py
        -DRLSS=${CMAKE_CURRENT_BINARY_DIR}/cli_run_smoke
        -DEBVC=${CMAKE_CURRENT_BINARY_DIR}/cli_run_smoke_ebvc
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/rlss_tables
        -P ${CMAKE_CURRENT_SOURCE_DIR}/rlss_tables.cmake)
    set_tests_properties(lab.rlss_tables_script PROPERTIES
      DEPENDS "lab.cli_run_smoke;lab.cli_run_smoke_ebvc")
    add_test(NAME lab.failures_after_arrival_script
      COMMAND ${CMAKE_COMMAND}
        -DPYTHON=${Python3_EXECUTABLE}
        -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/experiment/failures_after_arrival.py
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/failures_after_arrival
        -P ${CMAKE_CURRENT_SOURCE_DIR}/failures_after_arrival.cmake)
  endif()
endif()
