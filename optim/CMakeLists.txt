# nomo::optim, layer 1: optimisers as libraries (CMA-ES, used by the gait tuner, the get-up search and
# tactic tuning). Third-party: Eigen.
nomo_add_library(optim
  SOURCES
    src/cmaes.cc
  PUBLIC_DEPS nomo::core)
