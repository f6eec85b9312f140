#include "nomo/bus/bus.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstring>

#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "nomo/core/config.h"

namespace nomo::bus {

namespace {
std::string TeamTopic(std::string_view team, std::string_view rest) {
  std::string t;
  t.reserve(team.size() + rest.size() + 1);
  t.append("/").append(team).append(rest);
  return t;
}
}  // namespace

std::string BeliefTopic(std::string_view team, int unum) { return TeamTopic(team, "/belief/").append(std::to_string(unum)); }
std::string BeliefPrefix(std::string_view team) { return TeamTopic(team, "/belief/"); }
std::string PlanTopic(std::string_view team) { return TeamTopic(team, "/plan"); }
std::string TruthTopic() { return "/truth"; }

std::optional<Kind> KindOfTopic(std::string_view topic) {
  if (topic == "/truth") return Kind::kTruth;
  if (topic.size() < 2 || topic[0] != '/') return std::nullopt;
  const std::size_t slash = topic.find('/', 1);
  if (slash == std::string_view::npos || slash == 1) return std::nullopt;
  const std::string_view rest = topic.substr(slash);
  if (rest == "/plan") return Kind::kPlan;
  if (rest.substr(0, 8) == "/belief/" && rest.size() > 8) {
    int unum = 0;
    const char* end = rest.data() + rest.size();
    const auto [p, ec] = std::from_chars(rest.data() + 8, end, unum);
    if (ec == std::errc() && p == end && unum >= 1 && unum <= 11) return Kind::kBelief;
  }
  return std::nullopt;
}

const google::protobuf::Descriptor* DescriptorOf(Kind kind) {
  switch (kind) {
    case Kind::kBelief: return AgentBelief::descriptor();
    case Kind::kPlan: return TeamPlan::descriptor();
    case Kind::kTruth: return GroundTruth::descriptor();
  }
  return nullptr;
}

std::unique_ptr<google::protobuf::Message> NewMessage(Kind kind) {
  switch (kind) {
    case Kind::kBelief: return std::make_unique<AgentBelief>();
    case Kind::kPlan: return std::make_unique<TeamPlan>();
    case Kind::kTruth: return std::make_unique<GroundTruth>();
  }
  return nullptr;
}

Result<Endpoints> ParseEndpoint(const std::string& endpoint) {
  const auto bad = [&](const std::string& why) { return Error{"bus endpoint \"" + endpoint + "\": " + why}; };
  if (endpoint.rfind("tcp://", 0) == 0) {
    const std::size_t colon = endpoint.rfind(':');
    if (colon == std::string::npos || colon < 6) return bad("expected tcp://HOST:PORT");
    int port = 0;
    const char* begin = endpoint.data() + colon + 1;
    const char* end = endpoint.data() + endpoint.size();
    const auto [p, ec] = std::from_chars(begin, end, port);
    if (ec != std::errc() || p != end || port < 1 || port > 65534) return bad("the port must be a number 1..65534 (it and the next one are used)");
    const std::string host = endpoint.substr(6, colon - 6);
    if (host.empty()) return bad("no host");
    return Endpoints{"tcp://" + host + ":" + std::to_string(port), "tcp://" + host + ":" + std::to_string(port + 1)};
  }
  for (const char* scheme : {"ipc://", "inproc://"}) {
    if (endpoint.rfind(scheme, 0) == 0) {
      if (endpoint.size() == std::strlen(scheme)) return bad("no path");
      return Endpoints{endpoint + ".pub", endpoint + ".sub"};
    }
  }
  return bad("expected tcp://HOST:PORT, ipc://PATH or inproc://NAME");
}

Result<std::string> TeamEndpoint(const std::string& file, const std::string& team) {
  auto doc = ConfigDocument::Load(file);
  if (!doc) return doc.error();
  ConfigTable root = (*doc)->Root();
  std::string endpoint = root.String("default");
  if (root.Has("teams")) {
    ConfigTable teams = root.Table("teams");
    for (const std::string& name : teams.Keys()) {
      const std::string e = teams.String(name);
      if (name == team) endpoint = e;
    }
  }
  for (std::size_t at = endpoint.find("{team}"); at != std::string::npos; at = endpoint.find("{team}", at + team.size())) endpoint.replace(at, 6, team);
  if (auto st = (*doc)->Finish(); !st) return st.error();
  if (auto e = ParseEndpoint(endpoint); !e) return Error{file + ": team \"" + team + "\": " + e.error().message};
  return endpoint;
}

std::string CountersText(const Counters& c) {
  return "published " + std::to_string(c.published) + ", dropped at the high-water mark " + std::to_string(c.publish_dropped) +
         ", received " + std::to_string(c.received) + ", dropped: " + std::to_string(c.dropped_malformed) + " malformed, " +
         std::to_string(c.dropped_unparsable) + " unparsable, " + std::to_string(c.dropped_version) + " of another version, " +
         std::to_string(c.dropped_time) + " out of time";
}

zmq::context_t& Context() {
  static zmq::context_t context(1);
  return context;
}

namespace {

// Field 1 of every bus message is its Header.
Header* MutableHeader(google::protobuf::Message& m) {
  const google::protobuf::FieldDescriptor* f = m.GetDescriptor()->FindFieldByNumber(1);
  if (!f || f->message_type() != Header::descriptor()) return nullptr;
  return static_cast<Header*>(m.GetReflection()->MutableMessage(&m, f));
}
const Header* HeaderOf(const google::protobuf::Message& m) {
  const google::protobuf::FieldDescriptor* f = m.GetDescriptor()->FindFieldByNumber(1);
  if (!f || f->message_type() != Header::descriptor()) return nullptr;
  return static_cast<const Header*>(&m.GetReflection()->GetMessage(m, f));
}

}  // namespace

Result<std::unique_ptr<Publisher>> Publisher::Connect(const std::string& endpoint, std::string sender, int high_water_mark) {
  auto e = ParseEndpoint(endpoint);
  if (!e) return e.error();
  try {
    // XPUB with no-drop: past the high-water mark a send fails at once (counted) instead of the
    // message vanishing unseen, as on a PUB socket.
    zmq::socket_t s(Context(), zmq::socket_type::xpub);
    s.set(zmq::sockopt::sndhwm, high_water_mark);
    s.set(zmq::sockopt::xpub_nodrop, true);
    s.set(zmq::sockopt::linger, 0);
    s.connect(e->publish);
    return std::unique_ptr<Publisher>(new Publisher(std::move(s), std::move(sender)));
  } catch (const zmq::error_t& x) {
    return Error{"bus endpoint \"" + endpoint + "\": " + x.what()};
  }
}

void Publisher::ReadSubscriptions() {
  // An XPUB socket hears its subscribers' subscriptions: read and let go, so they never pile up.
  if ((counters_.published + counters_.publish_dropped) % 64 != 0) return;
  try {
    zmq::message_t subscription;
    while (socket_.recv(subscription, zmq::recv_flags::dontwait)) subscribed_ = true;
  } catch (const zmq::error_t&) {
  }
}

bool Publisher::Send(zmq::message_t& frame) {
  try {
    if (socket_.send(frame, zmq::send_flags::dontwait)) {
      ++counters_.published;
      return true;
    }
  } catch (const zmq::error_t&) {
  }
  ++counters_.publish_dropped;
  return false;
}

bool Publisher::PublishRaw(std::string_view topic, std::string_view payload) {
  ReadSubscriptions();
  zmq::message_t frame(topic.size() + 1 + payload.size());
  auto* bytes = static_cast<char*>(frame.data());
  std::memcpy(bytes, topic.data(), topic.size());
  bytes[topic.size()] = '\0';
  if (!payload.empty()) std::memcpy(bytes + topic.size() + 1, payload.data(), payload.size());
  return Send(frame);
}

bool Publisher::WaitForSubscriber(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!subscribed_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    try {
      if (zmq::poll(&item, 1, left) == 0) return false;
      zmq::message_t subscription;
      if (socket_.recv(subscription, zmq::recv_flags::dontwait) && subscription.size() > 0 &&
          static_cast<const unsigned char*>(subscription.data())[0] == 1) {
        subscribed_ = true;
      }
    } catch (const zmq::error_t&) {
      return false;
    }
  }
  return true;
}

