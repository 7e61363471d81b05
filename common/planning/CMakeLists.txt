mrnav_library(NAME planning
  SOURCES planner.cpp
  PUBLIC_DEPS mrnav::core mrnav::geometry mrnav::splines)
foreach(planner IN ITEMS rlss bvc dsht)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${planner}/CMakeLists.txt)
    add_subdirectory(${planner})
  endif()
endforeach()
