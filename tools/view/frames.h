#pragma once
// What the viewer shows, one frame at a time: the game's header (time, half, play mode, score) and the
// world pose of every robot body and of the ball. A frame store holds a game's frames for the browser:
// a replay fills it from a file in the background, a live game from the monitor stream; readers get
// copies of ranges while it grows.

#include <array>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "nomo/simserver_client/monitor_scene.h"

namespace nomo::view {

// The body names a frame may hold, in the order of their index on the wire to the browser.
const std::vector<std::string>& PartNames();

struct PartPose {
  std::uint8_t part = 0;           // index into PartNames()
  std::array<float, 3> p_m{};      // position in the world frame
  std::array<float, 4> q{1, 0, 0, 0};  // orientation, w x y z
};

struct RobotFrame {
  int side = 0;  // 0 left, 1 right
  int unum = 0;
  int type = 0;
  bool fallen = false;
  std::vector<PartPose> parts;  // a 2D log: one, the torso at standing height with the heading
};

struct Frame {
  double t_s = 0.0;
  int half = 1;
  std::string mode;  // the server's play-mode name
  std::array<int, 2> score{0, 0};
  std::optional<std::array<float, 3>> ball_m;
  std::vector<RobotFrame> robots;
};

// A frame of the monitor scene as it stands; a torso centre below fallen_torso_m: fallen.
Frame FrameFromScene(const wire::MonitorScene& scene, double fallen_torso_m);

// The body shapes of robot types 0-4 from config_dir/robots; a type that cannot be loaded is null.
nlohmann::json BodyShapes(const std::string& config_dir);

// Compact JSON for the browser: {"t", "half", "mode", "score", "ball": [x,y,z] | null,
// "robots": [[side, unum, type, fallen, [[part, x, y, z, qw, qx, qy, qz], ...]], ...]}, positions to
// the millimetre, quaternions to 1e-4. Appended to `out` as text.
void AppendFrameJson(std::string& out, const Frame& f);
std::string FramesJson(const std::vector<Frame>& frames);  // [frame, ...]

class FrameStore {
 public:
  struct Status {
    std::string source;        // the file or the monitor address
    std::string kind = "3d";   // "3d" (monitor stream or log) or "2d" (tactics log)
    bool live = false;
    bool done = false;         // the file is read to its end, or the live stream has ended
    std::string stopped;       // why reading stopped before the end: "line 812: ..." (empty: it did not)
    std::array<std::string, 2> teams;
    double field_length_m = 30.0, field_width_m = 20.0, goal_width_m = 2.1;
    std::int64_t frames = 0;
    std::int64_t lines = 0;    // lines or messages read
    std::int64_t beliefs = 0;  // agent beliefs from a bus recording (0: none given)
    std::int64_t max_frames = 0;  // a live game keeps at most this many, the oldest dropped (0: all)
    std::int64_t first = 0;       // the index of the oldest frame kept
    // Each robot type's body shapes from config/robots (index = type): {part: ["box", x, y, z] |
    // ["sphere", r] | ["capsule", r, length]}, in the part's own frame, metres.
    nlohmann::json bodies = nlohmann::json::array();
  };

  explicit FrameStore(Status status) : status_(std::move(status)) {}

  void Append(Frame f);
  void SetTeams(const std::array<std::string, 2>& teams);
  void SetField(double length_m, double width_m, double goal_width_m);
  void SetLines(std::int64_t lines);
  void Finish(std::string stopped);  // stopped: empty when the source ended normally

  Status status() const;
  std::int64_t size() const;  // one past the newest frame's index
  // Frames [from, from + count) clipped to what is kept (indices count from the first frame ever).
  // `at`, when given, gets the index of the first frame returned.
  std::vector<Frame> Range(std::int64_t from, std::int64_t count, std::int64_t* at = nullptr) const;
  // Play-mode and score changes: [[frame, t, mode, left, right], ...] for the timeline.
  nlohmann::json Timeline() const;
  nlohmann::json StatusJson() const;

 private:
  mutable std::mutex mutex_;
  Status status_;
  std::deque<Frame> frames_;  // indices status_.first ..
  nlohmann::json timeline_ = nlohmann::json::array();
};

}  // namespace nomo::view
