if(NOMO_BUILD_TESTS)
find_package(nlohmann_json 3 REQUIRED)
nomo_add_test(nomo_locomotion_test
  SOURCES
    cpg_walk_test.cc
    gait_kinematics_test.cc
    keyframe_motion_test.cc
    kinematics_test.cc
    motion_controller_test.cc
  DEPS nomo::locomotion nlohmann_json::nlohmann_json)
endif()

if(NOMO_BUILD_BENCHMARKS)
  nomo_add_benchmark(nomo-bench-locomotion SOURCES locomotion_bench.cc DEPS nomo::locomotion)
endif()