bool Publisher::Publish(const std::string& topic, google::protobuf::Message& message, double sim_time_s) {
  Header* h = MutableHeader(message);
  NOMO_CHECK(h != nullptr);  // a bus message has its Header first: a caller's bug otherwise
  h->set_schema_version(kSchemaVersion);
  h->set_sim_time_s(sim_time_s);
  h->set_sender(sender_);
  h->set_sequence(++sequence_);
  ReadSubscriptions();
  // Serialized straight into the frame (one allocation a message, ZeroMQ's).
  const std::size_t size = message.ByteSizeLong();
  zmq::message_t frame(topic.size() + 1 + size);
  auto* bytes = static_cast<char*>(frame.data());
  std::memcpy(bytes, topic.data(), topic.size());
  bytes[topic.size()] = '\0';
  message.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(bytes + topic.size() + 1));
  return Send(frame);
}

Result<std::unique_ptr<Subscriber>> Subscriber::Connect(const std::string& endpoint, const SubscriberOptions& options) {
  auto e = ParseEndpoint(endpoint);
  if (!e) return e.error();
  try {
    zmq::socket_t s(Context(), zmq::socket_type::sub);
    s.set(zmq::sockopt::rcvhwm, options.high_water_mark);
    s.set(zmq::sockopt::linger, 0);
    s.set(zmq::sockopt::maxmsgsize, kMaxFrameBytes);
    if (options.conflate) s.set(zmq::sockopt::conflate, 1);
    for (const std::string& p : options.prefixes) s.set(zmq::sockopt::subscribe, p);
    s.connect(e->subscribe);
    return std::unique_ptr<Subscriber>(new Subscriber(std::move(s), options));
  } catch (const zmq::error_t& x) {
    return Error{"bus endpoint \"" + endpoint + "\": " + x.what()};
  }
}

