#pragma once
// A monitor/trainer connection (port 3200): keeps the running scene from the stream and sends trainer
// commands over the same channel.

#include <chrono>
#include <memory>
#include <string_view>

#include "nomo/simserver_client/channel.h"
#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::wire {

class MonitorClient {
 public:
  explicit MonitorClient(std::unique_ptr<MessageChannel> channel) : channel_(std::move(channel)) {}

  // Receives and applies one monitor message. A partial update that no longer fits the tree triggers
  // a (reqfullstate) so the client recovers by itself.
  Status Poll(std::chrono::milliseconds timeout);
  Status SendTrainerCommand(std::string_view command) { return channel_->Send(command); }

  const MonitorScene& scene() const { return scene_; }
  MessageChannel& channel() { return *channel_; }

 private:
  std::unique_ptr<MessageChannel> channel_;
  MonitorScene scene_;
  bool requested_full_state_ = false;
};

}  // namespace nomo::wire
