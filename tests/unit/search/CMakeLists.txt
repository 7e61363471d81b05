mrnav_unit_test(NAME search
  SOURCES grid_path_test.cpp
  DEPS mrnav::search mrnav::map)
