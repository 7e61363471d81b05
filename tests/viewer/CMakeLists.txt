# The replay page and the MCAP files, read back by the official tools (label "viewer",
# docs/viewer.md): a lab run that collides writes its scene, @mcap/core under node reads the MCAP
# back, and headless Chromium drives the page (tools/viewer) to a collision event.
find_program(MRNAV_NODE node)
if(NOT MRNAV_NODE OR NOT TARGET mrnav-experiment)
  message(STATUS "tests/viewer: node or mrnav-experiment missing; viewer tests not added")
  return()
endif()
find_program(MRNAV_CHROMIUM NAMES chromium chromium-browser)
set(viewer_run ${CMAKE_CURRENT_BINARY_DIR}/collision_run)
add_test(NAME viewer.collision_run
  COMMAND $<TARGET_FILE:mrnav-experiment> run ${PROJECT_SOURCE_DIR}/tests/data/scenarios/viewer_collision.yaml
    --runs 1 --mcap --quiet --out ${viewer_run})
set_tests_properties(viewer.collision_run PROPERTIES FIXTURES_SETUP viewer_run LABELS viewer TIMEOUT 120)
add_test(NAME viewer.lab_mcap_read_back
  COMMAND ${MRNAV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/mcap_check.mjs ${viewer_run}/scene_0.mcap
    --scene-json ${viewer_run}/scene_0.json)
set_tests_properties(viewer.lab_mcap_read_back PROPERTIES FIXTURES_REQUIRED viewer_run LABELS viewer TIMEOUT 60)
if(TARGET mrnav-test-recording)
  # Files written by the recording unit tests (every record kind and chunking), read back.
  add_test(NAME viewer.writer_mcap_read_back
    COMMAND ${CMAKE_COMMAND} -DNODE=${MRNAV_NODE} -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/mcap_check.mjs
      -DTEST_EXE=$<TARGET_FILE:mrnav-test-recording> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/writer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/writer_read_back.cmake)
  set_tests_properties(viewer.writer_mcap_read_back PROPERTIES LABELS viewer TIMEOUT 120)
endif()
add_test(NAME viewer.page_headless_chromium
  COMMAND ${MRNAV_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.mjs --run-dir ${viewer_run}
    --out ${CMAKE_CURRENT_BINARY_DIR}/page --chromium ${MRNAV_CHROMIUM})
set_tests_properties(viewer.page_headless_chromium PROPERTIES FIXTURES_REQUIRED viewer_run
  LABELS viewer TIMEOUT 180)
