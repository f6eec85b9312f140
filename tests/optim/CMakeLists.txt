if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_optim_test
  SOURCES
    cmaes_test.cc
  DEPS nomo::optim)
endif()
