#include "nomo/simserver/agent_server.h"

#include <poll.h>

#include <algorithm>
#include <array>
#include <list>
#include <thread>

#include <boost/asio.hpp>

#include "nomo/core/angles.h"
#include "nomo/core/field.h"
#include "nomo/core/rng.h"
#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/framing.h"
#include "nomo/simserver_client/perception_codec.h"

namespace nomo::sim {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kMaxPendingOutputBytes = 4u << 20;  // a client that stops reading is dropped
constexpr double kBeamNoiseXyM = 0.05;                    // BeamNoiseXY
constexpr double kBeamNoiseAngleDeg = 10.0;               // BeamNoiseAngle
constexpr double kAgentRadiusM = 0.4;                     // AgentRadius: torso height after beam and init
// Init position of the left team (naosoccersim.rb); y decreases by 1.2 m per uniform number.
constexpr double kInitXM = -14.2;
constexpr double kInitYM = 9.2;
constexpr double kInitStepYM = 1.2;

struct Connection {
  explicit Connection(tcp::socket s, std::size_t max_frame) : socket(std::move(s)), reader(max_frame) {}
  tcp::socket socket;
  wire::FrameReader reader;
  std::string peer;
  std::string pending_out;
  bool closed = false;

  std::optional<int> robot_id;
  std::optional<SceneRequest> pending_scene;
  std::optional<InitRequest> pending_init;
  std::optional<BeamRequest> pending_beam;
  std::optional<Side> side;
  int unum = 0;
  bool announce_uniform = false;

  int perceptions_sent = 0;
  bool synced = false;
  Clock::time_point waiting_since{};
  bool warned = false;
  std::string perception;  // built at the end of the last cycle, sent in this one
};

}  // namespace

struct AgentServer::Impl {
  explicit Impl(const AgentServerOptions& o) : options(o), sim(PhysicsConstants{}, o.physics_threads) {}
  AgentServerOptions options;
  LogSink log;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  Simulation sim;
  GameState game;
  std::array<std::optional<RobotModel>, kRobotTypeCount> models;
  std::list<Connection> connections;
  std::array<std::string, 2> team_names;  // Left, Right once known
  Rng rng{1};
  wire::ActionDecoder decoder;
  wire::DecodedActions decoded;
  std::array<char, 64 * 1024> buffer{};
  std::int64_t cycles = 0;
  Clock::time_point next_cycle = Clock::now();

  void Log(LogLevel level, const std::string& msg) {
    if (log) log(level, msg);
  }

  void Accept() {
    while (true) {
      boost::system::error_code ec;
      tcp::socket s(io);
      acceptor.accept(s, ec);
      if (ec) return;  // would_block: nobody waiting
      s.non_blocking(true, ec);
      s.set_option(tcp::no_delay(true), ec);
      Connection& c = connections.emplace_back(std::move(s), options.max_frame_bytes);
      const auto ep = c.socket.remote_endpoint(ec);
      c.peer = ec ? "agent" : ep.address().to_string() + ":" + std::to_string(ep.port());
      Log(LogLevel::kInfo, c.peer + ": connected");
    }
  }

  void Close(Connection& c, const std::string& why) {
    if (c.closed) return;
    c.closed = true;
    boost::system::error_code ec;
    c.socket.close(ec);
    if (c.robot_id) sim.RemoveRobot(*c.robot_id);  // removed at once: the next step no longer has it
    c.robot_id.reset();
    Log(LogLevel::kInfo, c.peer + ": " + why);
  }

  void Flush(Connection& c) {
    while (!c.closed && !c.pending_out.empty()) {
      boost::system::error_code ec;
      const std::size_t n = c.socket.write_some(asio::buffer(c.pending_out), ec);
      if (ec == asio::error::would_block || ec == asio::error::try_again) break;
      if (ec) {
        Close(c, "send failed (" + ec.message() + "); disconnected");
        return;
      }
      c.pending_out.erase(0, n);
    }
    if (c.pending_out.size() > kMaxPendingOutputBytes) Close(c, "not reading its perceptions; disconnected");
  }

  void Send(Connection& c, std::string_view payload) {
    wire::AppendFrame(payload, c.pending_out);
    Flush(c);
  }

