// nomo-view's parts without a browser: reading logs (the real server's monitor stream as captured, a
// tactics-lab log, and both cut short or broken), the frame sampler, the drawing board, and the web
// server's HTTP API and WebSocket.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <utility>  // before Boost.Asio: its awaitable.hpp needs std::exchange

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>

#include "nomo/simserver_client/monitor_scene.h"
#include "nomo/simserver_client/roboviz_draw.h"
#include "nomo/bus/bus.h"
#include "nomo/bus/recording.h"
#include "view/beliefs.h"
#include "view/drawings.h"
#include "view/frames.h"
#include "view/server.h"
#include "view/sources.h"

namespace nomo::view {
namespace {

const std::string kTrace = std::string(NOMO_SHARED_DIR) + "/traces/monitor_trace.txt";

std::vector<std::string> Lines(const std::string& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("nomo_view_test_" + name)).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::unique_ptr<FrameStore> Read(const std::string& path, double rate_hz = 25.0) {
  FrameStore::Status st;
  st.source = path;
  auto store = std::make_unique<FrameStore>(st);
  std::atomic<bool> stop{false};
  SourceOptions o;
  o.max_rate_hz = rate_hz;
  ReadLogFile(path, *store, o, stop);
  return store;
}

TEST(ViewLog, TheRealServersMonitorStreamIsReadToItsEnd) {
  const auto store = Read(kTrace, 1000.0);
  const FrameStore::Status st = store->status();
  EXPECT_TRUE(st.done);
  EXPECT_EQ(st.stopped, "");
  EXPECT_EQ(st.lines, 50);
  EXPECT_EQ(st.teams[0], "Probe");
  EXPECT_DOUBLE_EQ(st.field_length_m, 30.0);
  EXPECT_DOUBLE_EQ(st.goal_width_m, 2.1);
  ASSERT_GT(store->size(), 10);

  // The last frame holds what the monitor scene holds after the last message.
  wire::MonitorScene scene;
  for (const std::string& l : Lines(kTrace)) ASSERT_TRUE(scene.Apply(l).ok());
  const wire::GroundTruth truth = scene.Truth();
  const Frame last = store->Range(store->size() - 1, 1).at(0);
  ASSERT_EQ(last.robots.size(), truth.robots.size());
  ASSERT_TRUE(last.ball_m && truth.ball_in_world_m);
  EXPECT_NEAR((*last.ball_m)[0], truth.ball_in_world_m->x(), 1e-5);
  for (std::size_t i = 0; i < truth.robots.size(); ++i) {
    const Eigen::Vector3d& torso = truth.robots[i].parts.at("torso").translation();
    bool found = false;
    for (const PartPose& p : last.robots[i].parts) {
      if (PartNames()[p.part] != "torso") continue;
      found = true;
      EXPECT_NEAR(p.p_m[0], torso.x(), 1e-5);
      EXPECT_NEAR(p.p_m[2], torso.z(), 1e-5);
      EXPECT_EQ(last.robots[i].fallen, torso.z() < 0.25);
    }
    EXPECT_TRUE(found);
  }
}

TEST(ViewLog, ACutShortLogKeepsWhatWasReadAndSaysWhere) {
  const std::vector<std::string> lines = Lines(kTrace);
  std::string text;
  for (int i = 0; i < 30; ++i) text += lines[static_cast<std::size_t>(i)] + "\n";
  text += lines[30].substr(0, lines[30].size() / 2);
  const auto store = Read(TempFile("cut.log", text), 1000.0);
  const FrameStore::Status st = store->status();
  EXPECT_TRUE(st.done);
  EXPECT_EQ(st.stopped.rfind("line 31: ", 0), 0u) << st.stopped;
  EXPECT_GT(store->size(), 5);
  EXPECT_LT(store->size(), Read(kTrace, 1000.0)->size());
}

TEST(ViewLog, AGarbageLineStopsTheReadingThere) {
  const std::vector<std::string> lines = Lines(kTrace);
  std::string text = "\n";  // a leading empty line is counted in the line numbers
  for (int i = 0; i < 12; ++i) text += lines[static_cast<std::size_t>(i)] + "\n";
  text += "(this is (not a monitor message\n" + lines[12] + "\n";
  const FrameStore::Status st = Read(TempFile("garbage.log", text))->status();
  EXPECT_EQ(st.stopped.rfind("line 14: ", 0), 0u) << st.stopped;
  EXPECT_EQ(Read(TempFile("empty.log", "\n\n"))->status().stopped, "line 1: the file is empty");
  EXPECT_EQ(Read(TempFile("text.log", "hello\n"))->status().stopped,
            "line 1: neither a monitor log (S-expressions) nor a tactics-lab log (JSON lines)");
  EXPECT_EQ(Read(TempFile("text2.log", "\n\nxyz\n"))->status().stopped,
            "line 3: neither a monitor log (S-expressions) nor a tactics-lab log (JSON lines)");
  EXPECT_EQ(Read("/nonexistent/nomo.log")->status().stopped, "/nonexistent/nomo.log: cannot be opened");
}

TEST(ViewLog, ATacticsLabLogIsRead) {
  const std::string header = R"({"format": "nomo-tactics-log", "version": 1, "field": {"length": 30, "width": 20, "goal_width": 2.1}, "left": "A", "right": "B", "seed": 3})";
  const std::string f1 = R"({"t": 0.1, "mode": "PlayOn", "score": [1, 0], "ball": [1.5, -2.0], "robots": [[0, 7, 2, -3.0, 4.0, 1.5707963, false], [1, 1, 0, 14.0, 0.0, 3.14159, true]]})";
  const std::string f2 = R"({"t": 0.2, "mode": "PlayOn", "score": [1, 0], "ball": [1.6, -2.0], "robots": []})";
  const auto store = Read(TempFile("lab.jsonl", header + "\n" + f1 + "\n" + f2 + "\n"));
  const FrameStore::Status st = store->status();
  EXPECT_EQ(st.stopped, "");
  EXPECT_EQ(st.teams[1], "B");
  ASSERT_EQ(store->size(), 2);
  const Frame f = store->Range(0, 1).at(0);
  EXPECT_EQ(f.score[0], 1);
  ASSERT_EQ(f.robots.size(), 2u);
  EXPECT_EQ(f.robots[0].unum, 7);
  EXPECT_EQ(f.robots[0].type, 2);
  EXPECT_FALSE(f.robots[0].fallen);
  EXPECT_TRUE(f.robots[1].fallen);
  // A body's forward axis is its y: heading pi/2 (facing +y) is no turn at all; heading pi (facing -x)
  // is a quarter turn about z.
  EXPECT_NEAR(f.robots[0].parts[0].q[0], 1.0, 1e-6);
  EXPECT_NEAR(f.robots[0].parts[0].q[3], 0.0, 1e-6);
  EXPECT_NEAR(f.robots[1].parts[0].q[0], std::sqrt(0.5), 1e-5);
  EXPECT_NEAR(f.robots[1].parts[0].q[3], std::sqrt(0.5), 1e-5);
  EXPECT_FLOAT_EQ(f.robots[0].parts[0].p_m[0], -3.0f);

  const auto bad = Read(TempFile("lab_bad.jsonl", header + "\n" + f1 + "\n{\"t\": oops}\n" + f2 + "\n"));
  EXPECT_EQ(bad->status().stopped.rfind("line 3: not JSON", 0), 0u) << bad->status().stopped;
  EXPECT_EQ(bad->size(), 1);
  const auto wrong = Read(TempFile("lab_wrong.jsonl", header + "\n" + R"({"t": 1, "robots": [[0, 1]]})" + "\n"));
  EXPECT_EQ(wrong->status().stopped, "line 2: a robot is not [side, unum, type, x, y, heading, fallen]");
  EXPECT_EQ(Read(TempFile("lab_score.jsonl", header + "\n" + R"({"t": 1, "score": [1], "robots": []})" + "\n"))->status().stopped,
            "line 2: \"score\" is not [left, right]");
  EXPECT_EQ(Read(TempFile("lab_header.jsonl", "{\"format\": \"other\"}\n"))->status().stopped,
            "line 1: not a tactics-lab log header (\"format\": \"nomo-tactics-log\")");
}

TEST(ViewFrames, TheSamplerThinsByGameTimeAndKeepsEveryChange) {
  FrameSampler s(25.0);
  int kept = 0;
  Frame f;
  f.mode = "PlayOn";
  for (int i = 0; i < 100; ++i) {  // 2 s at 50 Hz
    f.t_s = 0.02 * i;
    kept += s.Keep(f) ? 1 : 0;
  }
  EXPECT_EQ(kept, 50);
  f.t_s += 0.02;
  f.mode = "KickIn_Left";
  EXPECT_TRUE(s.Keep(f));  // a change is never thinned away
  // While the clock stands, one in five.
  int standing = 0;
  for (int i = 0; i < 20; ++i) standing += s.Keep(f) ? 1 : 0;
  EXPECT_EQ(standing, 4);
}

TEST(ViewFrames, ALiveStoreKeepsItsNewestFrames) {
  FrameStore::Status st;
  st.max_frames = 3;
  FrameStore store(st);
  Frame f;
  f.mode = "PlayOn";
  for (int i = 0; i < 5; ++i) {
    f.t_s = i;
    store.Append(f);
  }
  EXPECT_EQ(store.size(), 5);  // indices go on
  EXPECT_EQ(store.status().first, 2);
  std::int64_t at = -1;
  const std::vector<Frame> got = store.Range(0, 10, &at);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(at, 2);
  EXPECT_DOUBLE_EQ(got[0].t_s, 2.0);
  EXPECT_TRUE(store.Range(7, 2).empty());
  EXPECT_TRUE(store.Range(0, -5).empty());
}

TEST(ViewFrames, FrameJsonIsCompactAndExact) {
  Frame f;
  f.t_s = 12.3456;
  f.mode = "PlayOn";
  f.score = {2, 1};
  f.ball_m = std::array<float, 3>{1.0f, -0.0001f, 0.042f};
  RobotFrame r;
  r.side = 1;
  r.unum = 11;
  r.type = 4;
  r.fallen = true;
  PartPose p;
  p.part = 0;
  p.p_m = {-14.25f, 0.5f, 0.1f};
  p.q = {1.0f, 0.0f, 0.0f, 0.0f};
  r.parts.push_back(p);
  f.robots.push_back(r);
  std::string out;
  AppendFrameJson(out, f);
  EXPECT_EQ(out, R"({"t":12.346,"half":1,"mode":"PlayOn","score":[2,1],"ball":[1,0,0.042],"robots":[[1,11,4,1,[[0,-14.25,0.5,0.1,1,0,0,0]]]]})");
  // A name that is not UTF-8 and a number no field has: still JSON a browser reads.
  f.mode = "Play\xffOn";
  f.t_s = 1e300;
  out.clear();
  AppendFrameJson(out, f);
  const nlohmann::json parsed = nlohmann::json::parse(out);
  EXPECT_DOUBLE_EQ(parsed["t"].get<double>(), 1e9);
  const nlohmann::json j = nlohmann::json::parse(FramesJson({f, f}));
  EXPECT_EQ(j.size(), 2u);
}

TEST(ViewDrawings, ShapesShowAtTheSwapOfTheirSet) {
  namespace rv = wire::roboviz;
  DrawingBoard board;
  rv::Shape line;
  line.kind = rv::ShapeKind::kLine;
  line.points_m = {{0, 0, 0}, {1, 1, 0}};
  line.set = "NomoFC.7.path";
  rv::Shape circle;
  circle.kind = rv::ShapeKind::kCircle;
  circle.points_m = {{2, 2, 0}};
  circle.set = "NomoFC.8.pose";
  board.Receive(rv::Encode(line) + rv::Encode(circle));
  EXPECT_TRUE(board.Shown()["sets"].empty());  // drawn into the back buffers only
  board.Receive(rv::Encode(rv::BufferSwap{"NomoFC.7."}));
  nlohmann::json shown = board.Shown();
  ASSERT_TRUE(shown["sets"].contains("NomoFC.7.path"));
  EXPECT_FALSE(shown["sets"].contains("NomoFC.8.pose"));
  EXPECT_EQ(shown["sets"]["NomoFC.7.path"][0]["k"], "line");
  EXPECT_EQ(board.version(), 1);
  // The next swap of the set shows what was drawn since: nothing, so the set disappears.
  board.Receive(rv::Encode(rv::BufferSwap{""}));
  shown = board.Shown();
  EXPECT_FALSE(shown["sets"].contains("NomoFC.7.path"));
  EXPECT_TRUE(shown["sets"].contains("NomoFC.8.pose"));
  rv::Shape note;
  note.kind = rv::ShapeKind::kAnnotation;
  note.points_m = {{0, 0, 0}};
  note.text = std::string(1000, 'a');
  note.set = "NomoFC.7.note";
  board.Receive(rv::Encode(note) + rv::Encode(rv::BufferSwap{"NomoFC.7."}));
  EXPECT_EQ(board.Shown()["sets"]["NomoFC.7.note"][0]["text"].get<std::string>().size(), DrawingBoard::kMaxTextBytes);
  board.Receive(std::string("\x09\x09", 2));
  EXPECT_EQ(board.bad_datagrams(), 1);
  EXPECT_EQ(board.last_error(), "byte 0: unknown command 9/9");
  EXPECT_EQ(board.datagrams(), 5);
}

TEST(ViewDrawings, ARunawaySenderIsBounded) {
  namespace rv = wire::roboviz;
  DrawingBoard board;
  rv::Shape p;
  p.kind = rv::ShapeKind::kPoint;
  p.points_m = {{0, 0, 0}};
  p.set = "x";
  std::string many;
  for (std::size_t i = 0; i < DrawingBoard::kMaxShapesPerSet + 100; ++i) many += rv::Encode(p);
  board.Receive(many);
  board.Receive(rv::Encode(rv::BufferSwap{"x"}));
  EXPECT_EQ(board.Shown()["sets"]["x"].size(), DrawingBoard::kMaxShapesPerSet);
}

// A small HTTP client for the server test.
struct Http {
  int status = 0;
  std::string body;
};
Http Get(int port, const std::string& target) {
  namespace beast = boost::beast;
  namespace http = beast::http;
  boost::asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  http::request<http::string_body> req{http::verb::get, target, 11};
  req.set(http::field::host, "127.0.0.1");
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {static_cast<int>(res.result_int()), res.body()};
}

TEST(ViewServer, ServesTheApiTheFilesAndPushesOverTheWebSocket) {
  const std::filesystem::path web = std::filesystem::temp_directory_path() / "nomo_view_test_web";
  std::filesystem::create_directories(web);
  std::ofstream(web / "index.html") << "<!doctype html><title>t</title>";
  FrameStore::Status st;
  st.source = kTrace;
  st.live = true;  // frames are pushed
  FrameStore store(st);
  Frame f;
  f.mode = "PlayOn";
  store.Append(f);
  DrawingBoard board;
  ServerOptions so;
  so.port = 0;
  so.web_dir = web.string();
  auto server = ViewServer::Start(so, store, &board);
  ASSERT_TRUE(server.ok()) << server.error().message;
  const int port = (*server)->port();
  std::atomic<bool> stop{false};
  std::thread t([&] { (*server)->Run(stop); });

  Http index = Get(port, "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_NE(index.body.find("<title>t</title>"), std::string::npos);
  EXPECT_EQ(Get(port, "/../../etc/passwd").status, 400);
  EXPECT_EQ(Get(port, "//etc/passwd").status, 400);  // an absolute path would replace the root
  EXPECT_EQ(Get(port, "/\xff").status, 404);          // not UTF-8: an answer, not an exception
  EXPECT_EQ(Get(port, "/missing.js").status, 404);
  const nlohmann::json status = nlohmann::json::parse(Get(port, "/api/status").body);
  EXPECT_EQ(status["status"]["frames"], 1);
  EXPECT_EQ(status["timeline"][0][2], "PlayOn");
  EXPECT_EQ(Get(port, "/api/frames?from=x").status, 400);
  EXPECT_EQ(nlohmann::json::parse(Get(port, "/api/frames?from=0&count=5").body)["frames"].size(), 1u);

  // The WebSocket: a status at once, then each new frame and each new drawing version.
  namespace beast = boost::beast;
  boost::asio::io_context io;
  beast::websocket::stream<beast::tcp_stream> ws(io);
  beast::get_lowest_layer(ws).connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  ws.handshake("127.0.0.1", "/ws");
  const auto next = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return nlohmann::json::parse(beast::buffers_to_string(b.data()));
  };
  EXPECT_EQ(next()["type"], "status");
  f.t_s = 0.04;
  store.Append(f);
  // The newest frame at connection first, then the one appended.
  nlohmann::json m = next();
  for (int i = 0; i < 10 && !(m["type"] == "frames" && m["frames"].back()["t"] == 0.04); ++i) m = next();
  EXPECT_EQ(m["type"], "frames");
  EXPECT_EQ(m["frames"].back()["t"], 0.04);
  wire::roboviz::Shape s;
  s.kind = wire::roboviz::ShapeKind::kSphere;
  s.points_m = {{1, 2, 0}};
  s.set = "a.1.ball";
  board.Receive(wire::roboviz::Encode(s) + wire::roboviz::Encode(wire::roboviz::BufferSwap{"a.1."}));
  m = next();
  while (m["type"] != "draw") m = next();
  EXPECT_TRUE(m["sets"].contains("a.1.ball"));
  ws.close(beast::websocket::close_code::normal);

  stop = true;
  t.join();
}

TEST(ViewBeliefs, ABusRecordingsBeliefsInTheWorldFrameAtAGameTime) {
  const std::string path = (std::filesystem::temp_directory_path() / "nomo_view_test_beliefs.mcap").string();
  {
    auto rec = bus::Recorder::Open(path);
    ASSERT_TRUE(rec.ok()) << rec.error().message;
    const auto belief = [&](int unum, const char* side, double t, double x, double y) {
      bus::AgentBelief b;
      b.set_team("NomoFC");
      b.set_unum(static_cast<std::uint32_t>(unum));
      b.set_side(side);
      b.set_game_time_s(t);
      b.set_x_m(x);
      b.set_y_m(y);
      b.set_heading_rad(0.5);
      b.set_ball_known(true);
      b.mutable_ball_m()->set_x(1.0);
      b.mutable_ball_m()->set_y(2.0);
      b.set_role("ball");
      ASSERT_TRUE((*rec)->Record(bus::BeliefTopic("NomoFC", unum), bus::Kind::kBelief, b.SerializeAsString(), t).ok());
    };
    belief(7, "left", 1.0, -3.0, 1.0);
    belief(7, "left", 2.0, -2.5, 1.0);
    belief(9, "right", 1.5, 4.0, -2.0);  // the right team's frame: the world's turned half a turn
    ASSERT_TRUE((*rec)->Close().ok());
  }
  auto log = BeliefLog::Read(path);
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(log->size(), 3u);
  EXPECT_TRUE(log->At(0.5).empty());  // nobody had a belief yet
  nlohmann::json at = log->At(1.7);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_EQ(at[0][1], 7);
  EXPECT_DOUBLE_EQ(at[0][2].get<double>(), -3.0);  // the belief of t = 1.0, not the later one
  EXPECT_EQ(at[1][0], 1);
  EXPECT_DOUBLE_EQ(at[1][2].get<double>(), -4.0);
  EXPECT_DOUBLE_EQ(at[1][3].get<double>(), 2.0);
  EXPECT_NEAR(at[1][4].get<double>(), 0.5 + M_PI, 1e-3);
  EXPECT_DOUBLE_EQ(at[1][8].get<double>(), -1.0);  // its ball, turned too
  EXPECT_EQ(at[1][10], "ball");
  EXPECT_DOUBLE_EQ(log->At(5.0)[0][2].get<double>(), -2.5);

  EXPECT_FALSE(BeliefLog::Read(TempFile("not.mcap", "not an mcap file")).ok());
}

TEST(ViewServer, AMissingWebFolderIsAClearError) {
  FrameStore store(FrameStore::Status{});
  ServerOptions so;
  so.port = 0;
  so.web_dir = "/nonexistent/viewer";
  auto server = ViewServer::Start(so, store, nullptr);
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.error().message.find("/nonexistent/viewer has no index.html"), std::string::npos);
}

}  // namespace
}  // namespace nomo::view
