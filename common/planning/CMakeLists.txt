mrnav_library(NAME planning
  SOURCES planner.cpp timed_trajectory.cpp plan_history.cpp stall_detector.cpp teammate_inflation.cpp
    teammate_plane_pruning.cpp
  PUBLIC_DEPS mrnav::core mrnav::geometry mrnav::splines)

# Every subfolder with a CMakeLists.txt is a planner (or a library planners share); each planner
# folder appends its target to MRNAV_PLANNER_TARGETS, which the registry links.
set_property(GLOBAL PROPERTY MRNAV_PLANNER_TARGETS "")
file(GLOB planner_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT planner_dirs)
foreach(planner IN LISTS planner_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${planner} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${planner}/CMakeLists.txt)
    add_subdirectory(${planner})
  endif()
endforeach()
get_property(planner_targets GLOBAL PROPERTY MRNAV_PLANNER_TARGETS)

# The planner registry (registry.hpp): name, config type and factory of every planner.
mrnav_library(NAME planners
  SOURCES registry.cpp sensed_obstacles.cpp
  PUBLIC_DEPS mrnav::planning mrnav::dsht mrnav::core yaml-cpp
  PRIVATE_DEPS ${planner_targets})
