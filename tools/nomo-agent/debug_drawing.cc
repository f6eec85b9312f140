#include "nomo-agent/debug_drawing.h"

#include <cmath>

#include <boost/asio.hpp>

#include "nomo/simserver_client/roboviz_draw.h"

namespace nomo::agent_tool {

namespace rv = wire::roboviz;

namespace {

struct ToWorld {
  bool flip = false;  // the right team's frame is the world's turned half a turn
  Eigen::Vector3d operator()(const Eigen::Vector2d& p, double z = 0.0) const {
    return flip ? Eigen::Vector3d(-p.x(), -p.y(), z) : Eigen::Vector3d(p.x(), p.y(), z);
  }
};

rv::Shape Make(rv::ShapeKind kind, std::vector<Eigen::Vector3d> points, rv::Rgba color, const std::string& set, double size = 1.0,
               double thickness = 2.0) {
  rv::Shape s;
  s.kind = kind;
  s.points_m = std::move(points);
  s.color = color;
  s.set = set;
  s.size = size;
  s.thickness = thickness;
  return s;
}

}  // namespace

void DebugDrawing(const agent::Agent& agent, const std::string& team, std::string& out) {
  out.clear();
  const WorldState& w = agent.world();
  if (w.unum <= 0) return;  // before the server said who and which side we are: no frame to draw in
  const ToWorld world{w.side == Side::kRight};
  const std::string prefix = team + "." + std::to_string(w.unum) + ".";
  const rv::Rgba mine = w.side == Side::kLeft ? rv::Rgba{80, 150, 255, 255} : rv::Rgba{255, 110, 100, 255};
  const rv::Rgba yellow{255, 230, 0, 255}, orange{255, 150, 0, 255}, cyan{0, 230, 230, 255}, magenta{240, 60, 240, 255};

  const Pose2& me = w.self.pose_in_team;
  const Eigen::Vector3d self = world(me.translation(), 0.0);
  const double heading = me.heading() + (world.flip ? M_PI : 0.0);
  const Eigen::Vector3d nose = self + 0.4 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
  rv::AppendEncoded(out, Make(rv::ShapeKind::kCircle, {self}, mine, prefix + "pose", 0.25, 2.0));
  rv::AppendEncoded(out, Make(rv::ShapeKind::kLine, {self, nose}, mine, prefix + "pose", 1.0, 3.0));
  rv::Shape role = Make(rv::ShapeKind::kAnnotation, {world(me.translation(), 0.9)}, mine, prefix + "pose");
  role.text = (agent.role().empty() ? std::string("-") : agent.role()) + (w.self.lost ? " (lost)" : "");
  rv::AppendEncoded(out, role);

  if (w.ball.known) {
    rv::AppendEncoded(out, Make(rv::ShapeKind::kSphere, {world(w.ball.position_in_team_m, 0.042)}, orange, prefix + "ball", 0.06));
  }
  const Intent& in = agent.intent();
  if (in.kind == Intent::Kind::kGoTo) {
    const Eigen::Vector3d target = world(in.target_in_team.translation(), 0.0);
    rv::AppendEncoded(out, Make(rv::ShapeKind::kLine, {self, target}, yellow, prefix + "target", 1.0, 1.0));
    rv::AppendEncoded(out, Make(rv::ShapeKind::kCircle, {target}, yellow, prefix + "target", 0.15, 2.0));
  } else if ((in.kind == Intent::Kind::kDribble || in.kind == Intent::Kind::kKick) && w.ball.known) {
    const Eigen::Vector3d from = world(w.ball.position_in_team_m, 0.0), to = world(in.ball_target_in_team_m, 0.0);
    rv::AppendEncoded(out, Make(rv::ShapeKind::kLine, {from, to}, magenta, prefix + "target", 1.0, 2.0));
    rv::AppendEncoded(out, Make(rv::ShapeKind::kCircle, {to}, magenta, prefix + "target", 0.2, 2.0));
  }
  const auto& path = agent.skills().path().waypoints;
  for (std::size_t i = 1; i < path.size(); ++i) {
    rv::AppendEncoded(out, Make(rv::ShapeKind::kLine, {world(path[i - 1], 0.02), world(path[i], 0.02)}, cyan, prefix + "path", 1.0, 2.0));
  }
  rv::AppendEncoded(out, rv::BufferSwap{team + "." + std::to_string(w.unum) + "."});
}

struct DrawSender::Impl {
  boost::asio::io_context io;
  boost::asio::ip::udp::socket socket{io};
  boost::asio::ip::udp::endpoint to;
};

DrawSender::DrawSender(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DrawSender::~DrawSender() = default;

Result<std::unique_ptr<DrawSender>> DrawSender::Open(const std::string& host_port) {
  const std::size_t colon = host_port.rfind(':');
  if (colon == std::string::npos || colon == 0) return Error{"--draw " + host_port + ": expected HOST:PORT"};
  int port = 0;
  try {
    std::size_t used = 0;
    port = std::stoi(host_port.substr(colon + 1), &used);
    if (used != host_port.size() - colon - 1 || port <= 0 || port > 65535) throw std::out_of_range("port");
  } catch (...) {
    return Error{"--draw " + host_port + ": the port is not a number in 1-65535"};
  }
  auto impl = std::make_unique<Impl>();
  boost::system::error_code ec;
  boost::asio::ip::udp::resolver resolver(impl->io);
  const auto results = resolver.resolve(boost::asio::ip::udp::v4(), host_port.substr(0, colon), std::to_string(port), ec);
  if (ec || results.empty()) return Error{"--draw " + host_port + ": " + (ec ? ec.message() : std::string("no address"))};
  impl->to = *results.begin();
  impl->socket.open(boost::asio::ip::udp::v4(), ec);
  if (!ec) impl->socket.non_blocking(true, ec);
  if (ec) return Error{"--draw " + host_port + ": " + ec.message()};
  return std::unique_ptr<DrawSender>(new DrawSender(std::move(impl)));
}

void DrawSender::Send(const std::string& datagram) {
  if (datagram.empty()) return;
  boost::system::error_code ec;  // nobody listening, a full buffer: the drawing is lost, the game goes on
  impl_->socket.send_to(boost::asio::buffer(datagram), impl_->to, 0, ec);
}

}  // namespace nomo::agent_tool
