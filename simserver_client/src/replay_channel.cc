#include "nomo/simserver_client/replay_channel.h"

#include <fstream>

namespace nomo::wire {

Result<std::unique_ptr<ReplayChannel>> ReplayChannel::FromFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open trace"};
  std::vector<std::string> messages;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) messages.push_back(std::move(line));
  }
  if (in.bad()) return Error{path + ": read error"};
  return std::make_unique<ReplayChannel>(std::move(messages));
}

Received ReplayChannel::Receive(std::chrono::milliseconds) {
  Received r;
  if (!open_ || next_ >= messages_.size()) {
    r.status = ReceiveStatus::kClosed;
    r.error = "replay: end of trace after " + std::to_string(messages_.size()) + " messages";
    return r;
  }
  r.status = ReceiveStatus::kMessage;
  r.payload = messages_[next_++];
  return r;
}

Status ReplayChannel::Send(std::string_view payload) {
  if (!open_) return Error{"replay: send on a closed channel"};
  sent_.emplace_back(payload);
  return Ok{};
}

}  // namespace nomo::wire
