#include "nomo/strategy/team_message.h"

#include <algorithm>
#include <cmath>

#include "nomo/core/angles.h"
#include "nomo/core/say.h"
#include "nomo/core/sim_clock.h"

namespace nomo::strategy {
namespace {

// The digits: the say characters (core/say.h) in code order, without ';' (a comment at the start).
constexpr bool IsMessageChar(int c) { return c > 0 && c < 128 && IsSayChar(static_cast<char>(c)) && c != ';'; }
constexpr int CountMessageChars() {
  int n = 0;
  for (int c = 0; c < 128; ++c) n += IsMessageChar(c) ? 1 : 0;
  return n;
}
constexpr int kBase = CountMessageChars();
static_assert(kBase == 88);
constexpr double kPositionStepM = 0.01;
constexpr int kPositionX = 1600, kPositionY = 1100;  // steps either side: +-16 m, +-11 m
constexpr double kAgeStepS = 0.1;
constexpr int kTeamSize = 11;
static_assert(kBase * kBase > 2 * kPositionX && kBase > 11);

struct Alphabet {
  char digit[128] = {};
  int value[128] = {};
  constexpr Alphabet() {
    int n = 0;
    for (int c = 0; c < 128; ++c) {
      value[c] = -1;
      if (IsMessageChar(c)) {
        digit[n] = static_cast<char>(c);
        value[c] = n++;
      }
    }
  }
};
constexpr Alphabet kAlphabet;

char Digit(int v) { return kAlphabet.digit[v]; }

int Value(char ch) {
  const auto c = static_cast<unsigned char>(ch);
  return c < 128 ? kAlphabet.value[c] : -1;
}

void Put(std::string& out, int v, int digits) {
  for (int k = digits - 1; k >= 0; --k) {
    int d = v;
    for (int i = 0; i < k; ++i) d /= kBase;
    out += Digit(d % kBase);
  }
}

int Quantize(double v, double step, int limit) { return std::clamp(static_cast<int>(std::lround(v / step)), -limit, limit); }

}  // namespace

std::string EncodeTeamMessage(const TeamMessage& m) {
  std::string out;
  Put(out, std::clamp(m.unum, 1, kTeamSize) - 1, 1);
  Put(out, Quantize(m.position_in_team_m.x(), kPositionStepM, kPositionX) + kPositionX, 2);
  Put(out, Quantize(m.position_in_team_m.y(), kPositionStepM, kPositionY) + kPositionY, 2);
  const double turn = NormalizeAngle(m.heading_in_team_rad) / kTwoPi;  // (-0.5, 0.5]
  Put(out, static_cast<int>(std::lround((turn < 0 ? turn + 1.0 : turn) * kBase)) % kBase, 1);
  Put(out, (m.fallen ? 1 : 0) + (m.ball_known ? 2 : 0) + (m.plays_ball ? 4 : 0), 1);
  Put(out, Quantize(m.ball_in_team_m.x(), kPositionStepM, kPositionX) + kPositionX, 2);
  Put(out, Quantize(m.ball_in_team_m.y(), kPositionStepM, kPositionY) + kPositionY, 2);
  Put(out, std::clamp(static_cast<int>(std::lround(m.ball_age_s / kAgeStepS)), 0, kBase - 1), 1);
  int sum = 0;
  for (char c : out) sum += Value(c);
  Put(out, sum % kBase, 1);
  return out;
}

std::optional<TeamMessage> DecodeTeamMessage(std::string_view text) {
  if (text.size() != kTeamMessageLength) return std::nullopt;
  int v[kTeamMessageLength];
  int sum = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    v[i] = Value(text[i]);
    if (v[i] < 0) return std::nullopt;
    if (i + 1 < text.size()) sum += v[i];
  }
  if (sum % kBase != v[kTeamMessageLength - 1]) return std::nullopt;
  const auto two = [&](std::size_t i) { return v[i] * kBase + v[i + 1]; };
  TeamMessage m;
  m.unum = v[0] + 1;
  const int x = two(1) - kPositionX, y = two(3) - kPositionY, bx = two(7) - kPositionX, by = two(9) - kPositionY;
  if (m.unum > kTeamSize || v[6] > 7 || std::abs(x) > kPositionX || std::abs(y) > kPositionY || std::abs(bx) > kPositionX ||
      std::abs(by) > kPositionY) {
    return std::nullopt;
  }
  m.position_in_team_m = kPositionStepM * Eigen::Vector2d(x, y);
  m.heading_in_team_rad = NormalizeAngle(kTwoPi * v[5] / kBase);
  m.fallen = (v[6] & 1) != 0;
  m.ball_known = (v[6] & 2) != 0;
  m.plays_ball = (v[6] & 4) != 0;
  m.ball_in_team_m = kPositionStepM * Eigen::Vector2d(bx, by);
  m.ball_age_s = kAgeStepS * v[11];
  return m;
}

bool SpeaksThisCycle(int unum, double server_time_s) {
  const long cycle = std::lround(server_time_s / kCycleSeconds);
  return cycle % 2 == 0 && (cycle / 2) % kTeamSize == unum - 1;
}

}  // namespace nomo::strategy