  // Reads whatever is there and realises it. Returns true if anything arrived.
  bool Read(Connection& c) {
    bool any = false;
    while (!c.closed) {
      boost::system::error_code ec;
      const std::size_t n = c.socket.read_some(asio::buffer(buffer), ec);
      if (ec == asio::error::would_block || ec == asio::error::try_again) break;
      if (ec == asio::error::eof) {
        Close(c, "disconnected");
        break;
      }
      if (ec) {
        Close(c, "read error (" + ec.message() + "); disconnected");
        break;
      }
      any = true;
      c.reader.Append(buffer.data(), n);
      while (auto frame = c.reader.Next()) Realise(c, *frame);
      if (c.reader.error()) {
        Close(c, *c.reader.error() + "; connection closed");
        break;
      }
    }
    return any;
  }

  void Realise(Connection& c, std::string_view message) {
    decoder.Decode(message, decoded);
    for (const auto& w : decoded.warnings) Log(LogLevel::kWarning, c.peer + ": " + w);
    if (decoded.parse_error) {
      Log(LogLevel::kWarning, c.peer + ": " + decoded.parse_error->ToString() + " (rest of the message ignored)");
    }
    const Actions& a = decoded.actions;
    if (a.scene) {
      if (c.robot_id || c.pending_scene) {
        Log(LogLevel::kWarning, c.peer + ": second (scene ...) ignored: one robot per connection");
      } else {
        c.pending_scene = a.scene;
      }
    }
    if (a.init) c.pending_init = a.init;  // executed before the next step, after the scene
    if (a.beam) c.pending_beam = a.beam;
    if (SimRobot* robot = c.robot_id ? sim.Robot(*c.robot_id) : nullptr) {
      // Hinge velocities are written to ODE at once, as the real server's effectors do.
      for (std::size_t i = 0; i < kJointCount; ++i) {
        if (a.joint_velocity_rad_s.present[i]) robot->SetJointVelocity(static_cast<JointId>(i), a.joint_velocity_rad_s.value[i]);
      }
    }
    if (a.syn) c.synced = true;
  }

  bool NeedsSync(const Connection& c) const {
    // Deterministic lock-step: every agent that has received a perception is waited for. (The real
    // server does not wait during the first 4 perception cycles, which makes those timing-dependent.)
    return !c.closed && c.robot_id && c.perceptions_sent >= 1 && !c.synced;
  }

  void ReadAll() {
    Accept();
    for (auto& c : connections) Read(c);
    if (!options.sync_mode) return;
    const Clock::time_point start = Clock::now();
    for (auto& c : connections) c.waiting_since = start, c.warned = false;
    while (true) {
      std::vector<pollfd> fds;
      std::vector<Connection*> waiting;
      for (auto& c : connections) {
        if (NeedsSync(c)) {
          fds.push_back(pollfd{c.socket.native_handle(), POLLIN, 0});
          waiting.push_back(&c);
        }
      }
      if (waiting.empty()) return;
      fds.push_back(pollfd{acceptor.native_handle(), POLLIN, 0});
      const auto waited = Clock::now() - start;
      if (waited > 2 * options.sync_timeout) {
        for (Connection* c : waiting) Close(*c, "no (syn) within " + std::to_string(2 * options.sync_timeout.count()) + " ms; dropped");
        continue;
      }
      if (waited > options.sync_timeout) {
        for (Connection* c : waiting) {
          if (!c->warned) {
            c->warned = true;
            Log(LogLevel::kWarning, c->peer + ": no (syn) for " + std::to_string(options.sync_timeout.count()) +
                                        " ms; it will be dropped if it stays silent");
          }
        }
      }
      ::poll(fds.data(), fds.size(), 50);
      Accept();
      for (Connection* c : waiting) Read(*c);
    }
  }

  void SendPerceptions() {
    for (auto& c : connections) {
      if (c.closed || c.perception.empty()) continue;
      c.synced = false;
      Send(c, c.perception);
      c.perception.clear();
      ++c.perceptions_sent;
    }
  }

  int RobotsWithoutTeam() const {
    int n = 0;
    for (const auto& c : connections) n += (!c.closed && c.robot_id && !c.side) ? 1 : 0;
    return n;
  }

  bool UnumTaken(Side side, int unum) const {
    return std::any_of(connections.begin(), connections.end(),
                       [&](const Connection& o) { return !o.closed && o.side == side && o.unum == unum; });
  }

