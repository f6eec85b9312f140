#pragma once
// The RoboViz drawings that agents send (UDP, roboviz_draw.h), kept the way RoboViz keeps them: shapes
// go into their set's back buffer, a buffer swap shows them; every swap makes a new version for the
// browser. Bounded so that a runaway sender cannot take the viewer's memory.

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nomo/simserver_client/roboviz_draw.h"

namespace nomo::view {

class DrawingBoard {
 public:
  static constexpr std::size_t kMaxSets = 512;
  static constexpr std::size_t kMaxShapesPerSet = 4096;
  static constexpr std::size_t kMaxShapes = 65536;     // in all sets' back buffers together
  static constexpr std::size_t kMaxTextBytes = 256;    // an annotation's text, a set's name (longer: cut)

  // One datagram; its reading error, if any, is counted and kept.
  void Receive(std::string_view datagram);

  std::int64_t version() const;
  std::int64_t datagrams() const;
  std::int64_t bad_datagrams() const;
  std::string last_error() const;
  // {"version", "sets": {name: [shape, ...]}}: what the last swap of each set showed. A shape:
  // {"k": "line", "p": [[x, y, z], ...], "s": size, "w": thickness, "c": [r, g, b, a], "text"}.
  nlohmann::json Shown() const;

 private:
  struct Set {
    std::vector<wire::roboviz::Shape> back, shown;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Set> sets_;
  std::int64_t version_ = 0, datagrams_ = 0, bad_ = 0, dropped_ = 0;
  std::size_t back_shapes_ = 0;  // shapes waiting in back buffers
  std::string last_error_;
};

// Receives datagrams on host:port (UDP) into `board` until `stop`; false with a message on stderr when
// the port cannot be bound.
bool ReceiveDrawings(const std::string& host, int port, DrawingBoard& board, const std::atomic<bool>& stop);

}  // namespace nomo::view
