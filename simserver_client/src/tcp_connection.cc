#include "nomo/simserver_client/tcp_connection.h"

#include <algorithm>
#include <array>
#include <thread>

#include <boost/asio.hpp>

namespace nomo::wire {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

struct TcpConnection::Impl {
  asio::io_context io;
  tcp::socket socket{io};
  std::array<char, 64 * 1024> read_buffer{};
};

namespace {

// Runs the io_context until `done` or the timeout; cancels the pending operation on timeout and
// waits for its handler, so no handler outlives the call.
bool RunWithTimeout(asio::io_context& io, tcp::socket& socket, const bool& done, std::chrono::milliseconds timeout) {
  io.restart();
  io.run_for(timeout);
  if (done) return true;
  boost::system::error_code ignored;
  socket.cancel(ignored);
  io.restart();
  io.run();
  return false;
}

}  // namespace

TcpConnection::TcpConnection(std::unique_ptr<Impl> impl, std::string peer, std::size_t max_frame_bytes)
    : impl_(std::move(impl)), peer_(std::move(peer)), reader_(max_frame_bytes) {}

TcpConnection::~TcpConnection() { Close(); }

Result<std::unique_ptr<TcpConnection>> TcpConnection::Connect(const ConnectOptions& options) {
  const std::string peer = options.host + ":" + std::to_string(options.port);
  if (options.port <= 0 || options.port > 65535) return Error{peer + ": port must be 1-65535"};
  auto impl = std::make_unique<Impl>();
  boost::system::error_code ec;
  tcp::resolver resolver(impl->io);
  const auto endpoints = resolver.resolve(options.host, std::to_string(options.port), ec);
  if (ec) return Error{peer + ": cannot resolve host: " + ec.message()};

  std::chrono::milliseconds backoff = options.initial_backoff;
  std::string last_error = "no attempt made";
  for (int attempt = 1; attempt <= std::max(1, options.attempts); ++attempt) {
    bool done = false;
    boost::system::error_code connect_ec;
    asio::async_connect(impl->socket, endpoints, [&](const boost::system::error_code& e, const tcp::endpoint&) {
      connect_ec = e;
      done = true;
    });
    if (!RunWithTimeout(impl->io, impl->socket, done, options.attempt_timeout)) {
      last_error = "timed out after " + std::to_string(options.attempt_timeout.count()) + " ms";
    } else if (!connect_ec) {
      impl->socket.set_option(tcp::no_delay(true), ec);  // one small message per cycle: no Nagle delay
      return std::unique_ptr<TcpConnection>(new TcpConnection(std::move(impl), peer, options.max_frame_bytes));
    } else {
      last_error = connect_ec.message();
    }
    boost::system::error_code ignored;
    impl->socket.close(ignored);
    if (attempt < options.attempts) {
      std::this_thread::sleep_for(backoff);
      backoff = std::min(backoff * 2, options.max_backoff);
    }
  }
  return Error{peer + ": cannot connect after " + std::to_string(std::max(1, options.attempts)) +
               " attempt(s): " + last_error};
}

Received TcpConnection::Receive(std::chrono::milliseconds timeout) {
  Received r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool polled = false;  // a zero timeout still reads what has arrived
  while (true) {
    if (auto frame = reader_.Next()) {
      r.status = ReceiveStatus::kMessage;
      r.payload = *frame;
      return r;
    }
    if (reader_.error()) {
      r.status = ReceiveStatus::kError;
      r.error = peer_ + ": " + *reader_.error();
      Close();
      return r;
    }
    if (!is_open()) {
      r.status = ReceiveStatus::kClosed;
      r.error = peer_ + ": connection closed";
      return r;
    }
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 && polled) {
      r.status = ReceiveStatus::kTimeout;
      r.error = peer_ + ": no message within " + std::to_string(timeout.count()) + " ms";
      return r;
    }
    polled = true;
    left = std::max(left, std::chrono::milliseconds(1));
    bool done = false;
    boost::system::error_code read_ec;
    std::size_t n = 0;
    impl_->socket.async_read_some(asio::buffer(impl_->read_buffer),
                                  [&](const boost::system::error_code& e, std::size_t bytes) {
                                    read_ec = e;
                                    n = bytes;
                                    done = true;
                                  });
    if (!RunWithTimeout(impl_->io, impl_->socket, done, left)) continue;  // loop reports the timeout
    if (read_ec == asio::error::connection_reset) {
      Close();
      r.status = ReceiveStatus::kClosed;
      r.error = peer_ + ": connection reset by the server";
      return r;
    }
    if (read_ec == asio::error::eof) {
      Close();
      r.status = ReceiveStatus::kClosed;
      r.error = peer_ + ": server closed the connection" +
                (reader_.buffered_bytes() ? " in the middle of a frame" : std::string());
      return r;
    }
    if (read_ec) {
      Close();
      r.status = ReceiveStatus::kError;
      r.error = peer_ + ": read error: " + read_ec.message();
      return r;
    }
    reader_.Append(impl_->read_buffer.data(), n);
  }
}

Status TcpConnection::Send(std::string_view payload) {
  if (!is_open()) return Error{peer_ + ": send on a closed connection"};
  send_buffer_.clear();
  AppendFrame(payload, send_buffer_);
  boost::system::error_code ec;
  asio::write(impl_->socket, asio::buffer(send_buffer_), ec);
  if (ec) {
    Close();
    return Error{peer_ + ": send failed: " + ec.message()};
  }
  return Ok{};
}

bool TcpConnection::is_open() const { return impl_ && impl_->socket.is_open(); }

void TcpConnection::Close() {
  if (!impl_) return;
  boost::system::error_code ignored;
  impl_->socket.shutdown(tcp::socket::shutdown_both, ignored);
  impl_->socket.close(ignored);
}

}  // namespace nomo::wire
