# mrnav-linkcheck: link profile measurement (docs/links.md).
mrnav_executable(NAME mrnav-linkcheck
  SOURCES main.cpp
  DEPS mrnav::dds CLI11::CLI11 nlohmann_json::nlohmann_json)

if(MRNAV_BUILD_TESTS)
  # Fast impaired profile (kappa = 0.25, delta = 0.02 s): every statistic within 5 sigma of the
  # configured model; 5 ms one-sided allowance for transport/DDS/scheduling latency.
  add_test(NAME linkcheck.lossy_fast_matches_model
    COMMAND mrnav-linkcheck --profile ${PROJECT_SOURCE_DIR}/deploy/qos/link_lossy_fast.xml
            --messages 2000 --domain 41 --json --check-sigma 5 --latency-allowance-s 0.005)
  set_tests_properties(linkcheck.lossy_fast_matches_model PROPERTIES TIMEOUT 120)
endif()
