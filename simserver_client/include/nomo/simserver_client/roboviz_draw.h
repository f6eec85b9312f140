#pragma once
// RoboViz's programmable drawing protocol (UDP datagrams to port 32769 by default): an agent's debug
// drawings, in world coordinates (metres, x towards the right team's goal). Each datagram holds one or
// more commands back to back:
//   shapes      [1][k] ... [set name NUL]   k: 0 circle (x y radius thickness rgb), 1 line (x1 y1 z1 x2
//               y2 z2 thickness rgb), 2 point (x y z size rgb), 3 sphere (x y z radius rgb), 4 polygon
//               ([n] rgba, n x (x y z))
//   annotation  [2][0] x y z rgb [text NUL] [set name NUL]
//   buffer swap [0][0] [set name NUL]   shows what was drawn into every set whose name starts with it
//               (an empty name: all sets) since that set's last swap
// Every number is six ASCII characters (printf "%6f" cut to six: "-12.34", "0.1000"), colours are bytes.
// A viewer keeps a set's shapes until the set is swapped again.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "nomo/core/error.h"

namespace nomo::wire::roboviz {

inline constexpr int kDefaultPort = 32769;

enum class ShapeKind : std::uint8_t { kCircle = 0, kLine = 1, kPoint = 2, kSphere = 3, kPolygon = 4, kAnnotation = 5 };

struct Rgba {
  std::uint8_t r = 255, g = 255, b = 255, a = 255;
};

struct Shape {
  ShapeKind kind = ShapeKind::kPoint;
  std::vector<Eigen::Vector3d> points_m;  // circle: its centre (z = 0); line: both ends; polygon: corners
  double size = 1.0;       // circle and sphere: radius (m); point: size (pixels)
  double thickness = 1.0;  // circle and line: width (pixels)
  Rgba color;
  std::string text;  // annotation
  std::string set;
};

struct BufferSwap {
  std::string set;  // a prefix of set names; empty: every set
};

using Command = std::variant<Shape, BufferSwap>;

// The bytes of one command, appended to `out` (a sender builds a datagram in one buffer) or returned;
// numbers outside what six characters can hold are clamped.
void AppendEncoded(std::string& out, const Shape& shape);
void AppendEncoded(std::string& out, const BufferSwap& swap);
std::string Encode(const Shape& shape);
std::string Encode(const BufferSwap& swap);

// The commands of one datagram. A command that cannot be read ends the datagram: the commands before it
// come back with the error ("byte 31: line cut short"), so a viewer still draws them.
struct Decoded {
  std::vector<Command> commands;
  std::string error;  // empty when the whole datagram was read
};
Decoded Decode(std::string_view datagram);

}  // namespace nomo::wire::roboviz
