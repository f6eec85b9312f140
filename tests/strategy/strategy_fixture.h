#pragma once
// The shipped field and team, and slow walk limits, for the strategy's tests.

#include <gtest/gtest.h>

#include "nomo/core/field.h"
#include "nomo/core/locomotion_request.h"
#include "nomo/strategy/team_config.h"

namespace nomo::strategy::testing {

class StrategyFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    auto f = LoadFieldGeometry(std::string(NOMO_CONFIG_DIR) + "/field.toml");
    ASSERT_TRUE(f) << f.error().message;
    field_ = *f;
    auto t = LoadTeamConfig(std::string(NOMO_CONFIG_DIR) + "/team.toml");
    ASSERT_TRUE(t) << t.error().message;
    team_ = *t;
    limits_.max_forward_m_s = 0.3;
    limits_.max_turn_rad_s = 0.5;
  }

  FieldGeometry field_;
  TeamConfig team_;
  LocomotionLimits limits_;
};

}  // namespace nomo::strategy::testing
