if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_field2d_test
  SOURCES
    match_test.cc
    model_test.cc
    rollout_test.cc
    world_state_test.cc
    world_test.cc
  DEPS nomo::field2d)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-field2d SOURCES field2d_bench.cc DEPS nomo::field2d)
endif()
