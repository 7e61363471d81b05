mrnav_unit_test(NAME map
  SOURCES obstacle_map_test.cpp map_io_test.cpp sensing_test.cpp convex_distance_test.cpp
          generators_test.cpp
  DEPS mrnav::map mrnav_ext::octomap)
# Same OctoMap configuration as mrnav_map, so shared template instantiations agree.
target_compile_definitions(mrnav-test-map PRIVATE OCTOMAP_NODEBUGOUT)
