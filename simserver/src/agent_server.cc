#include "nomo/simserver/agent_server.h"

#include <poll.h>

#include <algorithm>
#include <array>
#include <list>
#include <thread>
#include <variant>

#include <boost/asio.hpp>

#include "nomo/core/angles.h"
#include "nomo/core/field.h"
#include "nomo/core/rng.h"
#include "nomo/simserver/hearing.h"
#include "nomo/simserver/monitor_stream.h"
#include "nomo/simserver/referee.h"
#include "nomo/simserver/vision.h"
#include "nomo/simserver_client/action_codec.h"
#include "nomo/simserver_client/framing.h"
#include "nomo/simserver_client/perception_codec.h"
#include "nomo/simserver_client/trainer_command.h"

namespace nomo::sim {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kMaxPendingOutputBytes = 4u << 20;  // a peer that stops reading is dropped

// One TCP peer (agent or monitor) with framing and a non-blocking output queue.
struct Peer {
  Peer(tcp::socket s, std::size_t max_frame) : socket(std::move(s)), reader(max_frame) {}
  tcp::socket socket;
  wire::FrameReader reader;
  std::string name;
  std::string pending_out;
  bool closed = false;
};

struct Connection {
  Connection(tcp::socket s, std::size_t max_frame) : peer(std::move(s), max_frame) {}
  Peer peer;

  std::optional<int> robot_id;
  bool killed = false;  // (kill ...) by the trainer: keeps getting its last perception
  std::optional<SceneRequest> pending_scene;
  std::optional<InitRequest> pending_init;
  std::optional<BeamRequest> pending_beam;
  bool pending_pass = false;
  std::optional<std::string> said;  // this cycle's (say ...)
  std::optional<Side> side;
  std::string team;
  int unum = 0;
  int robot_type = 0;
  bool announce_uniform = false;
  // Commands the real server drops without a word; each kind is logged once per connection.
  enum class Refusal : unsigned { kBeamWithoutTeam, kBeamInPlay, kSayWithoutTeam, kPassRefused };
  unsigned refusals_logged = 0;
  std::unique_ptr<VisionSensor> vision;
  int perceptions_built = 0;
  HearingCapacity hearing;

  int perceptions_sent = 0;
  bool synced = false;
  bool warned = false;
  std::string perception;       // built at the end of the last cycle, sent in this one
  std::string last_perception;  // what a killed agent keeps receiving
};

struct MonitorPeer {
  MonitorPeer(tcp::socket s, std::size_t max_frame) : peer(std::move(s), max_frame) {}
  Peer peer;
  bool needs_full = true;
};

}  // namespace

struct AgentServer::Impl {
  Impl(const AgentServerOptions& o, const FieldGeometry& f, const Rules& r)
      : options(o), field(f), rules(r), sim(PhysicsConstants{}, o.physics_threads), referee(f, r, o.seed),
        monitor_stream(f, r, PhysicsConstants{}) {
    sim.AddFieldObjects(field);
  }
  AgentServerOptions options;
  FieldGeometry field;
  Rules rules;
  LogSink log;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::optional<tcp::acceptor> monitor_acceptor;
  Simulation sim;
  Referee referee;
  MonitorStream monitor_stream;
  std::array<std::optional<RobotModel>, kRobotTypeCount> models;
  std::list<Connection> connections;
  std::list<MonitorPeer> monitors;
  std::array<std::string, 2> team_names;  // Left, Right once known
  Rng rng{1};
  wire::ActionDecoder decoder;
  wire::DecodedActions decoded;
  std::array<char, 64 * 1024> buffer{};
  std::int64_t cycles = 0;
  std::int64_t sync_stalls = 0;  // agents silent past sync_timeout (each warned once per cycle)
  bool kill_requested = false;
  Clock::time_point next_cycle = Clock::now();

  void Log(LogLevel level, const std::string& msg) {
    if (log) log(level, msg);
  }

