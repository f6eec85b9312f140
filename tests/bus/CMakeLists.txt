if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_bus_test
  SOURCES
    bus_test.cc
    convert_test.cc
    mcap_test.cc
    recording_test.cc
  DEPS nomo::bus)
# A sample recording, read back by the reference MCAP reader from npm (@mcap/core, installed by
# tools/install-deps.sh into tests/bus/mcap_reference/node_modules).
add_executable(nomo_mcap_sample mcap_sample.cc)
target_link_libraries(nomo_mcap_sample PRIVATE nomo::bus)
nomo_target_options(nomo_mcap_sample)
add_test(NAME bus.mcap_reference_reader
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_reference/check.sh $<TARGET_FILE:nomo_mcap_sample>
                 ${CMAKE_CURRENT_BINARY_DIR}/mcap_reference)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-bus SOURCES bus_bench.cc DEPS nomo::bus)
endif()
