#include "view/server.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace nomo::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct ViewServer::Impl {
  net::io_context io;
  tcp::acceptor acceptor{io};
  ServerOptions options;
  FrameStore* frames = nullptr;
  DrawingBoard* drawings = nullptr;
  std::filesystem::path web_root;
};

namespace {

constexpr std::int64_t kMaxFramesPerRequest = 2000;

// JSON text that never throws: names from a log or a datagram may not be UTF-8 (a Latin-1 team name,
// a byte 0xff in a set name); such bytes become U+FFFD.
std::string Dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }
constexpr std::size_t kMaxQueuedMessages = 64;  // a browser that falls behind a live game skips frames

std::string ContentType(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

// The value of `key` in a query string, or "".
std::string QueryValue(const std::string& query, const std::string& key) {
  std::istringstream in(query);
  std::string pair;
  while (std::getline(in, pair, '&')) {
    const std::size_t eq = pair.find('=');
    if (eq != std::string::npos && pair.substr(0, eq) == key) return pair.substr(eq + 1);
  }
  return "";
}

bool ParseInt(const std::string& s, std::int64_t& v) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  v = std::stoll(s);
  return true;
}

// {"from": N, "frames": [...]} (and "type" when given), clipped to what the store has.
std::string FramesMessage(const FrameStore& store, std::int64_t from, std::int64_t count, const char* type = nullptr) {
  std::string out = "{";
  if (type) out += std::string("\"type\":\"") + type + "\",";
  std::int64_t at = from;
  const std::vector<Frame> frames = store.Range(from, std::min(count, kMaxFramesPerRequest), &at);
  out += "\"from\":" + std::to_string(frames.empty() ? from : at) + ",\"frames\":";
  out += FramesJson(frames);
  return out + "}";
}