  // ---- peers ----
  void ClosePeer(Peer& p, const std::string& why) {
    if (p.closed) return;
    p.closed = true;
    boost::system::error_code ec;
    p.socket.close(ec);
    Log(LogLevel::kInfo, p.name + ": " + why);
  }

  void Flush(Peer& p) {
    while (!p.closed && !p.pending_out.empty()) {
      boost::system::error_code ec;
      const std::size_t n = p.socket.write_some(asio::buffer(p.pending_out), ec);
      if (ec == asio::error::would_block || ec == asio::error::try_again) break;
      if (ec) {
        ClosePeer(p, "send failed (" + ec.message() + "); disconnected");
        return;
      }
      p.pending_out.erase(0, n);
    }
    if (p.pending_out.size() > kMaxPendingOutputBytes) ClosePeer(p, "not reading what it is sent; disconnected");
  }

  void Send(Peer& p, std::string_view payload) {
    wire::AppendFrame(payload, p.pending_out);
    Flush(p);
  }

  // Reads what is there and hands each message to `on_message`.
  template <typename F>
  void Read(Peer& p, F&& on_message) {
    while (!p.closed) {
      boost::system::error_code ec;
      const std::size_t n = p.socket.read_some(asio::buffer(buffer), ec);
      if (ec == asio::error::would_block || ec == asio::error::try_again) break;
      if (ec == asio::error::eof) {
        ClosePeer(p, "disconnected");
        break;
      }
      if (ec) {
        ClosePeer(p, "read error (" + ec.message() + "); disconnected");
        break;
      }
      p.reader.Append(buffer.data(), n);
      while (auto frame = p.reader.Next()) on_message(*frame);
      if (p.reader.error()) {
        ClosePeer(p, *p.reader.error() + "; connection closed");
        break;
      }
    }
  }

  template <typename List>
  void AcceptInto(tcp::acceptor& a, List& list, const char* what) {
    while (true) {
      boost::system::error_code ec;
      tcp::socket s(io);
      a.accept(s, ec);
      if (ec) return;
      s.non_blocking(true, ec);
      s.set_option(tcp::no_delay(true), ec);
      auto& c = list.emplace_back(std::move(s), options.max_frame_bytes);
      const auto ep = c.peer.socket.remote_endpoint(ec);
      c.peer.name = std::string(what) + " " + (ec ? "?" : ep.address().to_string() + ":" + std::to_string(ep.port()));
      Log(LogLevel::kInfo, c.peer.name + ": connected");
    }
  }

  void Accept() {
    AcceptInto(acceptor, connections, "agent");
    if (monitor_acceptor) AcceptInto(*monitor_acceptor, monitors, "monitor");
  }

  void DropAgent(Connection& c, const std::string& why) {
    if (c.robot_id) sim.RemoveRobot(*c.robot_id);
    c.robot_id.reset();
    ClosePeer(c.peer, why);
  }

  void ReadAgent(Connection& c) {
    Read(c.peer, [&](std::string_view m) { Realise(c, m); });
    if (c.peer.closed && c.robot_id) {
      sim.RemoveRobot(*c.robot_id);  // the robot leaves with its connection
      c.robot_id.reset();
    }
  }

