if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_agent_test
  SOURCES
    localizer_test.cc
    world_model_sim_test.cc
  DEPS nomo::agent nomo::simserver)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-worldmodel SOURCES worldmodel_bench.cc DEPS nomo::agent nomo::simserver)
endif()
