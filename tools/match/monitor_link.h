#pragma once
// The monitor/trainer connection of a match tool: every message goes to a monitor log (one a line,
// replayable) and into a MonitorScene, and a full state is asked for whenever the scene needs one.
// Also a free local port for a server the tool starts.

#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "nomo/core/error.h"
#include "nomo/core/game_state.h"
#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/tcp_connection.h"

namespace nomo::match {

// A TCP port on 127.0.0.1 that was free a moment ago (bound to 0 and read back; the small race is
// acceptable for a local tool). 0 when none could be had.
int FreePort();

class MonitorLink {
 public:
  // Connects (retrying `attempts` times while the server starts); the error says why not.
  static Result<std::unique_ptr<MonitorLink>> Connect(const std::string& host, int port, const std::string& log_file,
                                                      int attempts = 40);

  // Waits up to `timeout_ms` for a message; false when the connection is gone. A message the scene
  // cannot read is counted (bad_messages) and its error kept (last_error).
  bool Poll(int timeout_ms);
  // True when the message is on its way.
  bool Send(const std::string& command);
  bool OnField(Side side, int unum) const { return scene_.Truth().Find(side, unum) != nullptr; }
  const wire::MonitorScene& scene() const { return scene_; }
  std::int64_t messages() const { return messages_; }
  std::int64_t bad_messages() const { return bad_; }
  const std::string& last_error() const { return last_error_; }

 private:
  MonitorLink(std::unique_ptr<wire::TcpConnection> connection, const std::string& log_file)
      : connection_(std::move(connection)), log_(log_file) {}

  std::unique_ptr<wire::TcpConnection> connection_;
  std::ofstream log_;
  wire::MonitorScene scene_;
  std::int64_t messages_ = 0, bad_ = 0;
  std::string last_error_;
};

}  // namespace nomo::match
