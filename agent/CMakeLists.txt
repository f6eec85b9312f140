# nomo::agent, layer 3: the world model (Ceres localisation, ball and player tracking), skills and the
# per-cycle pipeline. Third-party: Ceres (private: no Ceres type in a public header).
find_package(Ceres REQUIRED)

nomo_add_library(agent
  SOURCES
    src/agent.cc
    src/ball_filter.cc
    src/localizer.cc
    src/player_tracker.cc
    src/skills.cc
    src/world_model.cc
  PUBLIC_DEPS nomo::core nomo::locomotion nomo::strategy
  PRIVATE_DEPS Ceres::ceres)