  void Realise(Connection& c, std::string_view message) {
    decoder.Decode(message, decoded);
    for (const auto& w : decoded.warnings) Log(LogLevel::kWarning, c.peer.name + ": " + w);
    if (decoded.parse_error) {
      Log(LogLevel::kWarning, c.peer.name + ": " + decoded.parse_error->ToString() + " (rest of the message ignored)");
    }
    const Actions& a = decoded.actions;
    if (a.scene) {
      if (c.robot_id || c.pending_scene || c.killed) {
        Log(LogLevel::kWarning, c.peer.name + ": second (scene ...) ignored: one robot per connection");
      } else {
        c.pending_scene = a.scene;
      }
    }
    if (a.init) {
      if (c.robot_id) {
        c.pending_init = a.init;
      } else {
        // rcssserver3d has no init effector before the robot is built in the next physics update, so
        // an init before the scene, or in the scene's own message, is dropped (traces/init_order.txt).
        Log(LogLevel::kWarning, c.peer.name + ": (init ...) before the robot exists ignored, as on rcssserver3d: send "
                                              "(scene ...) alone and (init ...) in the reply to the first perception");
      }
    }
    if (a.beam) c.pending_beam = a.beam;
    if (a.pass) c.pending_pass = true;
    if (a.say) {
      if (c.side) {
        c.said = a.say;
      } else {
        WarnOnce(c, Connection::Refusal::kSayWithoutTeam, "(say ...) from a robot without a team ignored");
      }
    }
    if (SimRobot* robot = c.robot_id ? sim.Robot(*c.robot_id) : nullptr) {
      for (std::size_t i = 0; i < kJointCount; ++i) {
        if (!a.joint_velocity_rad_s.present[i]) continue;
        const auto id = static_cast<JointId>(i);
        // Frozen by the self-collision rule: the effector is disabled.
        robot->SetJointVelocity(id, referee.JointFrozen(*c.robot_id, id) ? 0.0 : a.joint_velocity_rad_s.value[i]);
      }
    }
    if (a.syn) c.synced = true;
  }

  bool NeedsSync(const Connection& c) const {
    // Deterministic lock-step: every agent with a robot that has received a perception is waited for.
    return !c.peer.closed && c.robot_id && c.perceptions_sent >= 1 && !c.synced;
  }

  void ReadMonitors() {
    for (auto& m : monitors) {
      Read(m.peer, [&](std::string_view cmd) {
        const Status s = HandleTrainer(cmd, &m);
        if (!s) Log(LogLevel::kWarning, m.peer.name + ": " + s.error().message);
      });
    }
  }

  void ReadAll() {
    Accept();
    for (auto& c : connections) ReadAgent(c);
    ReadMonitors();
    if (!options.sync_mode) return;
    const Clock::time_point start = Clock::now();
    for (auto& c : connections) c.warned = false;
    while (true) {
      std::vector<pollfd> fds;
      std::vector<Connection*> waiting;
      for (auto& c : connections) {
        if (NeedsSync(c)) {
          fds.push_back(pollfd{c.peer.socket.native_handle(), POLLIN, 0});
          waiting.push_back(&c);
        }
      }
      if (waiting.empty()) return;
      fds.push_back(pollfd{acceptor.native_handle(), POLLIN, 0});
      for (auto& m : monitors) fds.push_back(pollfd{m.peer.socket.native_handle(), POLLIN, 0});
      const auto waited = Clock::now() - start;
      if (waited > 2 * options.sync_timeout) {
        for (Connection* c : waiting) DropAgent(*c, "no (syn) within " + std::to_string(2 * options.sync_timeout.count()) + " ms; dropped");
        continue;
      }
      if (waited > options.sync_timeout) {
        for (Connection* c : waiting) {
          if (!c->warned) {
            c->warned = true;
            ++sync_stalls;
            Log(LogLevel::kWarning, c->peer.name + ": no (syn) for " + std::to_string(options.sync_timeout.count()) +
                                        " ms; it will be dropped if it stays silent");
          }
        }
      }
      ::poll(fds.data(), fds.size(), 50);
      Accept();
      for (Connection* c : waiting) ReadAgent(*c);
      ReadMonitors();
    }
  }

  void SendPerceptions() {
    for (auto& c : connections) {
      if (c.peer.closed) continue;
      if (c.killed && !c.last_perception.empty()) {
        Send(c.peer, c.last_perception);  // the real server keeps sending the last one, same time stamp
        continue;
      }
      if (c.perception.empty()) continue;
      c.synced = false;
      Send(c.peer, c.perception);
      c.last_perception = std::move(c.perception);
      c.perception.clear();
      ++c.perceptions_sent;
    }
  }

  // ---- players ----
  std::vector<Player> Players() const {
    std::vector<Player> out;
    for (const auto& c : connections) {
      if (!c.peer.closed && c.robot_id && c.side) out.push_back(Player{*c.robot_id, *c.side, c.unum, c.robot_type});
    }
    return out;
  }

