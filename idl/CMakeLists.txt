# Message definitions -> generated Fast DDS types (build tree only, never committed).
# Library mrnav::idl; headers are included as "msgs/<file>.h" and "msgs/<file>PubSubTypes.h".
include(MrnavDds)

set(MRNAV_IDL_FILES
  common_types.idl
  clock.idl
  odometry.idl
  motor_speeds.idl
  shapes_states.idl
  static_obstacles.idl
  behavior_predictions.idl
  hyperplanes.idl
  planning_signal.idl
  trajectory.idl
  events.idl
  link_probe.idl)

set(generated_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
mrnav_generate_idl(OUT_SOURCES generated_sources OUT_DIR ${generated_root}/msgs
  IDL_FILES ${MRNAV_IDL_FILES})

add_library(mrnav_idl STATIC ${generated_sources})
add_library(mrnav::idl ALIAS mrnav_idl)
target_compile_features(mrnav_idl PUBLIC cxx_std_17)
# Generated code is not ours: no project warnings, no -Werror, and SYSTEM includes so that
# including it from project code does not trigger warnings either.
target_compile_options(mrnav_idl PRIVATE -w)
target_include_directories(mrnav_idl SYSTEM PUBLIC ${generated_root})
target_link_libraries(mrnav_idl PUBLIC fastrtps fastcdr)
set_target_properties(mrnav_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
