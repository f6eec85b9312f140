# Acceptance tests across folders (locomotion in the embedded simulator, ...): layer 4.
if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_integration_test
  SOURCES
    agent_pipeline_test.cc
    localizer_test.cc
    motion_acceptance_test.cc
    coach_fallback_test.cc
    path_scenario_test.cc
    sprint_test.cc
    team_start_test.cc
    walk_acceptance_test.cc
    world_model_sim_test.cc
  DEPS nomo::agent nomo::locomotion nomo::simserver nomo::simserver_client)
# The team start test runs tools/start.sh with the real agent binary.
target_compile_definitions(nomo_integration_test PRIVATE NOMO_AGENT_BIN="$<TARGET_FILE:nomo-agent>"
                                                         NOMO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(nomo_integration_test nomo-agent)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-worldmodel SOURCES worldmodel_bench.cc DEPS nomo::agent nomo::simserver)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-agent SOURCES agent_bench.cc DEPS nomo::agent nomo::simserver nomo::simserver_client)
endif()
