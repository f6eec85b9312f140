# nomo::coach, layer 3: the team's plan from the agents' beliefs on the bus (fusion, then the strategy
# library's picture of the team), for nomo-coach.
nomo_add_library(coach
  SOURCES
    src/coach.cc
  PUBLIC_DEPS nomo::core nomo::strategy nomo::bus)
