# Acceptance tests across folders (locomotion in the embedded simulator, ...): layer 4.
if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_integration_test
  SOURCES
    walk_acceptance_test.cc
  DEPS nomo::locomotion nomo::simserver)
endif()