std::optional<Received> Subscriber::Decode(const zmq::message_t& frame, double now_s) {
  const auto* bytes = static_cast<const char*>(frame.data());
  const std::size_t n = frame.size();
  const void* zero = std::memchr(bytes, '\0', n);
  if (!zero) {
    ++counters_.dropped_malformed;
    return std::nullopt;
  }
  const std::size_t topic_size = static_cast<std::size_t>(static_cast<const char*>(zero) - bytes);
  Received r;
  r.topic.assign(bytes, topic_size);
  const std::optional<Kind> kind = KindOfTopic(r.topic);
  if (!kind) {
    ++counters_.dropped_malformed;
    return std::nullopt;
  }
  r.kind = *kind;
  r.payload.assign(bytes + topic_size + 1, n - topic_size - 1);
  r.message = NewMessage(*kind);
  if (!r.message->ParseFromString(r.payload)) {
    ++counters_.dropped_unparsable;
    return std::nullopt;
  }
  const Header* h = HeaderOf(*r.message);
  if (!h || h->schema_version() != kSchemaVersion) {
    ++counters_.dropped_version;
    return std::nullopt;
  }
  if (options_.check_time && (!std::isfinite(h->sim_time_s()) ||
                              (!std::isnan(now_s) && std::abs(h->sim_time_s() - now_s) > options_.max_time_skew_s))) {
    ++counters_.dropped_time;
    return std::nullopt;
  }
  r.header = *h;
  ++counters_.received;
  return r;
}

