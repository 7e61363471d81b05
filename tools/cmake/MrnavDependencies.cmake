# Finds every third-party dependency once, as imported targets. All come from Debian packages
# (deploy/install-deps.sh); nothing is downloaded.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(octomap REQUIRED)
find_package(fcl REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Ceres 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

if(NOT TARGET mrnav_ext::octomap)
  add_library(mrnav_ext::octomap INTERFACE IMPORTED)
  target_include_directories(mrnav_ext::octomap SYSTEM INTERFACE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(mrnav_ext::octomap INTERFACE ${OCTOMAP_LIBRARIES})
endif()

# ALGLIB ships neither a CMake config nor a pkg-config file on Debian.
find_path(ALGLIB_INCLUDE_DIR optimization.h PATH_SUFFIXES libalglib REQUIRED)
find_library(ALGLIB_LIBRARY NAMES alglib REQUIRED)
if(NOT TARGET mrnav_ext::alglib)
  add_library(mrnav_ext::alglib INTERFACE IMPORTED)
  target_include_directories(mrnav_ext::alglib SYSTEM INTERFACE ${ALGLIB_INCLUDE_DIR})
  target_link_libraries(mrnav_ext::alglib INTERFACE ${ALGLIB_LIBRARY})
endif()

# Debian's BulletConfig.cmake is broken; use the double-precision pkg-config module.
pkg_check_modules(BULLET IMPORTED_TARGET bullet-float64)

if(MRNAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MRNAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
