#include "nomo/simserver_client/perception_codec.h"

#include <gtest/gtest.h>

#include "nomo/core/angles.h"
#include "nomo/core/rng.h"
#include "trace_util.h"

namespace nomo::wire {
namespace {

using testing::ReadTrace;

RobotModel Model(int type) {
  auto m = LoadRobotModel(NOMO_CONFIG_DIR, type);
  if (!m) ADD_FAILURE() << m.error().message;
  return m ? *m : RobotModel{};
}

TEST(PerceptionTraceTest, AgentTraceDecodesWithTheRecordedFacts) {
  const auto msgs = ReadTrace("agent_trace.txt");
  ASSERT_EQ(msgs.size(), 300u);
  PerceptionDecoder decoder;
  Perception p;
  int with_vision = 0, with_hear = 0, with_unum = 0;
  bool saw_play_on = false, saw_goal_left = false, saw_kick_off_right = false;
  double last_time = -1.0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    const Status s = decoder.Decode(msgs[i], p);
    ASSERT_TRUE(s.ok()) << "message " << i + 1 << ": " << s.error().message;
    EXPECT_EQ(p.unknown_perceptors, 0);
    EXPECT_EQ(p.joint_angle_rad.Count(), 22u) << "message " << i + 1;
    EXPECT_GT(p.server_time_s, last_time);
    last_time = p.server_time_s;
    with_vision += p.vision.has_value();
    with_hear += !p.heard.empty();
    if (p.game.unum) {
      ++with_unum;
      EXPECT_EQ(*p.game.unum, 1);
      EXPECT_EQ(p.game.side, Side::kLeft);
    }
    saw_play_on |= p.game.play_mode == PlayMode::kPlayOn;
    saw_goal_left |= p.game.play_mode == PlayMode::kGoalLeft;
    saw_kick_off_right |= p.game.play_mode == PlayMode::kKickOffRight;
  }
  EXPECT_EQ(with_vision, 100);
  EXPECT_EQ(with_hear, 2);
  EXPECT_EQ(with_unum, 1);  // only the first GS after init
  EXPECT_TRUE(saw_play_on);
  EXPECT_TRUE(saw_goal_left);
  EXPECT_TRUE(saw_kick_off_right);
}

TEST(PerceptionTraceTest, FirstMessageDetails) {
  const auto msgs = ReadTrace("agent_trace.txt");
  PerceptionDecoder decoder;
  Perception p;
  ASSERT_TRUE(decoder.Decode(msgs[0], p).ok());
  EXPECT_DOUBLE_EQ(p.server_time_s, 1.82);
  ASSERT_TRUE(p.vision.has_value());
  const auto& f1l = p.vision->landmarks[static_cast<std::size_t>(LandmarkId::kF1L)];
  ASSERT_TRUE(f1l.has_value());
  EXPECT_DOUBLE_EQ(f1l->distance_m, 18.66);
  EXPECT_NEAR(f1l->horizontal_rad, DegToRad(53.66), 1e-12);  // positive = to the left
  EXPECT_NEAR(f1l->vertical_rad, DegToRad(-5.10), 1e-12);
  ASSERT_TRUE(p.vision->ball.has_value());
  EXPECT_DOUBLE_EQ(p.vision->ball->distance_m, 1.89);
  EXPECT_EQ(p.vision->lines.size(), 9u);
  EXPECT_NEAR(p.vision->lines[0].end.distance_m, 11.12, 1e-12);
}

TEST(PerceptionTraceTest, HearMessagesWithTeamLabel) {
  const auto msgs = ReadTrace("agent_trace.txt");
  PerceptionDecoder decoder;
  Perception p;
  std::vector<HeardMessage> heard;
  for (const auto& m : msgs) {
    ASSERT_TRUE(decoder.Decode(m, p).ok());
    heard.insert(heard.end(), p.heard.begin(), p.heard.end());
  }
  ASSERT_EQ(heard.size(), 2u);
  EXPECT_EQ(heard[0].team, "Probe");
  EXPECT_TRUE(heard[0].self);
  EXPECT_EQ(heard[0].message, "hello_from_1");
  EXPECT_EQ(heard[1].team, "Opp");
  EXPECT_FALSE(heard[1].self);
  EXPECT_NEAR(heard[1].direction_rad, DegToRad(-12.07), 1e-12);
  EXPECT_DOUBLE_EQ(heard[1].game_time_s, 0.44);
}

TEST(PerceptionTraceTest, AHearTheRealServerEmptiedIsNothingHeardAndTheRestIsRead) {
  // As rcssserver3d 0.7.3 sent it for a say that began with '"' (its parser read a string there).
  const std::string m = "(time (now 180.92))(GS (sl 0) (sr 0) (t 89.60) (pm PlayOn))(hear NomoFC 89.60 -90.02 )"
                        "(hear NomoFC 89.60 self ok)(GYR (n torso) (rt 29.71 -27.86 -0.85))";
  PerceptionDecoder decoder;
  Perception p;
  ASSERT_TRUE(decoder.Decode(m, p).ok());
  ASSERT_EQ(p.heard.size(), 1u);
  EXPECT_EQ(p.heard[0].message, "ok");
  ASSERT_TRUE(p.gyro_in_torso_rad_s.has_value());
  EXPECT_NEAR(p.gyro_in_torso_rad_s->x(), DegToRad(29.71), 1e-9);
  // Without a team label, three parts are TIME DIR MSG as before.
  ASSERT_TRUE(decoder.Decode("(time (now 1.00))(hear 0.44 self hi)", p).ok());
  ASSERT_EQ(p.heard.size(), 1u);
  EXPECT_EQ(p.heard[0].message, "hi");
}

TEST(PerceptionTraceTest, ALineWithANanEndPointIsSkippedAndTheRestIsRead) {
  // As rcssserver3d 0.7.3 sent it now and then.
  const std::string m = "(time (now 20.00))(GS (t 10.00) (pm PlayOn))(See (L (pol 30.67 25.81 34.53) (pol 30.13 60.21 20.37)) "
                        "(L (pol 30.68 25.75 34.51) (pol nan nan nan)) (L (pol 27.48 52.64 24.68) (pol 27.47 39.89 30.05)))";
  PerceptionDecoder decoder;
  Perception p;
  ASSERT_TRUE(decoder.Decode(m, p).ok());
  ASSERT_TRUE(p.vision.has_value());
  EXPECT_EQ(p.vision->lines.size(), 2u);
  // A malformed line is still an error.
  EXPECT_FALSE(decoder.Decode("(time (now 20.00))(See (L (pol 30.68 25.75 34.51) (pol x y z)))", p).ok());
}

TEST(PerceptionTraceTest, Agent2ShowsToesAndToePressure) {
  const auto msgs = ReadTrace("agent2_trace.txt");
  ASSERT_EQ(msgs.size(), 300u);
  PerceptionDecoder decoder;
  Perception p;
  int toe_contacts = 0, with_vision = 0;
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    ASSERT_TRUE(decoder.Decode(msgs[i], p).ok()) << i;
    EXPECT_EQ(p.joint_angle_rad.Count(), 24u);
    EXPECT_TRUE(p.joint_angle_rad.Has(JointId::kLToePitch));
    EXPECT_TRUE(p.joint_angle_rad.Has(JointId::kRToePitch));
    toe_contacts += p.force_resistance[static_cast<std::size_t>(FootSensorId::kLeftToe)].has_value();
    with_vision += p.vision.has_value();
    if (p.game.unum) {
      EXPECT_EQ(p.game.side, Side::kRight);
    }
  }
  EXPECT_GT(toe_contacts, 100);
  EXPECT_GE(with_vision, 99);
}

