mrnav_unit_test(NAME dds
  SOURCES
    link_model_test.cpp
    rtps_classify_test.cpp
    conversions_test.cpp
    link_measurement_test.cpp
    clock_test.cpp
    profiles_test.cpp
    security_test.cpp
  DEPS mrnav::dds)
if(MRNAV_BUILD_TESTS)
  target_compile_definitions(mrnav-test-dds PRIVATE
    MRNAV_QOS_DIR="${PROJECT_SOURCE_DIR}/deploy/qos")
endif()
