#pragma once
// Perception messages both ways: the agent decodes what the server sends into a core Perception (SI
// units), and the embedded simulator formats a Perception exactly like rcssserver3d does (two
// decimals, the server's names, units and perceptor order). Reference section 4a.

#include <string>
#include <string_view>

#include "nomo/core/error.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver_client/sexp.h"

namespace nomo::wire {

class PerceptionDecoder {
 public:
  explicit PerceptionDecoder(SexpLimits limits = {}) : parser_(limits) {}

  // Decodes one message into `out`, reusing its storage. Perceptor order does not matter; unknown
  // perceptors are skipped and counted in out.unknown_perceptors. A malformed message gives an error
  // naming the byte offset and the perceptor; `out` is then unspecified but valid.
  Status Decode(std::string_view message, Perception& out);

 private:
  SexpParser parser_;
  Vision spare_vision_;
};

// Appends the message the real server would send for `perception` (robot of `model`'s type).
// Joints absent from perception.joint_angle_rad are printed as 0.00.
void FormatPerception(const Perception& perception, const RobotModel& model, std::string& out);

// Appends a number the way the server prints every perceptor float: std::fixed, precision 2.
void AppendFixed2(std::string& out, double value);

}  // namespace nomo::wire
