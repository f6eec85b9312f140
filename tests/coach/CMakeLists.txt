if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_coach_test SOURCES coach_test.cc DEPS nomo::coach nomo::bus)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-coach SOURCES coach_bench.cc DEPS nomo::coach nomo::bus)
endif()
