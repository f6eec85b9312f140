if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_simserver_test
  SOURCES
    agent_server_test.cc
    charging_rule_test.cc
    hearing_test.cc
    physics_validation_test.cc
    sim_robot_test.cc
    vision_test.cc
    referee_test.cc
    soccer_server_test.cc
  DEPS nomo::simserver)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-sim SOURCES sim_bench.cc DEPS nomo::simserver)
endif()
