#include "nomo/simserver_client/agent_link.h"

#include <algorithm>
#include <cstdlib>
#include <string_view>

namespace nomo::wire {
namespace {

// The wire text round the byte a decoder's error names ("byte N: ..."), for the log.
std::string Excerpt(std::string_view payload, const std::string& error) {
  constexpr std::size_t kBefore = 60, kLength = 160;
  std::size_t at = 0;
  if (const auto b = error.find("byte "); b != std::string::npos) {
    at = static_cast<std::size_t>(std::strtoull(error.c_str() + b + 5, nullptr, 10));
  }
  const std::size_t from = std::min(payload.size(), at > kBefore ? at - kBefore : 0);
  std::string out(payload.substr(from, kLength));
  for (char& c : out) {
    if (c == '"' || static_cast<unsigned char>(c) < 0x20) c = '?';
  }
  return out;
}

}  // namespace

AgentLink::AgentLink(std::unique_ptr<MessageChannel> channel, RobotModel model, ServerMode mode)
    : channel_(std::move(channel)), model_(std::move(model)), mode_(mode) {
  out_.reserve(1024);
}

Status AgentLink::SendScene() {
  Actions scene;
  scene.scene = SceneRequest{model_.scene, model_.type};
  // No (syn) here: the server ignores a syn sent before the robot exists.
  out_.clear();
  if (auto s = EncodeActions(scene, model_, out_); !s) return s;
  return channel_->Send(out_);
}

Status AgentLink::SendInit(int unum, const std::string& team_name) {
  Actions init;
  init.init = InitRequest{unum, team_name};
  return SendActions(init);
}

Status AgentLink::CreateRobot(int unum, const std::string& team_name, std::chrono::milliseconds timeout) {
  if (auto s = SendScene(); !s) return s;
  // Nothing is sent before the robot exists, so the first perception says it does.
  if (auto p = ReceivePerception(timeout); !p) {
    return Error{"no first perception after (scene ...): " + p.error().message};
  }
  return SendInit(unum, team_name);
}

AgentLink::Received AgentLink::Receive(std::chrono::milliseconds timeout) {
  const wire::Received r = channel_->Receive(timeout);
  switch (r.status) {
    case ReceiveStatus::kMessage:
      break;
    case ReceiveStatus::kTimeout:
      return {Event::kTimeout, nullptr, r.error};
    case ReceiveStatus::kClosed:
      return {Event::kClosed, nullptr, r.error};
    case ReceiveStatus::kError:
      return {Event::kError, nullptr, r.error};
  }
  if (auto s = decoder_.Decode(r.payload, perception_); !s) {
    return {Event::kBadMessage, nullptr, "perception: " + s.error().message + " in \"" + Excerpt(r.payload, s.error().message) + "\""};
  }
  return {Event::kPerception, &perception_, {}};
}

Result<const Perception*> AgentLink::ReceivePerception(std::chrono::milliseconds timeout) {
  Received r = Receive(timeout);
  if (r.event != Event::kPerception) return Error{std::move(r.error)};
  return r.perception;
}

Status AgentLink::SendActions(const Actions& actions) {
  out_.clear();
  if (mode_ == ServerMode::kSync && !actions.syn) {
    Actions with_syn = actions;
    with_syn.syn = true;
    if (auto s = EncodeActions(with_syn, model_, out_); !s) return s;
  } else {
    if (auto s = EncodeActions(actions, model_, out_); !s) return s;
  }
  return channel_->Send(out_);
}

}  // namespace nomo::wire
