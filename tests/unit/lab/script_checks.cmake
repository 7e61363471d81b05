# Helpers for the -P test scripts of the tools/experiment Python scripts.

# Runs PYTHON SCRIPT ARGS...; fails the test unless it exits 0; the output goes to OUT_VAR.
function(run_script_ok out_var)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" ${ARGN}
    RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT status EQUAL 0)
    get_filename_component(name "${SCRIPT}" NAME)
    message(FATAL_ERROR "${name} exited with ${status}:\n${stderr}")
  endif()
  set(${out_var} "${stdout}" PARENT_SCOPE)
endfunction()

# Fails the test unless PYTHON SCRIPT on a directory that does not exist exits with status 2.
function(expect_missing_directory_rejected)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${OUT}/does_not_exist" RESULT_VARIABLE status
    OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL 2)
    get_filename_component(name "${SCRIPT}" NAME)
    message(FATAL_ERROR "${name} on a missing directory: expected status 2, got ${status}")
  endif()
endfunction()
