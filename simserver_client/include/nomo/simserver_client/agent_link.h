#pragma once
// The agent's side of a server connection: perceptions in, actions out, over any MessageChannel
// (live TCP or replay). In sync mode every reply ends with (syn), so the server can step; in real-time
// mode the server steps on its own at 50 Hz and (syn) is left out.

#include <chrono>
#include <memory>
#include <string>

#include "nomo/core/action.h"
#include "nomo/core/perception.h"
#include "nomo/core/robot_model.h"
#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/channel.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::wire {

enum class ServerMode { kRealTime, kSync };

class AgentLink {
 public:
  AgentLink(std::unique_ptr<MessageChannel> channel, RobotModel model, ServerMode mode);

  // The server's connection life cycle (reference 4a): sends (scene ...) alone at once (a late scene
  // freezes a sync-mode server), waits up to `timeout` for the first perception, and sends
  // (init ...) in the reply to it ((syn) appended in sync mode). rcssserver3d ignores an init that
  // arrives before the robot exists, and that includes an init in the scene's own message: the robot
  // and its init effector are only built in the next physics update. The first perception is
  // consumed here; the agent's cycles start with the next one.
  Status CreateRobot(int unum, const std::string& team_name, std::chrono::milliseconds timeout);
  // CreateRobot's two sends, for a caller that drives the server between them (a test stepping the
  // server cycle by cycle in its own thread): the scene alone, then the init and (syn) in reply to the
  // first perception.
  Status SendScene();
  Status SendInit(int unum, const std::string& team_name);

  // What the next receive brought, as a value a caller can switch on.
  enum class Event { kPerception, kBadMessage, kTimeout, kClosed, kError };
  struct Received {
    Event event = Event::kError;
    const Perception* perception = nullptr;  // kPerception: valid until the next receive
    std::string error;                       // what happened otherwise
  };
  Received Receive(std::chrono::milliseconds timeout);
  // Receive for callers that only want a perception: any other event is an error.
  Result<const Perception*> ReceivePerception(std::chrono::milliseconds timeout);

  // Encodes and sends this cycle's actions; in sync mode (syn) is appended last, always.
  Status SendActions(const Actions& actions);

  MessageChannel& channel() { return *channel_; }
  const RobotModel& model() const { return model_; }
  ServerMode mode() const { return mode_; }

 private:
  std::unique_ptr<MessageChannel> channel_;
  RobotModel model_;
  ServerMode mode_;
  PerceptionDecoder decoder_;
  Perception perception_;
  std::string out_;
};

}  // namespace nomo::wire
