# Hostile input: every IDL type's CDR deserialisation and inbound conversion under random and
# mutated samples (docs/security.md, "Hostile and malformed input"). Its own executable so that
# tests/run.sh can build and run only this target under MRNAV_SANITIZE.
mrnav_unit_test(NAME fuzz
  SOURCES dds_fuzz_test.cpp
  DEPS mrnav::dds)
if(MRNAV_BUILD_TESTS)
  target_compile_definitions(mrnav-test-fuzz PRIVATE
    MRNAV_QOS_DIR="${PROJECT_SOURCE_DIR}/deploy/qos")
endif()
