if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_agent_test
  SOURCES
    skills_test.cc
    team_hearing_test.cc
    tracking_test.cc
  DEPS nomo::agent)
endif()
