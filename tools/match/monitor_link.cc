#include "match/monitor_link.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>

namespace nomo::match {

int FreePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) return 0;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  int port = 0;
  if (bind(s, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 && getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  close(s);
  return port;
}

Result<std::unique_ptr<MonitorLink>> MonitorLink::Connect(const std::string& host, int port, const std::string& log_file,
                                                          int attempts) {
  wire::ConnectOptions mo;
  mo.host = host;
  mo.port = port;
  mo.attempts = attempts;
  auto connection = wire::TcpConnection::Connect(mo);
  if (!connection) return Error{"no monitor port: " + connection.error().message};
  return std::unique_ptr<MonitorLink>(new MonitorLink(std::move(connection).value(), log_file));
}

bool MonitorLink::Poll(int timeout_ms) {
  const wire::Received r = connection_->Receive(std::chrono::milliseconds(timeout_ms));
  if (r.status == wire::ReceiveStatus::kMessage) {
    log_ << r.payload << '\n';
    ++messages_;
    if (auto st = scene_.Apply(r.payload); !st) {
      ++bad_;
      last_error_ = st.error().message;
    }
    if (scene_.needs_full_state()) Send(wire::trainer::RequestFullState());
    return true;
  }
  return r.status == wire::ReceiveStatus::kTimeout;
}

bool MonitorLink::Send(const std::string& command) { return static_cast<bool>(connection_->Send(command)); }

}  // namespace nomo::match