  void ExecuteInit(Connection& c, SimRobot& robot, const InitRequest& init) {
    int team = -1;
    for (int t = 0; t < 2; ++t) {
      if (team_names[static_cast<std::size_t>(t)] == init.team_name) team = t;
    }
    if (team < 0) {
      for (int t = 0; t < 2 && team < 0; ++t) {
        if (team_names[static_cast<std::size_t>(t)].empty()) {
          team_names[static_cast<std::size_t>(t)] = init.team_name;
          team = t;
        }
      }
    }
    if (team < 0) {
      Log(LogLevel::kError, c.peer + ": init refused: two teams play already (" + team_names[0] + ", " + team_names[1] + ")");
      return;
    }
    const Side side = team == 0 ? Side::kLeft : Side::kRight;
    int unum = init.unum;
    if (unum == 0) {
      for (int u = 1; u <= kMaxUniformNumber && unum == 0; ++u) {
        if (!UnumTaken(side, u)) unum = u;
      }
    }
    if (unum == 0 || UnumTaken(side, unum)) {
      Log(LogLevel::kError, c.peer + ": init refused: uniform number " + std::to_string(init.unum) + " of team " +
                                init.team_name + " is taken or the team is full");
      return;
    }
    c.side = side;
    c.unum = unum;
    c.announce_uniform = true;
    // The team's init position; orientation is kept.
    const Eigen::Vector2d team_xy(kInitXM, kInitYM - kInitStepYM * (unum - 1));
    const Eigen::Vector2d world_xy = side == Side::kLeft ? team_xy : Eigen::Vector2d(-team_xy.x(), team_xy.y());
    const Pose3 torso = robot.TorsoPose();
    robot.Place(Pose3(torso.rotation(), Eigen::Vector3d(world_xy.x(), world_xy.y(), kAgentRadiusM)));
    Log(LogLevel::kInfo, c.peer + ": is " + init.team_name + " (" + std::string(ToWireString(side)) + ") number " + std::to_string(unum));
  }

  void ExecuteBeam(Connection& c, SimRobot& robot, const BeamRequest& beam) {
    const PlayMode pm = game.play_mode;
    if (!c.side || (pm != PlayMode::kBeforeKickOff && pm != PlayMode::kGoalLeft && pm != PlayMode::kGoalRight)) {
      return;  // ignored, as on the real server
    }
    const double x = std::clamp(beam.x_m + rng.Uniform(-kBeamNoiseXyM, kBeamNoiseXyM), -15.0, 0.0);
    const double y = std::clamp(beam.y_m + rng.Uniform(-kBeamNoiseXyM, kBeamNoiseXyM), -10.0, 10.0);
    const double heading = beam.heading_rad + DegToRad(rng.Uniform(-kBeamNoiseAngleDeg, kBeamNoiseAngleDeg));
    const Eigen::Vector2d world_xy = TeamToWorld(*c.side, Eigen::Vector2d(x, y));
    // Heading 0 faces the opponent goal; the model's forward axis is +y, so rotate by -90 deg (left)
    // or +90 deg (right).
    const double yaw = heading + (*c.side == Side::kLeft ? -kPi / 2.0 : kPi / 2.0);
    robot.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(world_xy.x(), world_xy.y(), kAgentRadiusM)));
  }

  void PrePhysicsRequests() {
    bool created_this_cycle = false;
    for (auto& c : connections) {
      if (c.closed) continue;
      if (c.pending_scene && !created_this_cycle) {
        const int type = c.pending_scene->robot_type;
        if (!models[static_cast<std::size_t>(type)]) {
          Log(LogLevel::kError, c.peer + ": no model for robot type " + std::to_string(type));
        } else {
          // New robots appear in the air at distinct spots, so simultaneous connects cannot pile them
          // into one huge island (the real server hangs then). One robot per cycle.
          const double offset = 1.0 * RobotsWithoutTeam();
          SimRobot& r = sim.AddRobot(*models[static_cast<std::size_t>(type)], Eigen::Vector3d(offset, -1.0, 1.5));
          c.robot_id = r.id();
          created_this_cycle = true;
        }
        c.pending_scene.reset();
      }
      SimRobot* robot = c.robot_id ? sim.Robot(*c.robot_id) : nullptr;
      if (!robot) {
        if (c.pending_init && !c.pending_scene) {
          Log(LogLevel::kWarning, c.peer + ": (init ...) before (scene ...) ignored");
          c.pending_init.reset();
        }
        continue;
      }
      if (c.pending_init) {
        if (c.side) {
          Log(LogLevel::kWarning, c.peer + ": second (init ...) ignored: already registered");
        } else {
          ExecuteInit(c, *robot, *c.pending_init);
        }
        c.pending_init.reset();
      }
      if (c.pending_beam) {
        ExecuteBeam(c, *robot, *c.pending_beam);
        c.pending_beam.reset();
      }
    }
  }

  void BuildPerceptions() {
    for (auto& c : connections) {
      if (c.closed || !c.robot_id) continue;
      SimRobot* robot = sim.Robot(*c.robot_id);
      if (!robot) continue;
      Perception p;
      p.server_time_s = sim.clock().seconds();
      p.game = game;
      p.game.unum.reset();
      p.game.side.reset();
      if (c.announce_uniform) {
        p.game.unum = c.unum;
        p.game.side = c.side;
        c.announce_uniform = false;
      }
      robot->Sense(p);
      c.perception.clear();
      wire::FormatPerception(p, robot->model(), c.perception);
    }
  }

  bool AnyRobotOrScene() const {
    return std::any_of(connections.begin(), connections.end(),
                       [](const Connection& c) { return !c.closed && (c.robot_id || c.pending_scene); });
  }

  void RunCycle() {
    if (options.sync_mode) {
      // Unlike the real server, a sync-mode world without agents does not free-run at 100 % CPU: it
      // waits for the first robot, so server time (and every perception) is reproducible.
      Accept();
      for (auto& c : connections) Read(c);
      connections.remove_if([](const Connection& c) { return c.closed; });
      if (!AnyRobotOrScene()) {
        std::vector<pollfd> fds{pollfd{acceptor.native_handle(), POLLIN, 0}};
        for (auto& c : connections) fds.push_back(pollfd{c.socket.native_handle(), POLLIN, 0});
        ::poll(fds.data(), fds.size(), 20);
        return;
      }
    }
    ReadAll();
    SendPerceptions();
    PrePhysicsRequests();
    sim.Step();
    if (game.play_mode != PlayMode::kBeforeKickOff && game.play_mode != PlayMode::kGameOver) {
      game.game_time_s = std::round((game.game_time_s + kCycleSeconds) * 1e6) / 1e6;
    }
    BuildPerceptions();
    connections.remove_if([](const Connection& c) { return c.closed; });
    ++cycles;
    if (options.real_time) {
      next_cycle += std::chrono::microseconds(20000);
      const auto now = Clock::now();
      if (next_cycle > now) {
        std::this_thread::sleep_until(next_cycle);
      } else if (now - next_cycle > std::chrono::milliseconds(100)) {
        next_cycle = now;  // fell behind: drop time instead of catching up (setAdjustSpeed)
      }
    }
  }
};

