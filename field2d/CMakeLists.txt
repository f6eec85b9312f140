# nomo::field2d, layer 1: the fast 2D field on Box2D, with dynamics measured from nomo-sim.
find_package(box2d REQUIRED)
nomo_add_library(field2d
  SOURCES
    src/match.cc
    src/model.cc
    src/rollout.cc
    src/world.cc
    src/world_state.cc
  PUBLIC_DEPS nomo::core
  PRIVATE_DEPS box2d::box2d)