http::response<http::string_body> Respond(const ViewServer::Impl& s, const http::request<http::string_body>& req) {
  const auto reply = [&](http::status status, const std::string& type, std::string body) {
    http::response<http::string_body> res{status, req.version()};
    res.set(http::field::server, "nomo-view");
    res.set(http::field::content_type, type);
    res.set(http::field::cache_control, "no-store");
    res.keep_alive(req.keep_alive());
    res.body() = std::move(body);
    res.prepare_payload();
    return res;
  };
  const auto error = [&](http::status status, const std::string& why) {
    return reply(status, "application/json", Dump(nlohmann::json{{"error", why}}));
  };
  if (req.method() != http::verb::get) return error(http::status::method_not_allowed, "only GET");
  const std::string target(req.target());
  const std::size_t q = target.find('?');
  const std::string path = target.substr(0, q);
  const std::string query = q == std::string::npos ? "" : target.substr(q + 1);
  if (path == "/api/status") {
    return reply(http::status::ok, "application/json",
                 Dump(nlohmann::json{{"status", s.frames->StatusJson()}, {"timeline", s.frames->Timeline()}}));
  }
  if (path == "/api/frames") {
    std::int64_t from = 0, count = 1;
    const std::string f = QueryValue(query, "from"), c = QueryValue(query, "count");
    if (!ParseInt(f, from) || (!c.empty() && !ParseInt(c, count))) {
      return error(http::status::bad_request, "frames: from=N (and count=M) as whole numbers");
    }
    return reply(http::status::ok, "application/json", FramesMessage(*s.frames, from, count));
  }
  if (path == "/api/beliefs") {
    const std::string t = QueryValue(query, "t");
    char* end = nullptr;
    const double at = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(at)) return error(http::status::bad_request, "beliefs: t=GAME_TIME in seconds");
    const nlohmann::json beliefs = s.options.beliefs ? s.options.beliefs->At(at) : nlohmann::json::array();
    return reply(http::status::ok, "application/json", Dump(nlohmann::json{{"t", at}, {"beliefs", beliefs}}));
  }
  if (path == "/api/drawings") {
    return reply(http::status::ok, "application/json",
                 Dump(s.drawings ? s.drawings->Shown() : nlohmann::json{{"version", 0}, {"sets", nlohmann::json::object()}}));
  }
  // A static file of the web folder, never outside it: no "..", no "//" (an absolute path would replace
  // the root), and what it names must be a regular file under the root.
  if (path.empty() || path[0] != '/' || path.find("..") != std::string::npos || path.find("//") != std::string::npos ||
      path.find('\\') != std::string::npos) {
    return error(http::status::bad_request, "bad path");
  }
  std::filesystem::path file = (s.web_root / (path == "/" ? std::string("index.html") : path.substr(1))).lexically_normal();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) file /= "index.html";
  const std::string root = s.web_root.string() + "/";
  if (file.string().compare(0, root.size(), root) != 0 || !std::filesystem::is_regular_file(file, ec)) {
    return error(http::status::not_found, "not in the viewer's folder");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) return error(http::status::not_found, "not in the viewer's folder");
  std::ostringstream body;
  body << in.rdbuf();
  return reply(http::status::ok, ContentType(file), body.str());
}

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, ViewServer::Impl& s) : ws_(std::move(socket)), timer_(ws_.get_executor()), s_(s) {}

  void Start(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(64 * 1024);  // the page sends nothing large; a bigger message closes the socket
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      // A live game pushes from its newest frame on; a replay's frames are fetched by the page.
      const FrameStore::Status st = self->s_.frames->status();
      self->sent_frames_ = st.live ? std::max<std::int64_t>(0, st.frames - 1) : st.frames;
      self->Read();
      self->Tick();
    });
  }

 private:
  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->closed_ = true;
        self->timer_.cancel();
        return;
      }
      self->buffer_.consume(self->buffer_.size());  // the page sends nothing the server needs
      self->Read();
    });
  }

  void Tick() {
    if (closed_) return;
    try {
      Poll();
    } catch (const std::exception& e) {  // never out of the io thread: this client is closed, the rest go on
      std::fprintf(stderr, "nomo-view: a WebSocket client dropped: %s\n", e.what());
      closed_ = true;
      return;
    }
    timer_.expires_after(std::chrono::milliseconds(40));
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->Tick();
    });
  }

  void Poll() {
    const FrameStore::Status st = s_.frames->status();
    if (st.frames != status_frames_ || st.done != status_done_) {
      const auto now = std::chrono::steady_clock::now();
      if (st.done != status_done_ || now - status_sent_ > std::chrono::milliseconds(500)) {
        nlohmann::json j = {{"type", "status"}, {"status", s_.frames->StatusJson()}, {"timeline", s_.frames->Timeline()}};
        if (Send(Dump(j))) {  // a full queue: tried again next tick, so the last status is never lost
          status_frames_ = st.frames;
          status_done_ = st.done;
          status_sent_ = now;
        }
      }
    }
    if (st.live && st.frames > sent_frames_) {
      if (queue_.size() < kMaxQueuedMessages / 2) {
        Send(FramesMessage(*s_.frames, sent_frames_, st.frames - sent_frames_, "frames"));
      }
      sent_frames_ = st.frames;
    }
    if (s_.drawings && s_.drawings->version() != drawing_version_ && queue_.size() < kMaxQueuedMessages / 2) {
      nlohmann::json j = s_.drawings->Shown();
      j["type"] = "draw";
      if (Send(Dump(j))) drawing_version_ = j["version"].get<std::int64_t>();
    }
  }

  bool Send(std::string message) {
    if (queue_.size() >= kMaxQueuedMessages) return false;
    queue_.push_back(std::move(message));
    if (queue_.size() == 1) Write();
    return true;
  }

  void Write() {
    ws_.text(true);
    ws_.async_write(net::buffer(queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->closed_ = true;
        return;
      }
      self->queue_.pop_front();
      if (!self->queue_.empty()) self->Write();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  net::steady_timer timer_;
  ViewServer::Impl& s_;
  beast::flat_buffer buffer_;
  std::deque<std::string> queue_;
  bool closed_ = false;
  std::int64_t sent_frames_ = 0, status_frames_ = -1, drawing_version_ = 0;
  bool status_done_ = false;
  std::chrono::steady_clock::time_point status_sent_{};
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, ViewServer::Impl& s) : stream_(std::move(socket)), s_(s) {}
  void Start() { Read(); }

 private:
  void Read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      if (websocket::is_upgrade(self->req_)) {
        if (self->req_.target() != "/ws") return;
        self->stream_.expires_never();
        std::make_shared<WsSession>(self->stream_.release_socket(), self->s_)->Start(std::move(self->req_));
        return;
      }
      try {
        self->res_ = std::make_shared<http::response<http::string_body>>(Respond(self->s_, self->req_));
      } catch (const std::exception& e) {
        http::response<http::string_body> res{http::status::internal_server_error, self->req_.version()};
        res.set(http::field::content_type, "text/plain");
        res.keep_alive(false);
        res.body() = std::string("nomo-view: ") + e.what();
        res.prepare_payload();
        self->res_ = std::make_shared<http::response<http::string_body>>(std::move(res));
      }
      http::async_write(self->stream_, *self->res_, [self](beast::error_code ec2, std::size_t) {
        if (ec2 || !self->res_->keep_alive()) {
          beast::error_code ignored;
          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->Read();
      });
    });
  }
  beast::tcp_stream stream_;
  ViewServer::Impl& s_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
  std::shared_ptr<http::response<http::string_body>> res_;
};

