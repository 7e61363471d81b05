# Shared CMake helpers: one library target per common/ component, tests and benchmarks.

set(MRNAV_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow -Wswitch-enum -Wnon-virtual-dtor
    -Woverloaded-virtual)

function(mrnav_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE ${MRNAV_WARNING_FLAGS})
  if(MRNAV_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(MRNAV_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# mrnav_library(NAME <name> SOURCES <src...> [PUBLIC_DEPS <dep...>] [PRIVATE_DEPS <dep...>])
# Creates target mrnav_<name> with alias mrnav::<name>; headers are included as
# "<component>/<file>.hpp" relative to common/ (or sim/ for sim components).
function(mrnav_library)
  cmake_parse_arguments(ARG "" "NAME;INCLUDE_ROOT" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_INCLUDE_ROOT)
    set(ARG_INCLUDE_ROOT ${PROJECT_SOURCE_DIR}/common)
  endif()
  add_library(mrnav_${ARG_NAME} STATIC ${ARG_SOURCES})
  add_library(mrnav::${ARG_NAME} ALIAS mrnav_${ARG_NAME})
  target_include_directories(mrnav_${ARG_NAME} PUBLIC ${ARG_INCLUDE_ROOT})
  target_link_libraries(mrnav_${ARG_NAME} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(mrnav_${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  mrnav_target_defaults(mrnav_${ARG_NAME})
endfunction()

# mrnav_executable(NAME <exe-name> SOURCES <src...> [DEPS <dep...>]) -> build/bin/<exe-name>
function(mrnav_executable)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS})
  mrnav_target_defaults(${ARG_NAME})
endfunction()

# mrnav_unit_test(NAME <name> SOURCES <src...> [DEPS <dep...>])
# One GoogleTest executable per library; every TEST becomes its own ctest entry.
function(mrnav_unit_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  if(NOT MRNAV_BUILD_TESTS)
    return()
  endif()
  add_executable(mrnav-test-${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(mrnav-test-${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  set_target_properties(mrnav-test-${ARG_NAME} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(mrnav-test-${ARG_NAME} PRIVATE
    MRNAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  mrnav_target_defaults(mrnav-test-${ARG_NAME})
  gtest_discover_tests(mrnav-test-${ARG_NAME} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60)
endfunction()
