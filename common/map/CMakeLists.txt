mrnav_library(NAME map
  SOURCES obstacle_map.cpp octree_format.cpp convex_distance.cpp generators.cpp
  PUBLIC_DEPS mrnav::geometry mrnav::core
  PRIVATE_DEPS mrnav::collision mrnav_ext::octomap)
# OctoMap prints debug chatter to stderr from its inline templates unless told not to.
target_compile_definitions(mrnav_map PRIVATE OCTOMAP_NODEBUGOUT)
