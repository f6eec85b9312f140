# nomo::strategy, layer 2: formations, roles and decisions as pure functions of the world state.
nomo_add_library(strategy
  SOURCES
    src/decision.cc
    src/player.cc
    src/role_assignment.cc
    src/team_message.cc
    src/team_config.cc
  PUBLIC_DEPS nomo::core)
