#pragma once
// Where the viewer's frames come from: a file read in the background (our monitor log, the real
// server's sparkmonitor.log, a tactics-lab log), or a live monitor stream. Each fills a FrameStore and
// says where and why it stopped when the input was cut short or malformed; what was read stays shown.

#include <atomic>
#include <cstdint>
#include <string>

#include "view/frames.h"

namespace nomo::view {

struct SourceOptions {
  double max_rate_hz = 25.0;      // frames kept per second of game time (a log at 50 Hz is thinned)
  double fallen_torso_m = 0.25;   // the match record's fallen height
};

// Which frames of a stream to keep: every play-mode, score or half change, the first of every
// 1/max_rate_hz of game time, and while the clock stands (before kick-off, set pieces) every fifth.
class FrameSampler {
 public:
  explicit FrameSampler(double max_rate_hz) : min_dt_s_(max_rate_hz > 0 ? 1.0 / max_rate_hz : 0.0) {}
  bool Keep(const Frame& f);
  static constexpr int kStandingClockEvery = 5;  // frames while the clock stands: one in this many

 private:
  double min_dt_s_;
  bool first_ = true;
  double last_t_s_ = 0.0;
  std::string last_mode_;
  std::array<int, 2> last_score_{0, 0};
  int last_half_ = 0;
  int skipped_ = 0;
};

// Reads `path` to its end (or until `stop`), then marks the store finished. A file that is neither
// log kind, a line that is not a message, a cut-short last line: the store says "line N: why".
void ReadLogFile(const std::string& path, FrameStore& store, const SourceOptions& options, const std::atomic<bool>& stop);

// Follows the monitor stream at host:port until it ends or `stop`; every message is also appended to
// `record_file` when given (a monitor log, replayable by `open`).
void FollowMonitor(const std::string& host, int port, const std::string& record_file, FrameStore& store,
                   const SourceOptions& options, const std::atomic<bool>& stop);

}  // namespace nomo::view
