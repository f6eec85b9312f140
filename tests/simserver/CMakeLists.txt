if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_simserver_test
  SOURCES
    agent_server_test.cc
    physics_validation_test.cc
  DEPS nomo::simserver)
endif()