// The server-side formatter reproduces real messages byte for byte (vision objects may come in another
// order, so vision messages are compared after decoding).
void ExpectFormatterReproduces(const std::string& trace, int type) {
  const RobotModel model = Model(type);
  PerceptionDecoder decoder, redecoder;
  Perception p, q;
  int exact = 0;
  for (const auto& m : ReadTrace(trace)) {
    ASSERT_TRUE(decoder.Decode(m, p).ok());
    std::string out;
    FormatPerception(p, model, out);
    if (!p.vision) {
      EXPECT_EQ(out, m);
      exact += out == m;
      continue;
    }
    ASSERT_TRUE(redecoder.Decode(out, q).ok()) << out;
    std::string again;
    FormatPerception(q, model, again);
    EXPECT_EQ(again, out);
    ASSERT_EQ(q.vision->lines.size(), p.vision->lines.size());
    ASSERT_EQ(q.vision->players.size(), p.vision->players.size());
  }
  EXPECT_EQ(exact, 200);
}

TEST(PerceptionFormatTest, ReproducesAgentTraceExactly) { ExpectFormatterReproduces("agent_trace.txt", 0); }
TEST(PerceptionFormatTest, ReproducesToeRobotTraceExactly) { ExpectFormatterReproduces("agent2_trace.txt", 4); }

TEST(PerceptionFormatTest, TwoDecimalsLikeTheServer) {
  std::string s;
  AppendFixed2(s, -0.001);
  s += ' ';
  AppendFixed2(s, 29.4249);
  s += ' ';
  AppendFixed2(s, 1e7);
  EXPECT_EQ(s, "-0.00 29.42 10000000.00");
}