  Connection* Find(Side side, int unum) {
    for (auto& c : connections) {
      if (!c.peer.closed && c.side == side && c.unum == unum && c.robot_id) return &c;
    }
    return nullptr;
  }

  int RobotsWithoutTeam() const {
    int n = 0;
    for (const auto& c : connections) n += (!c.peer.closed && c.robot_id && !c.side) ? 1 : 0;
    return n;
  }

  bool UnumTaken(Side side, int unum) const {
    return std::any_of(connections.begin(), connections.end(),
                       [&](const Connection& o) { return !o.peer.closed && o.side == side && o.unum == unum; });
  }

  void ExecuteInit(Connection& c, SimRobot& robot, const InitRequest& init) {
    int team = -1;
    for (int t = 0; t < 2; ++t) {
      if (team_names[static_cast<std::size_t>(t)] == init.team_name) team = t;
    }
    for (int t = 0; t < 2 && team < 0; ++t) {
      if (team_names[static_cast<std::size_t>(t)].empty()) {
        team_names[static_cast<std::size_t>(t)] = init.team_name;
        team = t;
      }
    }
    if (team < 0) {
      Log(LogLevel::kError, c.peer.name + ": init refused: two teams play already (" + team_names[0] + ", " + team_names[1] + ")");
      return;
    }
    const Side side = team == 0 ? Side::kLeft : Side::kRight;
    int unum = init.unum;
    if (unum == 0) {
      for (int u = 1; u <= rules.max_players_per_team && unum == 0; ++u) {
        if (!UnumTaken(side, u)) unum = u;
      }
    }
    if (unum == 0 || UnumTaken(side, unum)) {
      Log(LogLevel::kError, c.peer.name + ": init refused: uniform number " + std::to_string(init.unum) + " of team " +
                                init.team_name + " is taken or the team is full");
      return;
    }
    std::vector<int> types;
    for (const auto& o : connections) {
      if (!o.peer.closed && o.side == side) types.push_back(o.robot_type);
    }
    if (auto s = referee.CheckComposition(types, robot.model().type); !s) {
      Log(LogLevel::kError, c.peer.name + ": init refused: robot type " + std::to_string(robot.model().type) +
                                " for team " + init.team_name + ": " + s.error().message);
      return;
    }
    c.side = side;
    c.team = init.team_name;
    c.unum = unum;
    c.announce_uniform = true;
    const Eigen::Vector2d team_xy(rules.init_x_m, rules.init_y_m - rules.init_step_y_m * (unum - 1));
    const Eigen::Vector2d world_xy = side == Side::kLeft ? team_xy : Eigen::Vector2d(-team_xy.x(), team_xy.y());
    robot.Place(Pose3(robot.TorsoPose().rotation(), Eigen::Vector3d(world_xy.x(), world_xy.y(), rules.agent_radius_m)));
    Log(LogLevel::kInfo, c.peer.name + ": is " + init.team_name + " (" + std::string(ToWireString(side)) + ") number " + std::to_string(unum));
  }

  // Logs `what` once per connection and kind: the real server drops these silently, every time.
  void WarnOnce(Connection& c, Connection::Refusal kind, const std::string& what) {
    const auto bit = 1u << static_cast<unsigned>(kind);
    if (c.refusals_logged & bit) return;
    c.refusals_logged |= bit;
    Log(LogLevel::kWarning, c.peer.name + ": " + what + " (said once per connection)");
  }

