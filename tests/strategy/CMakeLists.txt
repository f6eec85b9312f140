if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_strategy_test
  SOURCES
    decision_test.cc
    decision_on_field2d_test.cc
    formation_test.cc
    path_planner_test.cc
    team_play_test.cc
    player_test.cc
    role_assignment_test.cc
    team_message_test.cc
  DEPS nomo::strategy nomo::field2d)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-strategy SOURCES strategy_bench.cc DEPS nomo::strategy nomo::field2d)
endif()
