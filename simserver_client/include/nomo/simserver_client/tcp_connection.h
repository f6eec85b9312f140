#pragma once
// Boost.Asio TCP client for the server's agent (3100) or monitor (3200) port, with the 4-byte
// length framing, connect retry with exponential backoff and per-call timeouts.

#include <chrono>
#include <memory>
#include <string>

#include "nomo/simserver_client/channel.h"
#include "nomo/simserver_client/framing.h"

namespace nomo::wire {

struct ConnectOptions {
  std::string host = "127.0.0.1";
  int port = 3100;
  int attempts = 10;                                      // total tries before giving up
  std::chrono::milliseconds attempt_timeout{1000};        // per try
  std::chrono::milliseconds initial_backoff{50};          // doubled after each refused try
  std::chrono::milliseconds max_backoff{1000};
  std::size_t max_frame_bytes = kDefaultMaxFrameBytes;
};

class TcpConnection final : public MessageChannel {
 public:
  // Connects or returns why not ("127.0.0.1:3100: connection refused after 10 attempts").
  static Result<std::unique_ptr<TcpConnection>> Connect(const ConnectOptions& options);
  ~TcpConnection() override;

  Received Receive(std::chrono::milliseconds timeout) override;
  Status Send(std::string_view payload) override;
  bool is_open() const override;
  void Close() override;
  const std::string& peer() const { return peer_; }

 private:
  struct Impl;
  explicit TcpConnection(std::unique_ptr<Impl> impl, std::string peer, std::size_t max_frame_bytes);
  std::unique_ptr<Impl> impl_;
  std::string peer_;
  FrameReader reader_;
  std::string send_buffer_;
};

}  // namespace nomo::wire
