// nomo-gait-tune stride: the fastest flat-foot stride the joints can track within the ranges.
#include <cstdio>
#include <string>

#include "gait_tune/flat_foot_stride.h"
#include "nomo-gait-tune/subcommands.h"
#include "nomo/core/angles.h"
#include "nomo/core/robot_model.h"

namespace nomo::gait_tune_cli {

CLI::App* AddStride(CLI::App& app, StrideArgs& a) {
  auto& [stride_type, stride_steps] = a;
  CLI::App* stride_cmd = app.add_subcommand("stride", "the fastest flat-foot stride the joints can track within the design's ranges (kinematics only); one JSON object");
  stride_cmd->add_option("--robot-type", stride_type, "robot type 0-4")->check(CLI::Range(0, 4));
  stride_cmd->add_option("--steps", stride_steps, "grid points per searched parameter")->check(CLI::Range(2, 40));

  return stride_cmd;
}

int RunStride(const StrideArgs& a, const nomo::tune::TunerOptions& o) {
  const auto& [stride_type, stride_steps] = a;
  auto model = nomo::LoadRobotModel(o.config_dir, stride_type);
  if (!model) {
    std::fprintf(stderr, "nomo-gait-tune stride: %s\n", model.error().message.c_str());
    return 1;
  }
  const nomo::tune::FlatFootStride b = nomo::tune::SearchFastestFlatFootStride(*model, stride_steps);
  const nomo::loco::GaitKinematics& g = b.kinematics;
  std::printf("{\"robot_type\": %d, \"leg_m\": %.4f, \"trackable_speed_m_s\": %.4f, \"reach_only_speed_m_s\": %.4f, "
              "\"at\": {\"omega_rad_s\": %.3f, \"H_m\": %.4f, \"alpha_max_m\": %.4f, \"h_m\": %.4f, \"r_deg\": %.2f}, "
              "\"sweep_speed_m_s\": %.4f, \"commanded_speed_m_s\": %.4f, \"peak_joint\": \"%s\", \"peak_joint_rate_rad_s\": %.3f, "
              "\"candidates\": %d}\n",
              stride_type, nomo::loco::WalkParameterRanges(model->Legs()).leg_m, g.trackable_speed_m_s, b.reach_only_m_s,
              b.best.omega_rad_s, b.best.H_m, b.best.alpha_max_m, b.best.h_m, nomo::RadToDeg(b.best.r_rad),
              g.sweep_speed_m_s, g.commanded_speed_m_s, std::string(nomo::EffectorName(g.peak_joint)).c_str(),
              g.peak_joint_rate_rad_s, b.candidates);
  return 0;
}

}  // namespace nomo::gait_tune_cli
