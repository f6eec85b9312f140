# nomo::strategy, layer 2: formations, roles and decisions as pure functions of the world state.
# Third-party: Boost.Polygon (the formations' Delaunay triangulation, header-only), OMPL (paths).
find_package(Boost 1.74 REQUIRED)
find_package(ompl REQUIRED)
# Debian's OMPL config gives variables, not a target, and lists the Boost libraries OMPL itself links
# with (their -dev packages need not be there): only libompl is ours to link.
find_library(NOMO_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
add_library(nomo_ompl INTERFACE)
target_include_directories(nomo_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(nomo_ompl INTERFACE ${NOMO_OMPL_LIBRARY})
nomo_add_library(strategy
  SOURCES
    src/ball_decision.cc
    src/decision.cc
    src/formation.cc
    src/path_planner.cc
    src/player.cc
    src/role_assignment.cc
    src/team_message.cc
    src/team_play.cc
    src/team_config.cc
  PUBLIC_DEPS nomo::core nomo::field2d
  PRIVATE_DEPS Boost::headers nomo_ompl)
