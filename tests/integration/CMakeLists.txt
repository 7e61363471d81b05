# In-process integration tests over real Fast DDS (shared memory and UDP on the loopback host):
# one gtest executable, every TEST its own ctest entry (prefix "integration.").
mrnav_unit_test(NAME integration
  SOURCES
    roundtrip_test.cpp
    malformed_samples_test.cpp
    impaired_link_test.cpp
    prediction_conversion_test.cpp
  DEPS mrnav::dds mrnav::dds_prediction)
if(MRNAV_BUILD_TESTS)
  target_compile_definitions(mrnav-test-integration PRIVATE
    MRNAV_QOS_DIR="${PROJECT_SOURCE_DIR}/deploy/qos")
endif()
