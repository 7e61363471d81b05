# The scenario files of Tables 6.1-6.15 (deploy/scenarios/dream/table6_<T>_exp<N>.yaml, N <= 92)
# are what tools/experiment/dream_study_scenarios.py generates (SCRIPT --check DIR), and every
# one of them loads (EXE validate). Arguments: EXE, PYTHON (empty: skip the regeneration check),
# SCRIPT, DIR.
if(PYTHON)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" --check "${DIR}"
    RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "the study scenarios differ from the generator's:\n${stderr}")
  endif()
endif()
file(GLOB files "${DIR}/table6_*_exp*.yaml")
set(count 0)
foreach(file IN LISTS files)
  string(REGEX MATCH "table6_([0-9]+)_exp([0-9]+)\\.yaml$" match "${file}")
  if(CMAKE_MATCH_1 GREATER 15)
    continue()
  endif()
  execute_process(COMMAND "${EXE}" validate "${file}"
    RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${file} does not load:\n${stderr}")
  endif()
  if(NOT stdout MATCHES "name: dream")
    message(FATAL_ERROR "${file} does not select the dream planner:\n${stdout}")
  endif()
  math(EXPR count "${count} + 1")
endforeach()
# 92 experiments, exp. 19 missing (docs/results/dream_studies.md).
if(NOT count EQUAL 92)
  message(FATAL_ERROR "expected 92 study scenario files, found ${count}")
endif()
message(STATUS "${count} study scenario files load")
