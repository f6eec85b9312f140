if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_agent_test
  SOURCES
    localizer_test.cc
  DEPS nomo::agent nomo::simserver)
endif()
