#pragma once
// Test helpers: an AgentServer on free ports, run in its own thread, with its log kept for
// assertions; and a TCP connection to it as an agent or monitor.

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "nomo/simserver/agent_server.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace nomo::sim::testing {

class ServerThread {
 public:
  explicit ServerThread(AgentServerOptions options = {}) {
    options.port = 0;
    options.monitor_port = 0;
    options.config_dir = NOMO_CONFIG_DIR;
    auto server = AgentServer::Create(options, [this](LogLevel, const std::string& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      log_.push_back(m);
    });
    if (!server) {
      ADD_FAILURE() << server.error().message;
      return;
    }
    server_ = std::move(server).value();
    thread_ = std::thread([this] { server_->Run([this] { return stop_.load(); }); });
  }
  ~ServerThread() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int port() const { return server_->port(); }
  AgentServer& server() { return *server_; }
  std::vector<std::string> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  bool LogContains(const std::string& s) {
    for (const auto& l : log()) {
      if (l.find(s) != std::string::npos) return true;
    }
    return false;
  }

 private:
  std::unique_ptr<AgentServer> server_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::string> log_;
};

inline std::unique_ptr<wire::TcpConnection> Connect(int port) {
  wire::ConnectOptions o;
  o.port = port;
  auto c = wire::TcpConnection::Connect(o);
  if (!c) ADD_FAILURE() << c.error().message;
  return c ? std::move(c).value() : nullptr;
}

}  // namespace nomo::sim::testing
