# tools/experiment/rlss_tables.py on a directory holding two real lab outputs as exp1 and
# exp1_ebvc: our rows appear beside the dissertation's, missing experiments say "not run".
# Arguments: PYTHON, SCRIPT, RLSS, EBVC (output directories of the smoke runs), OUT.
include("${CMAKE_CURRENT_LIST_DIR}/script_checks.cmake")
foreach(dir IN ITEMS "${RLSS}" "${EBVC}")
  if(NOT EXISTS "${dir}/summary.json")
    message(FATAL_ERROR "${dir}/summary.json missing: run lab.cli_run_smoke* first")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/exp1" "${OUT}/exp1_ebvc")
file(COPY_FILE "${RLSS}/summary.json" "${OUT}/exp1/summary.json")
file(COPY_FILE "${EBVC}/summary.json" "${OUT}/exp1_ebvc/summary.json")
run_script_ok(stdout "${OUT}")
foreach(pattern IN ITEMS "RLSS \\(dissertation\\) \\| 0 \\| 0 \\| NA \\| 22.37"
                         "\\*\\*RLSS \\(MRNAV\\)\\*\\* \\| [0-9]+ \\| [0-9]+"
                         "\\*\\*eBVC \\(MRNAV\\)\\*\\*"
                         "\\| 2 \\| empty \\| empty \\| acceleration \\| RLSS \\(MRNAV\\) \\| not run"
                         "RLSS w/o prepend \\| 1556")
  if(NOT stdout MATCHES "${pattern}")
    message(FATAL_ERROR "rlss_tables.py output lacks /${pattern}/:\n${stdout}")
  endif()
endforeach()
expect_missing_directory_rejected()
