# nomo::core, layer 0: vocabulary. Third-party: Eigen and toml++ only.
nomo_add_library(core
  SOURCES
    src/attitude.cc
    src/config.cc
    src/field.cc
    src/joint_id.cc
    src/play_mode.cc
    src/pose2.cc
    src/pose3.cc
    src/robot_model.cc
    src/rules.cc
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS tomlplusplus::tomlplusplus)