std::optional<Received> Subscriber::Receive(int timeout_ms, double now_s) {
  // The timeout is a deadline: frames that are dropped do not restart it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(timeout_ms, 0));
  for (;;) {
    zmq::message_t frame;
    try {
      zmq::recv_result_t got = socket_.recv(frame, zmq::recv_flags::dontwait);
      if (!got) {
        if (timeout_ms == 0) return std::nullopt;
        long wait_ms = -1;
        if (timeout_ms > 0) {
          wait_ms = static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
          if (wait_ms <= 0) return std::nullopt;
        }
        zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
        if (zmq::poll(&item, 1, std::chrono::milliseconds(wait_ms)) == 0) return std::nullopt;
        got = socket_.recv(frame, zmq::recv_flags::dontwait);
        if (!got) continue;
      }
    } catch (const zmq::error_t&) {
      return std::nullopt;  // interrupted or shutting down: nothing
    }
    // A multi-part message is not ours: its parts are read and dropped one by one.
    if (std::optional<Received> r = Decode(frame, now_s)) return r;
    if (timeout_ms > 0 && std::chrono::steady_clock::now() >= deadline) return std::nullopt;
  }
}

namespace {

// Whether something already listens on an ipc:// path (binding would silently take it over).
bool IpcInUse(const std::string& endpoint) {
  const std::string path = endpoint.substr(6);
  sockaddr_un addr{};
  if (path.size() >= sizeof(addr.sun_path)) return false;
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  if (fd < 0) return false;
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const bool listening = ::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0;
  ::close(fd);
  return listening;
}

}  // namespace

Result<std::unique_ptr<Proxy>> Proxy::Start(const std::string& endpoint) {
  auto e = ParseEndpoint(endpoint);
  if (!e) return e.error();
  for (const std::string& side : {e->publish, e->subscribe}) {
    if (side.rfind("ipc://", 0) == 0 && IpcInUse(side)) return Error{"bus endpoint \"" + endpoint + "\": " + side + " is in use by another proxy"};
  }
  static std::atomic<int> next{0};
  std::unique_ptr<Proxy> p(new Proxy());
  p->endpoints_ = *e;
  p->control_ = "inproc://nomo-bus-proxy-control-" + std::to_string(next++);
  try {
    auto frontend = std::make_shared<zmq::socket_t>(Context(), zmq::socket_type::xsub);
    auto backend = std::make_shared<zmq::socket_t>(Context(), zmq::socket_type::xpub);
    auto control = std::make_shared<zmq::socket_t>(Context(), zmq::socket_type::pair);
    for (zmq::socket_t* s : {frontend.get(), backend.get(), control.get()}) s->set(zmq::sockopt::linger, 0);
    // Bounded both ways: a slow subscriber loses messages here (the proxy never blocks), and no
    // frame larger than kMaxFrameBytes is taken in.
    frontend->set(zmq::sockopt::rcvhwm, kProxyHighWaterMark);
    frontend->set(zmq::sockopt::maxmsgsize, kMaxFrameBytes);
    backend->set(zmq::sockopt::sndhwm, kProxyHighWaterMark);
    frontend->bind(e->publish);
    backend->bind(e->subscribe);
    control->bind(p->control_);
    p->control_socket_ = zmq::socket_t(Context(), zmq::socket_type::pair);
    p->control_socket_.set(zmq::sockopt::linger, 0);
    p->control_socket_.connect(p->control_);
    // The proxy's thread takes no signals (they are the process's main thread's to handle): a signal
    // there would end the proxy and with it the bus.
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    auto finished = p->finished_;
    p->thread_ = std::thread([frontend, backend, control, finished] {
      for (;;) {
        try {
          zmq::proxy_steerable(zmq::socket_ref(*frontend), zmq::socket_ref(*backend), zmq::socket_ref(), zmq::socket_ref(*control));
          break;  // terminated
        } catch (const zmq::error_t& x) {
          if (x.num() != EINTR) break;
        }
      }
      *finished = true;
      frontend->close();
      backend->close();
      control->close();
    });
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
  } catch (const zmq::error_t& x) {
    return Error{"bus endpoint \"" + endpoint + "\": cannot bind: " + x.what()};
  }
  return p;
}

Proxy::~Proxy() {
  if (thread_.joinable()) {
    if (!*finished_) {
      try {
        control_socket_.send(zmq::str_buffer("TERMINATE"), zmq::send_flags::dontwait);
      } catch (const zmq::error_t&) {
      }
    }
    thread_.join();
  }
}

}  // namespace nomo::bus
