# nomo::locomotion, layer 1: kinematics, the CPG walk, PD joint control, keyframe motions. Third-party: Eigen.
nomo_add_library(locomotion
  SOURCES
    src/cpg_walk.cc
    src/gait_kinematics.cc
    src/keyframe_motion.cc
    src/kinematics.cc
    src/motion_controller.cc
    src/phase_oscillators.cc
    src/walk_parameters.cc
  PUBLIC_DEPS nomo::core)
