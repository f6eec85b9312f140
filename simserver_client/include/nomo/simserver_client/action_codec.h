#pragma once
// Agent actions both ways: the agent encodes its Actions for the server; the embedded simulator
// decodes what agents send, tolerantly like rcssserver3d but with warnings instead of silence
// (reference section 4a, "Effectors" and "Malformed input summary").

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nomo/core/action.h"
#include "nomo/core/error.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver_client/sexp.h"

namespace nomo::wire {

inline constexpr std::size_t kMaxSayLength = 20;

// A say message is one token of printable ASCII (0x21-0x7e) without parentheses, at most 20 chars.
Status ValidateSayMessage(std::string_view message);
// Team names are single tokens too; the server takes any atom. We keep them short and printable.
Status ValidateTeamName(std::string_view name);

// Appends the wire form of `actions`. Joint velocities are clamped to `model`'s max speed per joint;
// a joint the model does not have, a non-finite velocity, or an invalid say/team name is an error and
// nothing is appended. The output is always balanced and `(syn)`, if requested, is last.
Status EncodeActions(const Actions& actions, const RobotModel& model, std::string& out);

struct DecodedActions {
  Actions actions;
  std::vector<std::string> warnings;  // each names the byte offset and what was ignored
  std::optional<ParseError> parse_error;  // predicates before it were still decoded
};

class ActionDecoder {
 public:
  explicit ActionDecoder(SexpLimits limits = {}) : parser_(limits) {}
  // Decodes an agent message. Never fails as a whole: bad parts are skipped with a warning.
  // A later command for the same joint wins, as on the real server.
  void Decode(std::string_view message, DecodedActions& out);

 private:
  SexpParser parser_;
};

}  // namespace nomo::wire