AgentServer::AgentServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AgentServer::~AgentServer() = default;

Result<std::unique_ptr<AgentServer>> AgentServer::Create(const AgentServerOptions& options, LogSink log) {
  auto impl = std::make_unique<Impl>(options);
  impl->log = std::move(log);
  impl->rng.Seed(options.seed);
  for (int t = 0; t < kRobotTypeCount; ++t) {
    auto model = LoadRobotModel(options.config_dir, t);
    if (!model) return model.error();
    impl->models[static_cast<std::size_t>(t)] = std::move(model).value();
  }
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(options.host, ec);
  if (ec) return Error{"--host " + options.host + ": not an IP address"};
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options.port));
  impl->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl->acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(endpoint, ec);
  if (!ec) impl->acceptor.listen(64, ec);
  if (!ec) impl->acceptor.non_blocking(true, ec);
  if (ec) return Error{options.host + ":" + std::to_string(options.port) + ": cannot listen: " + ec.message()};
  return std::unique_ptr<AgentServer>(new AgentServer(std::move(impl)));
}

int AgentServer::port() const { return impl_->acceptor.local_endpoint().port(); }
void AgentServer::RunCycle() { impl_->RunCycle(); }
void AgentServer::Run(const std::function<bool()>& stop) {
  while (!stop()) impl_->RunCycle();
}
Simulation& AgentServer::simulation() { return impl_->sim; }
GameState& AgentServer::game() { return impl_->game; }
std::int64_t AgentServer::cycles() const { return impl_->cycles; }
std::size_t AgentServer::connection_count() const { return impl_->connections.size(); }
std::size_t AgentServer::agent_count() const {
  return static_cast<std::size_t>(std::count_if(impl_->connections.begin(), impl_->connections.end(),
                                                [](const Connection& c) { return !c.closed && c.robot_id; }));
}

}  // namespace nomo::sim