PolarMeasurement RandomPolar(Rng& rng) {
  return {rng.Uniform(0.1, 40.0), DegToRad(rng.Uniform(-60, 60)), DegToRad(rng.Uniform(-60, 60))};
}

void ExpectPolarNear(const PolarMeasurement& a, const PolarMeasurement& b) {
  EXPECT_NEAR(a.distance_m, b.distance_m, 0.005 + 1e-9);
  EXPECT_NEAR(a.horizontal_rad, b.horizontal_rad, DegToRad(0.005) + 1e-9);
  EXPECT_NEAR(a.vertical_rad, b.vertical_rad, DegToRad(0.005) + 1e-9);
}

TEST(PerceptionRoundTripTest, RandomPerceptionsWithinWirePrecision) {
  Rng rng(2026);
  PerceptionDecoder decoder;
  for (int trial = 0; trial < 300; ++trial) {
    const int type = trial % kRobotTypeCount;
    static const std::array<RobotModel, 5> models = {Model(0), Model(1), Model(2), Model(3), Model(4)};
    const RobotModel& model = models[static_cast<std::size_t>(type)];
    Perception p;
    p.server_time_s = rng.Uniform(0, 1000);
    p.game.game_time_s = rng.Uniform(0, 600);
    p.game.score_left = static_cast<int>(rng.Uniform(0, 10));
    p.game.score_right = static_cast<int>(rng.Uniform(0, 10));
    p.game.play_mode = static_cast<PlayMode>(static_cast<int>(rng.Uniform(0, 21)));
    if (trial % 7 == 0) {
      p.game.unum = 1 + trial % 11;
      p.game.side = trial % 2 ? Side::kLeft : Side::kRight;
    }
    p.gyro_in_torso_rad_s = Eigen::Vector3d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    p.accel_in_torso_m_s2 = Eigen::Vector3d(rng.Uniform(-20, 20), rng.Uniform(-20, 20), rng.Uniform(-20, 20));
    for (const auto& j : model.joints) p.joint_angle_rad.Set(j.id, rng.Uniform(j.min_rad, j.max_rad));
    for (std::size_t f = 0; f < kFootSensorCount; ++f) {
      if ((f >= 2 && !model.HasToes()) || rng.Uniform01() < 0.3) continue;
      p.force_resistance[f] = ForceResistance{Eigen::Vector3d(rng.Uniform(-0.04, 0.04), rng.Uniform(-0.08, 0.08), -0.01),
                                              Eigen::Vector3d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(0, 200))};
    }
    if (trial % 3 == 0) {
      Vision v;
      for (auto& lm : v.landmarks) {
        if (rng.Uniform01() < 0.5) lm = RandomPolar(rng);
      }
      if (rng.Uniform01() < 0.7) v.ball = RandomPolar(rng);
      for (int k = 0; k < 3; ++k) {
        SeenPlayer pl{k % 2 ? "NomoFC" : "Opp", 1 + k, {}};
        pl.parts[0] = RandomPolar(rng);
        pl.parts[3] = RandomPolar(rng);
        v.players.push_back(pl);
      }
      for (int k = 0; k < 5; ++k) v.lines.push_back({RandomPolar(rng), RandomPolar(rng)});
      p.vision = v;
    }
    if (trial % 5 == 0) p.heard.push_back({"NomoFC", 12.34, false, DegToRad(-45.5), "pass_to_7"});

    std::string wire;
    FormatPerception(p, model, wire);
    Perception q;
    const Status s = decoder.Decode(wire, q);
    ASSERT_TRUE(s.ok()) << s.error().message << "\n" << wire;
    EXPECT_NEAR(q.server_time_s, p.server_time_s, 0.005 + 1e-9);
    EXPECT_EQ(q.game.play_mode, p.game.play_mode);
    EXPECT_EQ(q.game.unum, p.game.unum);
    EXPECT_EQ(q.game.side, p.game.side);
    EXPECT_EQ(q.game.score_left, p.game.score_left);
    EXPECT_LT((*q.gyro_in_torso_rad_s - *p.gyro_in_torso_rad_s).cwiseAbs().maxCoeff(), DegToRad(0.005) + 1e-9);
    EXPECT_LT((*q.accel_in_torso_m_s2 - *p.accel_in_torso_m_s2).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
    EXPECT_EQ(q.joint_angle_rad.Count(), model.joints.size());
    for (const auto& j : model.joints) {
      EXPECT_NEAR(q.joint_angle_rad[j.id], p.joint_angle_rad[j.id], DegToRad(0.005) + 1e-9);
    }
    for (std::size_t f = 0; f < kFootSensorCount; ++f) {
      ASSERT_EQ(q.force_resistance[f].has_value(), p.force_resistance[f].has_value());
      if (p.force_resistance[f]) {
        EXPECT_LT((q.force_resistance[f]->force_in_foot_n - p.force_resistance[f]->force_in_foot_n).cwiseAbs().maxCoeff(), 0.005 + 1e-9);
      }
    }
    ASSERT_EQ(q.vision.has_value(), p.vision.has_value());
    if (p.vision) {
      for (std::size_t k = 0; k < kLandmarkCount; ++k) {
        ASSERT_EQ(q.vision->landmarks[k].has_value(), p.vision->landmarks[k].has_value());
        if (p.vision->landmarks[k]) ExpectPolarNear(*q.vision->landmarks[k], *p.vision->landmarks[k]);
      }
      ASSERT_EQ(q.vision->players.size(), 3u);
      EXPECT_EQ(q.vision->players[1].team, "NomoFC");
      EXPECT_EQ(q.vision->players[2].id, 3);
      ExpectPolarNear(*q.vision->players[2].parts[3], *p.vision->players[2].parts[3]);
      EXPECT_FALSE(q.vision->players[2].parts[1].has_value());
      ASSERT_EQ(q.vision->lines.size(), 5u);
      ExpectPolarNear(q.vision->lines[4].end, p.vision->lines[4].end);
    }
    ASSERT_EQ(q.heard.size(), p.heard.size());
    if (!p.heard.empty()) {
      EXPECT_EQ(q.heard[0].message, "pass_to_7");
      EXPECT_NEAR(q.heard[0].direction_rad, DegToRad(-45.5), 1e-9);
    }
  }
}

