#pragma once
// What team-mates tell each other with `say` (the competition's only channel: no bus, nothing outside
// the server): the speaker's uniform number, its position and heading in the team frame, whether it
// is down, and the ball as it believes it (position and age). 13 characters, well within the
// server's 20, of the 88 its S-expression parser carries whole in a say ('!', '#'-'&', '*'-'~' but '\'
// and ';': a double or a single quote starts a string or a quote there and cuts the message, though the say
// effector allows them); a last character checks the others, so a foreign or garbled message is
// refused, never half-believed.
//
// Who speaks: a listener hears at most one message of its team every two cycles (reference, say and
// hear), so the team takes turns: number u speaks in the even cycles c with (c / 2) mod 11 = u - 1.

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace nomo::strategy {

struct TeamMessage {
  int unum = 1;
  Eigen::Vector2d position_in_team_m = Eigen::Vector2d::Zero();  // within +-16 x +-11 m, 1 cm steps
  double heading_in_team_rad = 0.0;                              // 88 steps of a turn (4.1 deg)
  bool fallen = false;
  bool plays_ball = false;  // it holds the team's ball role
  bool ball_known = false;
  Eigen::Vector2d ball_in_team_m = Eigen::Vector2d::Zero();
  double ball_age_s = 0.0;  // 0-8.7 s in 0.1 s steps (older: 8.7)
};

inline constexpr std::size_t kTeamMessageLength = 13;

// Always kTeamMessageLength characters of the allowed set; values beyond the ranges are clamped.
std::string EncodeTeamMessage(const TeamMessage& m);
// nullopt for anything that is not such a message (length, characters, a value out of range, the check).
std::optional<TeamMessage> DecodeTeamMessage(std::string_view text);
// Whether number `unum` has the turn in the cycle of `server_time_s`.
bool SpeaksThisCycle(int unum, double server_time_s);

}  // namespace nomo::strategy
