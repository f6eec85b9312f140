if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_core_test
  SOURCES
    angles_test.cc
    attitude_test.cc
    config_test.cc
    field_test.cc
    play_mode_test.cc
    pose_test.cc
    rng_test.cc
    robot_model_test.cc
    sim_clock_test.cc
  DEPS nomo::core)
endif()
