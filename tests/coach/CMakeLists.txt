if(NOMO_BUILD_TESTS)
nomo_add_test(nomo_coach_test SOURCES coach_test.cc DEPS nomo::coach nomo::bus)
endif()