  void ExecuteBeam(Connection& c, SimRobot& robot, const BeamRequest& beam) {
    // Ignored, as on the real server: a robot without a team has no side to beam in, and beaming is
    // only allowed before kick-off and during goal pauses.
    if (!c.side) {
      WarnOnce(c, Connection::Refusal::kBeamWithoutTeam, "(beam ...) before (init ...) took effect ignored");
      return;
    }
    if (!referee.BeamAllowed()) {
      WarnOnce(c, Connection::Refusal::kBeamInPlay,
               std::string("(beam ...) in ") + std::string(ToWireString(referee.state().play_mode)) + " ignored");
      return;
    }
    const double n = rules.beam_noise_xy_m;
    const double x = std::clamp(beam.x_m + rng.Uniform(-n, n), -field.HalfLength(), 0.0);
    const double y = std::clamp(beam.y_m + rng.Uniform(-n, n), -field.HalfWidth(), field.HalfWidth());
    const double heading = beam.heading_rad + DegToRad(rng.Uniform(-rules.beam_noise_angle_deg, rules.beam_noise_angle_deg));
    const Eigen::Vector2d world_xy = TeamToWorld(*c.side, Eigen::Vector2d(x, y));
    // Heading 0 faces the opponent goal; the model's forward axis is +y: rotate by -90 (left) / +90 (right).
    const double yaw = heading + (*c.side == Side::kLeft ? -kPi / 2.0 : kPi / 2.0);
    robot.Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                      Eigen::Vector3d(world_xy.x(), world_xy.y(), rules.agent_radius_m)));
  }

  void PrePhysicsRequests() {
    bool created_this_cycle = false;
    for (auto& c : connections) {
      if (c.peer.closed) continue;
      if (c.pending_scene && !created_this_cycle) {
        const int type = c.pending_scene->robot_type;
        // New robots appear in the air at distinct spots, one per cycle, so simultaneous connects
        // cannot pile them into one huge island (the real server hangs then).
        const double offset = 1.0 * RobotsWithoutTeam();
        SimRobot& r = sim.AddRobot(*models[static_cast<std::size_t>(type)], Eigen::Vector3d(offset, -1.0, 1.5));
        c.robot_id = r.id();
        c.robot_type = type;
        c.vision = std::make_unique<VisionSensor>(VisionNoise{options.vision_noise}, VisionLimits{}, rng);
        created_this_cycle = true;
        c.pending_scene.reset();
      }
      SimRobot* robot = c.robot_id ? sim.Robot(*c.robot_id) : nullptr;
      if (!robot) {
        c.pending_init.reset();
        c.pending_beam.reset();
        c.pending_pass = false;
        continue;
      }
      if (c.pending_init) {
        if (c.side) {
          Log(LogLevel::kWarning, c.peer.name + ": second (init ...) ignored: already registered");
        } else {
          ExecuteInit(c, *robot, *c.pending_init);
        }
        c.pending_init.reset();
      }
      if (c.pending_beam) {
        ExecuteBeam(c, *robot, *c.pending_beam);
        c.pending_beam.reset();
      }
      if (c.pending_pass) {
        c.pending_pass = false;
        RequestPass(c);
      }
    }
  }

  void RequestPass(Connection& c) {
    if (!c.side) {
      WarnOnce(c, Connection::Refusal::kPassRefused, "(pass) from a robot without a team ignored");
      return;
    }
    const PassModeAnswer a = referee.RequestPassMode(Player{*c.robot_id, *c.side, c.unum, c.robot_type}, sim, Players());
    if (a == PassModeAnswer::kStarted) {
      Log(LogLevel::kInfo, c.peer.name + ": " + c.team + " " + std::to_string(c.unum) + " started pass mode");
    } else {
      // The real server refuses without a word; the reason is logged once per connection.
      WarnOnce(c, Connection::Refusal::kPassRefused, std::string("(pass) refused: ") + std::string(ToString(a)));
    }
  }

  std::vector<VisibleRobot> VisibleRobots() const {
    std::vector<VisibleRobot> out;
    static const std::array<const char*, kSeenBodyPartCount> kParts = {"head", "rlowerarm", "llowerarm", "rfoot", "lfoot"};
    for (const auto& c : connections) {
      if (c.peer.closed || !c.robot_id || !c.side) continue;
      const SimRobot* r = sim.Robot(*c.robot_id);
      if (!r) continue;
      VisibleRobot v;
      v.team = c.team;
      v.unum = c.unum;
      for (std::size_t k = 0; k < kSeenBodyPartCount; ++k) {
        v.parts_in_world_m[k] = r->BodyPose(r->model().BodyIndex(kParts[k])).translation();
      }
      out.push_back(std::move(v));
    }
    return out;
  }

  // This cycle's speakers, in connection order (the first in a cycle is heard first).
  std::vector<Speaker> Speakers() const {
    std::vector<Speaker> out;
    for (const auto& c : connections) {
      if (c.peer.closed || !c.said || !c.robot_id || !c.side) continue;
      const SimRobot* r = sim.Robot(*c.robot_id);
      if (r) out.push_back(Speaker{*c.robot_id, *c.side, c.team, r->TorsoPose().translation().head<2>(), *c.said});
    }
    return out;
  }

  void BuildPerceptions() {
    const std::vector<VisibleRobot> visible = VisibleRobots();
    const std::vector<Speaker> speakers = Speakers();
    const std::optional<Eigen::Vector3d> ball = sim.ball().Position();
    for (auto& c : connections) {
      if (c.peer.closed || !c.robot_id) continue;
      SimRobot* robot = sim.Robot(*c.robot_id);
      if (!robot) continue;
      Perception p;
      p.server_time_s = sim.clock().seconds();
      p.game = referee.state();
      p.game.unum.reset();
      p.game.side.reset();
      if (c.announce_uniform) {
        p.game.unum = c.unum;
        p.game.side = c.side;
        c.announce_uniform = false;
      }
      robot->Sense(p);
      // Vision every third perception, starting with the first (setInterval 3).
      if (c.perceptions_built % 3 == 0) {
        p.vision.emplace();
        const Pose3 head = robot->BodyPose(robot->model().BodyIndex("head"));
        c.vision->See(head, field, ball, visible, rng, *p.vision);
      }
      if (c.side) {
        Hear(*c.robot_id, *c.side, robot->TorsoPose().translation().head<2>(), speakers, referee.state().game_time_s,
             rules.audio_cut_distance_m, c.hearing, p.heard);
      }
      ++c.perceptions_built;
      c.perception.clear();
      wire::FormatPerception(p, robot->model(), c.perception);
    }
    for (auto& c : connections) c.said.reset();
  }

  // ---- monitor and trainer ----
  std::vector<MonitorRobot> MonitorRobots() const {
    std::vector<MonitorRobot> out;
    for (const auto& c : connections) {
      if (!c.peer.closed && c.robot_id) out.push_back(MonitorRobot{*c.robot_id, c.side, c.unum});
    }
    return out;
  }

  MonitorGame Game() const {
    return MonitorGame{referee.state(), referee.half(), team_names[0], team_names[1], &referee.fouls(),
                       {referee.PassModeScoreWait(Side::kLeft), referee.PassModeScoreWait(Side::kRight)}};
  }

  void SendMonitors(bool step) {
    if (monitors.empty()) return;
    const auto robots = MonitorRobots();
    const bool changed = monitor_stream.SceneChanged(robots);
    bool any_full = changed;
    for (auto& m : monitors) any_full |= m.needs_full && !m.peer.closed;
    if (!step && !any_full) return;
    if (any_full) {
      const std::string full = monitor_stream.Full(sim, robots, Game());
      for (auto& m : monitors) {
        if (m.peer.closed) continue;
        Send(m.peer, full);
        m.needs_full = false;
      }
      return;
    }
    const std::string partial = monitor_stream.Partial(sim, robots, Game());
    for (auto& m : monitors) {
      if (!m.peer.closed) Send(m.peer, partial);
    }
  }

  // Applies a monitor-port message's trainer commands (decoded by simserver_client); the errors of
  // the bad ones, if any, come back joined.
  Status HandleTrainer(std::string_view command, MonitorPeer* from) {
    const wire::DecodedTrainerCommands trainer = wire::DecodeTrainerCommands(command);
    std::vector<std::string> errors = trainer.errors;
    for (const wire::TrainerCommand& c : trainer.commands) {
      if (auto s = std::visit([&](const auto& cmd) { return Apply(cmd, from); }, c); !s) errors.push_back(s.error().message);
    }
    if (errors.empty()) return Ok{};
    std::string joined;
    for (const auto& e : errors) joined += (joined.empty() ? "" : "; ") + e;
    return Error{joined};
  }

  Status Apply(const wire::TrainerAgent& a, MonitorPeer*) {
    using Action = wire::TrainerAgent::Action;
    const char* name = a.action == Action::kKill ? "kill" : a.action == Action::kRepos ? "repos" : a.action == Action::kSelect ? "select" : "agent";
    if (a.action == Action::kSelect) return Ok{};  // selection only matters to a GUI
    Connection* c = Find(*a.side, *a.unum);
    if (!c) {
      return Error{"(" + std::string(name) + " ...): no player " + std::to_string(*a.unum) + " of team " + std::string(ToTrainerString(*a.side))};
    }
    SimRobot* robot = sim.Robot(*c->robot_id);
    if (a.action == Action::kKill) {
      sim.RemoveRobot(*c->robot_id);
      c->robot_id.reset();
      c->killed = true;
      return Ok{};
    }
    if (a.action == Action::kRepos) {
      robot->Place(referee.OffFieldPose(*a.side, *a.unum, sim, *c->robot_id));
      return Ok{};
    }
    if (a.move) {
      const auto& m = *a.move;
      robot->Place(Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(m[3]), Eigen::Vector3d::UnitZ())), Eigen::Vector3d(m[0], m[1], m[2])));
    } else if (a.pos_m) {
      robot->Place(Pose3(robot->TorsoPose().rotation(), *a.pos_m));
    }
    return Ok{};
  }
  Status Apply(const wire::TrainerBall& b, MonitorPeer*) {
    if (b.pos_m) sim.ball().SetPosition(*b.pos_m);
    if (b.vel_m_s) sim.ball().SetVelocity(*b.vel_m_s);
    return Ok{};
  }
  Status Apply(const wire::TrainerPlayMode& m, MonitorPeer*) {
    referee.SetPlayMode(m.mode, sim);
    return Ok{};
  }
  Status Apply(const wire::TrainerKickOff& k, MonitorPeer*) {
    referee.KickOff(k.side, sim);
    return Ok{};
  }
  Status Apply(const wire::TrainerDropBall&, MonitorPeer*) {
    referee.DropBall(sim, Players(), true);
    return Ok{};
  }
  Status Apply(const wire::TrainerTime& t, MonitorPeer*) {
    referee.SetGameTime(t.game_time_s);
    return Ok{};
  }
  Status Apply(const wire::TrainerScore& s, MonitorPeer*) {
    referee.SetScore(s.left.value_or(referee.state().score_left), s.right.value_or(referee.state().score_right));
    return Ok{};
  }
  Status Apply(const wire::TrainerRequestFullState&, MonitorPeer* from) {
    if (from) from->needs_full = true;
    return Ok{};
  }
  Status Apply(const wire::TrainerKillSim&, MonitorPeer*) {
    kill_requested = true;
    return Ok{};
  }
  Status Apply(const wire::TrainerGetAck&, MonitorPeer*) { return Ok{}; }  // the real server has no reply path for it either

  // ---- the cycle ----
  bool AnyRobotOrScene() const {
    return std::any_of(connections.begin(), connections.end(),
                       [](const Connection& c) { return !c.peer.closed && (c.robot_id || c.pending_scene || c.killed); });
  }

  void RunCycle() {
    if (options.sync_mode) {
      // Unlike the real server, a sync-mode world without agents does not free-run at 100 % CPU: it
      // waits for the first robot, so server time (and every perception) is reproducible.
      Accept();
      for (auto& c : connections) ReadAgent(c);
      ReadMonitors();
      SendMonitors(false);
      connections.remove_if([](const Connection& c) { return c.peer.closed; });
      monitors.remove_if([](const MonitorPeer& m) { return m.peer.closed; });
      if (!AnyRobotOrScene()) {
        std::vector<pollfd> fds{pollfd{acceptor.native_handle(), POLLIN, 0}};
        if (monitor_acceptor) fds.push_back(pollfd{monitor_acceptor->native_handle(), POLLIN, 0});
        for (auto& c : connections) fds.push_back(pollfd{c.peer.socket.native_handle(), POLLIN, 0});
        for (auto& m : monitors) fds.push_back(pollfd{m.peer.socket.native_handle(), POLLIN, 0});
        ::poll(fds.data(), fds.size(), 20);
        return;
      }
    }
    ReadAll();
    SendPerceptions();
    PrePhysicsRequests();
    sim.Step();
    referee.Update(sim, Players());
    BuildPerceptions();
    ++cycles;
    SendMonitors(cycles % std::max(1, options.monitor_step_cycles) == 0);
    connections.remove_if([](const Connection& c) { return c.peer.closed; });
    monitors.remove_if([](const MonitorPeer& m) { return m.peer.closed; });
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

namespace {

Status Listen(tcp::acceptor& a, const std::string& host, int port) {
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (ec) return Error{"--host " + host + ": not an IP address"};
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(port));
  a.open(endpoint.protocol(), ec);
  if (!ec) a.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) a.bind(endpoint, ec);
  if (!ec) a.listen(64, ec);
  if (!ec) a.non_blocking(true, ec);
  if (ec) return Error{host + ":" + std::to_string(port) + ": cannot listen: " + ec.message()};
  return Ok{};
}

}  // namespace