void Accept(ViewServer::Impl& s) {
  s.acceptor.async_accept(net::make_strand(s.io), [&s](beast::error_code ec, tcp::socket socket) {
    if (!ec) std::make_shared<HttpSession>(std::move(socket), s)->Start();
    if (!s.acceptor.is_open()) return;
    if (!ec) {
      Accept(s);
      return;
    }
    // Out of file descriptors and the like: try again shortly instead of spinning.
    auto timer = std::make_shared<net::steady_timer>(s.io, std::chrono::milliseconds(100));
    timer->async_wait([&s, timer](beast::error_code) { Accept(s); });
  });
}

}  // namespace

ViewServer::ViewServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ViewServer::~ViewServer() = default;

Result<std::unique_ptr<ViewServer>> ViewServer::Start(const ServerOptions& options, FrameStore& frames, DrawingBoard* drawings) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->frames = &frames;
  impl->drawings = drawings;
  std::error_code fec;
  impl->web_root = std::filesystem::weakly_canonical(options.web_dir, fec);
  if (fec || !std::filesystem::exists(impl->web_root / "index.html")) {
    return Error{"the viewer's web folder " + options.web_dir + " has no index.html (build it: cmake --build, or --web DIR)"};
  }
  beast::error_code ec;
  const auto address = net::ip::make_address(options.host, ec);
  if (ec) return Error{"--host " + options.host + ": not an address"};
  const tcp::endpoint ep(address, static_cast<unsigned short>(options.port));
  impl->acceptor.open(ep.protocol(), ec);
  if (!ec) impl->acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) impl->acceptor.bind(ep, ec);
  if (!ec) impl->acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return Error{options.host + ":" + std::to_string(options.port) + ": " + ec.message()};
  Accept(*impl);
  return std::unique_ptr<ViewServer>(new ViewServer(std::move(impl)));
}

int ViewServer::port() const { return impl_->acceptor.local_endpoint().port(); }

void ViewServer::Run(const std::atomic<bool>& stop) {
  while (!stop) {
    impl_->io.run_for(std::chrono::milliseconds(100));
    if (impl_->io.stopped()) impl_->io.restart();
  }
}

}  // namespace nomo::view
