#pragma once
// nomo-agent --draw: what the agent believes and plans, as RoboViz drawings (one datagram a cycle):
// sets TEAM.UNUM.pose (believed pose, heading, role), .ball (believed ball), .target (where it walks,
// where it plays the ball) and .path (the planned path), then one buffer swap of TEAM.UNUM. World
// frame, as RoboViz and the monitor use it.

#include <memory>
#include <string>

#include "nomo/agent/agent.h"
#include "nomo/core/error.h"

namespace nomo::agent_tool {

// The datagram of this cycle's drawings, written into `out` (kept from cycle to cycle, so that it is
// not allocated anew); empty until the server has told the agent its number and side.
void DebugDrawing(const agent::Agent& agent, const std::string& team, std::string& out);

// A UDP sender to HOST:PORT; sending never blocks the cycle and a lost datagram is not an error.
class DrawSender {
 public:
  static Result<std::unique_ptr<DrawSender>> Open(const std::string& host_port);
  ~DrawSender();
  void Send(const std::string& datagram);

 private:
  struct Impl;
  explicit DrawSender(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::agent_tool
