mrnav_library(NAME sbc_planner
  SOURCES sbc_planner.cpp
  PUBLIC_DEPS mrnav::planning mrnav::control mrnav::map
  PRIVATE_DEPS mrnav::bvc mrnav::dream)
set_property(GLOBAL APPEND PROPERTY MRNAV_PLANNER_TARGETS mrnav::sbc_planner)