TEST(PerceptionDecodeTest, OrderDoesNotMatterAndUnknownsAreCounted) {
  PerceptionDecoder decoder;
  Perception p;
  ASSERT_TRUE(decoder.Decode("(HJ (n hj1) (ax 10.00))(XYZ (a 1))(GS (pm PlayOn) (t 3.00) (sl 1) (sr 2))"
                             "(HJ (n zz9) (ax 1.00))(time (now 5.00))",
                             p)
                  .ok());
  EXPECT_EQ(p.unknown_perceptors, 2);
  EXPECT_NEAR(p.joint_angle_rad[JointId::kHeadYaw], DegToRad(10.0), 1e-12);
  EXPECT_EQ(p.game.play_mode, PlayMode::kPlayOn);
  EXPECT_EQ(p.game.score_right, 2);
  EXPECT_DOUBLE_EQ(p.server_time_s, 5.0);
}

TEST(PerceptionDecodeTest, MalformedCorpusGivesErrorsNotCrashes) {
  const std::vector<std::string> corpus = {
      "",
      "(time (now 1.0)",
      "(time (now 1.0)))",
      "(time (now abc))",
      "(time (now nan))",
      "(time (now 1e400))",
      "(time (now 1.0))(HJ (n hj1) (ax))",
      "(time (now 1.0))(HJ (n hj1) (ax 1 2))",
      "(time (now 1.0))(GS (pm NoSuchMode))",
      "(time (now 1.0))(GS (unum -3))",
      "(time (now 1.0))(GS (sl 99999999999999999999))",
      "(time (now 1.0))(GYR (n torso) (rt 1 2))",
      "(time (now 1.0))(See (B (pol 1 2)))",
      "(time (now 1.0))(See (B (pol -1 2 3)))",
      "(time (now 1.0))(See (L (pol 1 2 3)))",
      "(time (now 1.0))(See (P (team X) (head (pol 1 2 3))))",
      "(time (now 1.0))(hear)",
      "(time (now 1.0))(hear T x self m)",
      "(time (now 1.0))(FRP (n lf) (c 1 2 3))",
      "(GS (pm PlayOn))",
      std::string("(time (now 1.0))\x00\x01\x02\xff", 20),
      std::string(5000, '(') + std::string(5000, ')'),
      std::string(2u << 20, 'a'),
  };
  PerceptionDecoder decoder;
  Perception p;
  for (const auto& m : corpus) {
    const Status s = decoder.Decode(m, p);
    EXPECT_FALSE(s.ok()) << "accepted: " << m.substr(0, 80);
    if (!s.ok()) {
      EXPECT_EQ(s.error().message.rfind("byte ", 0), 0u) << s.error().message;
    }
  }
  // Random binary garbage.
  Rng rng(99);
  for (int i = 0; i < 2000; ++i) {
    std::string g(static_cast<std::size_t>(rng.Uniform(0, 300)), '\0');
    for (auto& c : g) c = static_cast<char>(rng.NextU64() & 0xff);
    (void)decoder.Decode(g, p);
  }
}

}  // namespace
}  // namespace nomo::wire
