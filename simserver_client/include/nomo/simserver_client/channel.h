#pragma once
// A message channel to a simulation server: the live TCP connection and the offline replay of a
// recorded trace share this interface, so an agent or a test runs the same code on both.

#include <chrono>
#include <string>
#include <string_view>

#include "nomo/core/error.h"

namespace nomo::wire {

enum class ReceiveStatus { kMessage, kTimeout, kClosed, kError };

struct Received {
  ReceiveStatus status = ReceiveStatus::kError;
  std::string_view payload;  // valid until the next Receive (kMessage only)
  std::string error;         // what happened (kClosed, kError, kTimeout)
};

class MessageChannel {
 public:
  virtual ~MessageChannel() = default;
  // Waits up to `timeout` for the next whole message; a zero timeout takes one that has arrived.
  virtual Received Receive(std::chrono::milliseconds timeout) = 0;
  // Sends one message (the channel adds the framing).
  virtual Status Send(std::string_view payload) = 0;
  virtual bool is_open() const = 0;
  virtual void Close() = 0;
};

}  // namespace nomo::wire