Result<std::unique_ptr<AgentServer>> AgentServer::Create(const AgentServerOptions& options, LogSink log) {
  auto field = LoadFieldGeometry(options.config_dir + "/field.toml");
  if (!field) return field.error();
  auto rules = LoadRules(options.config_dir + "/rules.toml");
  if (!rules) return rules.error();
  Rules game_rules = *rules;
  if (options.half_time_s) game_rules.half_time_s = *options.half_time_s;
  auto impl = std::make_unique<Impl>(options, *field, game_rules);
  impl->log = std::move(log);
  impl->rng.Seed(options.seed);
  for (int t = 0; t < kRobotTypeCount; ++t) {
    auto model = LoadRobotModel(options.config_dir, t);
    if (!model) return model.error();
    impl->models[static_cast<std::size_t>(t)] = std::move(model).value();
  }
  if (auto s = Listen(impl->acceptor, options.host, options.port); !s) return s.error();
  if (options.monitor_port >= 0) {
    impl->monitor_acceptor.emplace(impl->io);
    if (auto s = Listen(*impl->monitor_acceptor, options.host, options.monitor_port); !s) return s.error();
  }
  return std::unique_ptr<AgentServer>(new AgentServer(std::move(impl)));
}

int AgentServer::port() const { return impl_->acceptor.local_endpoint().port(); }
int AgentServer::monitor_port() const {
  return impl_->monitor_acceptor ? impl_->monitor_acceptor->local_endpoint().port() : -1;
}
void AgentServer::RunCycle() { impl_->RunCycle(); }
void AgentServer::Run(const std::function<bool()>& stop) {
  while (!stop() && !impl_->kill_requested) impl_->RunCycle();
}
Simulation& AgentServer::simulation() { return impl_->sim; }
const GameState& AgentServer::game() const { return impl_->referee.state(); }
Referee& AgentServer::referee() { return impl_->referee; }
Status AgentServer::TrainerCommand(std::string_view command) { return impl_->HandleTrainer(command, nullptr); }
bool AgentServer::kill_requested() const { return impl_->kill_requested; }
std::int64_t AgentServer::cycles() const { return impl_->cycles; }
std::int64_t AgentServer::sync_stalls() const { return impl_->sync_stalls; }
std::size_t AgentServer::connection_count() const { return impl_->connections.size(); }
std::size_t AgentServer::agent_count() const {
  return static_cast<std::size_t>(std::count_if(impl_->connections.begin(), impl_->connections.end(),
                                                [](const Connection& c) { return !c.peer.closed && c.robot_id; }));
}

}  // namespace nomo::sim
