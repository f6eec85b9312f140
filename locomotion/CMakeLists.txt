# nomo::locomotion, layer 1: kinematics, the CPG walk, PD joint control, keyframe motions. Third-party: Eigen.
nomo_add_library(locomotion
  SOURCES
    src/kinematics.cc
  PUBLIC_DEPS nomo::core)
