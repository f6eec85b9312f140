#pragma once
// Replays a recorded trace (one message per line, as in ../shared/traces/) through the MessageChannel
// interface, so an agent or a test runs offline. What is sent is recorded for inspection.

#include <memory>
#include <string>
#include <vector>

#include "nomo/simserver_client/channel.h"

namespace nomo::wire {

class ReplayChannel final : public MessageChannel {
 public:
  static Result<std::unique_ptr<ReplayChannel>> FromFile(const std::string& path);
  explicit ReplayChannel(std::vector<std::string> messages) : messages_(std::move(messages)) {}

  // The next recorded message at once; kClosed after the last one.
  Received Receive(std::chrono::milliseconds timeout) override;
  Status Send(std::string_view payload) override;
  bool is_open() const override { return open_; }
  void Close() override { open_ = false; }

  const std::vector<std::string>& sent() const { return sent_; }
  std::size_t size() const { return messages_.size(); }

 private:
  std::vector<std::string> messages_;
  std::size_t next_ = 0;
  std::vector<std::string> sent_;
  bool open_ = true;
};

}  // namespace nomo::wire
