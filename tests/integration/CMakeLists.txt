# Acceptance tests across folders (locomotion in the embedded simulator, ...): layer 4.
if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_integration_test
  SOURCES
    motion_acceptance_test.cc
    walk_acceptance_test.cc
  DEPS nomo::locomotion nomo::simserver)
endif()
