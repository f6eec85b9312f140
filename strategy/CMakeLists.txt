# nomo::strategy, layer 2: formations, roles and decisions as pure functions of the world state.
# Third-party: Boost.Polygon (the formations' Delaunay triangulation, header-only).
find_package(Boost 1.74 REQUIRED)
nomo_add_library(strategy
  SOURCES
    src/ball_decision.cc
    src/decision.cc
    src/formation.cc
    src/player.cc
    src/role_assignment.cc
    src/team_message.cc
    src/team_play.cc
    src/team_config.cc
  PUBLIC_DEPS nomo::core nomo::field2d
  PRIVATE_DEPS Boost::headers)
