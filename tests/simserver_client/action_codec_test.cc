#include "nomo/simserver_client/action_codec.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "trace_util.h"

namespace nomo::wire {
namespace {

RobotModel Model(int type) {
  auto m = LoadRobotModel(NOMO_CONFIG_DIR, type);
  if (!m) ADD_FAILURE() << m.error().message;
  return m ? *m : RobotModel{};
}

TEST(ActionEncodeTest, FullMessageInServerSyntax) {
  const RobotModel m = Model(4);
  Actions a;
  a.scene = SceneRequest{m.scene, 4};
  a.init = InitRequest{0, "NomoFC"};
  a.beam = BeamRequest{-5.0, 1.5, DegToRad(90.0)};
  a.joint_velocity_rad_s.Set(JointId::kHeadYaw, 1.0);
  a.joint_velocity_rad_s.Set(JointId::kLToePitch, -100.0);  // clamped to 6.1395
  a.say = "hello_7";
  a.pass = true;
  a.syn = true;
  std::string out;
  ASSERT_TRUE(EncodeActions(a, m, out).ok());
  EXPECT_EQ(out,
            "(scene rsg/agent/nao/nao_hetero.rsg 4)(init (unum 0)(teamname NomoFC))(beam -5.000 1.500 90.000)"
            "(he1 1.00000)(lle7 -6.13950)(say hello_7)(pass)(syn)");
}

TEST(ActionEncodeTest, ClampsPerJointMaxSpeed) {
  const RobotModel m = Model(2);  // fast ankle pitch, slow ankle roll
  Actions a;
  a.joint_velocity_rad_s.Set(JointId::kLAnklePitch, 50.0);
  a.joint_velocity_rad_s.Set(JointId::kLAnkleRoll, -50.0);
  std::string out;
  ASSERT_TRUE(EncodeActions(a, m, out).ok());
  EXPECT_EQ(out, "(lle5 8.80667)(lle6 -3.47234)");
}

TEST(ActionEncodeTest, InvalidInputIsAnErrorAndNothingIsWritten) {
  const RobotModel m = Model(0);
  std::string out = "prefix";
  Actions a;
  a.say = "has space";
  EXPECT_FALSE(EncodeActions(a, m, out).ok());
  a.say = "this_message_is_too_long";
  EXPECT_FALSE(EncodeActions(a, m, out).ok());
  a.say = "paren(";
  EXPECT_FALSE(EncodeActions(a, m, out).ok());
  a.say = "tab\tx";
  EXPECT_FALSE(EncodeActions(a, m, out).ok());
  // rcssserver3d's S-expression parser cuts or empties these (a string, a quote, an escape, a comment).
  for (const char* cut : {"a\"b", "\"ab", "it's", "a\\b", ";ab"}) {
    a.say = cut;
    EXPECT_FALSE(EncodeActions(a, m, out).ok()) << cut;
  }
  a.say = "a;b!#$%&*~";
  EXPECT_TRUE(ValidateSayMessage(*a.say).ok());
  a.say = "ok_20_chars_exactly!";
  a.joint_velocity_rad_s.Set(JointId::kLToePitch, 1.0);  // type 0 has no toes
  EXPECT_FALSE(EncodeActions(a, m, out).ok());
  Actions b;
  b.joint_velocity_rad_s.Set(JointId::kHeadYaw, std::nan(""));
  EXPECT_FALSE(EncodeActions(b, m, out).ok());
  Actions c;
  c.init = InitRequest{3, "bad team"};
  EXPECT_FALSE(EncodeActions(c, m, out).ok());
  EXPECT_EQ(out, "prefix");
  Actions d;
  d.say = "ok_20_chars_exactly!";
  d.syn = true;
  ASSERT_TRUE(EncodeActions(d, m, out).ok());
  EXPECT_EQ(out, "prefix(say ok_20_chars_exactly!)(syn)");
}

TEST(ActionDecodeTest, RandomActionsRoundTrip) {
  Rng rng(5);
  ActionDecoder decoder;
  DecodedActions got;
  for (int trial = 0; trial < 500; ++trial) {
    const RobotModel m = Model(trial % 5);
    Actions a;
    for (const auto& j : m.joints) {
      if (rng.Uniform01() < 0.8) a.joint_velocity_rad_s.Set(j.id, rng.Uniform(-j.max_speed_rad_s, j.max_speed_rad_s));
    }
    if (trial % 4 == 0) a.beam = BeamRequest{rng.Uniform(-15, 0), rng.Uniform(-10, 10), rng.Uniform(-3, 3)};
    if (trial % 6 == 0) a.say = "m" + std::to_string(trial);
    if (trial % 10 == 0) a.init = InitRequest{trial % 12, "T" + std::to_string(trial)};
    a.syn = trial % 2 == 0;
    std::string wire;
    ASSERT_TRUE(EncodeActions(a, m, wire).ok());
    decoder.Decode(wire, got);
    EXPECT_TRUE(got.warnings.empty()) << got.warnings.front();
    EXPECT_FALSE(got.parse_error.has_value());
    for (std::size_t i = 0; i < kJointCount; ++i) {
      ASSERT_EQ(got.actions.joint_velocity_rad_s.present[i], a.joint_velocity_rad_s.present[i]);
      if (a.joint_velocity_rad_s.present[i]) {
        EXPECT_NEAR(got.actions.joint_velocity_rad_s.value[i], a.joint_velocity_rad_s.value[i], 5e-6);
      }
    }
    ASSERT_EQ(got.actions.beam.has_value(), a.beam.has_value());
    if (a.beam) {
      EXPECT_NEAR(got.actions.beam->x_m, a.beam->x_m, 5e-4);
      EXPECT_NEAR(got.actions.beam->heading_rad, NormalizeAngle(a.beam->heading_rad), DegToRad(5e-4));
    }
    EXPECT_EQ(got.actions.say, a.say);
    ASSERT_EQ(got.actions.init.has_value(), a.init.has_value());
    if (a.init) {
      EXPECT_EQ(got.actions.init->unum, a.init->unum);
      EXPECT_EQ(got.actions.init->team_name, a.init->team_name);
    }
    EXPECT_EQ(got.actions.syn, a.syn);
  }
}

TEST(ActionDecodeTest, ToleratesBadInputWithWarnings) {
  ActionDecoder decoder;
  DecodedActions got;
  decoder.Decode("garbage (he1 abc)(he2 1.5)(bogus 1)(beam 1 2)(he2 -0.5)(say two words)(lae3 2 3)(say toolong_message_over_20)(rae3)(syn)", got);
  EXPECT_TRUE(got.actions.syn);
  // Joint arguments as the server's atof reads them: non-numeric is 0, the first of two counts, a
  // missing one drops the command.
  ASSERT_TRUE(got.actions.joint_velocity_rad_s.Has(JointId::kHeadYaw));
  EXPECT_DOUBLE_EQ(got.actions.joint_velocity_rad_s[JointId::kHeadYaw], 0.0);
  EXPECT_DOUBLE_EQ(got.actions.joint_velocity_rad_s[JointId::kLElbowYaw], 2.0);
  EXPECT_FALSE(got.actions.joint_velocity_rad_s.Has(JointId::kRElbowYaw));
  EXPECT_DOUBLE_EQ(got.actions.joint_velocity_rad_s[JointId::kHeadPitch], -0.5);  // the later command wins
  EXPECT_FALSE(got.actions.beam.has_value());
  EXPECT_FALSE(got.actions.say.has_value());
  EXPECT_GE(got.warnings.size(), 6u);
  EXPECT_NE(got.warnings[0].find("he1"), std::string::npos);
  // An unbalanced '(' loses the rest, as on the real server, but what came before is kept.
  decoder.Decode("(he1 1.0)(say (x)(syn)", got);
  EXPECT_TRUE(got.parse_error.has_value());
  EXPECT_TRUE(got.actions.joint_velocity_rad_s.Has(JointId::kHeadYaw));
  EXPECT_FALSE(got.actions.syn);
}

TEST(ActionDecodeTest, DecodesEverythingTheProbeAgentsSent) {
  // sent_agent*.txt: "cycle<TAB>message" lines of real traffic to the server.
  ActionDecoder decoder;
  DecodedActions got;
  int decoded = 0, with_scene = 0, with_init = 0;
  for (const char* name : {"sent_agent1.txt", "sent_agent2.txt"}) {
    for (const auto& line : testing::ReadTrace(name)) {
      const auto paren = line.find('(');
      if (paren == std::string::npos) continue;
      decoder.Decode(std::string_view(line).substr(paren), got);
      ++decoded;
      with_scene += got.actions.scene.has_value();
      with_init += got.actions.init.has_value();
    }
  }
  EXPECT_GT(decoded, 100);
  EXPECT_GE(with_scene, 2);
  EXPECT_GE(with_init, 2);
}

}  // namespace
}  // namespace nomo::wire
