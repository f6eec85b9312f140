#pragma once
// The message bus: Protobuf messages (proto/nomo/bus/messages.proto) over ZeroMQ publish/subscribe.
//
// A team's bus is one endpoint in config (config/bus.toml). A proxy (`nomo-bus proxy`, or the one
// nomo-match runs) binds two sockets derived from it: publishers connect to one, subscribers to the
// other, so any number of agents, coaches, recorders and viewers meet without knowing each other.
//   tcp://127.0.0.1:5560  publishers to port 5560, subscribers to 5561
//   ipc:///tmp/nomo-bus   publishers to /tmp/nomo-bus.pub, subscribers to /tmp/nomo-bus.sub
//
// A message is one ZeroMQ frame, the topic, a zero byte, then the Protobuf bytes (one frame, so that
// ZeroMQ's "latest value only" works on it). The topic names the type:
//   /<team>/belief/<unum>  AgentBelief     /<team>/plan  TeamPlan     /truth  GroundTruth
// Publishers never block: past their high-water mark (the proxy not taking messages in) a message is
// dropped and counted; a message sent before any subscriber is there is gone, and the proxy drops what
// a slow subscriber's queue cannot take (uncounted: ZeroMQ does not tell). Subscribers drop and count
// a frame without a topic, bytes that do not parse, an unknown schema version and a time far from the
// reader's.

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <google/protobuf/message.h>
#include <zmq.hpp>

#include "nomo/core/error.h"
#include "nomo/bus/messages.pb.h"

namespace nomo::bus {

// Raised when a reader of the old messages could not read the new ones.
inline constexpr std::uint32_t kSchemaVersion = 1;
// No bus message is near this; a larger frame is refused by the proxy and by subscribers.
inline constexpr std::int64_t kMaxFrameBytes = 1 << 20;
// The proxy's queues, in messages, towards each subscriber and from its publishers.
inline constexpr int kProxyHighWaterMark = 10000;
// A recorder's or a replay's queue, in messages: they would rather queue than lose (a whole match's
// bus is about 600 messages a second).
inline constexpr int kRecorderHighWaterMark = 100000;

enum class Kind : std::uint8_t { kBelief, kPlan, kTruth };

std::string BeliefTopic(std::string_view team, int unum);
std::string BeliefPrefix(std::string_view team);  // every agent of the team
std::string PlanTopic(std::string_view team);
std::string TruthTopic();
std::optional<Kind> KindOfTopic(std::string_view topic);
// The message type of a kind (for decoding, and for the recordings' schemas).
const google::protobuf::Descriptor* DescriptorOf(Kind kind);
std::unique_ptr<google::protobuf::Message> NewMessage(Kind kind);

struct Endpoints {
  std::string publish;    // where publishers connect (the proxy's XSUB binds)
  std::string subscribe;  // where subscribers connect (the proxy's XPUB binds)
};
// tcp://HOST:PORT, ipc://PATH or inproc://NAME; an error naming the endpoint otherwise.
Result<Endpoints> ParseEndpoint(const std::string& endpoint);

// A team's endpoint from the buses' config file (config/bus.toml): its own, else the default with
// {team} replaced by its name; checked with ParseEndpoint, errors naming the file and key.
Result<std::string> TeamEndpoint(const std::string& file, const std::string& team);

struct Counters {
  std::uint64_t published = 0;        // handed to ZeroMQ (sent on, or gone when nobody subscribes)
  std::uint64_t publish_dropped = 0;  // the high-water mark was reached (the proxy not keeping up)
  std::uint64_t received = 0;         // accepted
  std::uint64_t dropped_malformed = 0;   // no topic, or a topic of no known type
  std::uint64_t dropped_unparsable = 0;  // the bytes are not the topic's message
  std::uint64_t dropped_version = 0;     // another schema version
  std::uint64_t dropped_time = 0;        // a time too far from the reader's
  std::uint64_t dropped() const { return dropped_malformed + dropped_unparsable + dropped_version + dropped_time; }
};
std::string CountersText(const Counters& c);

// One process's ZeroMQ context (its I/O thread); publishers and subscribers of the process share it.
zmq::context_t& Context();

class Publisher {
 public:
  // `sender` goes into every header ("NomoFC/7"). `high_water_mark`: messages queued at most.
  static Result<std::unique_ptr<Publisher>> Connect(const std::string& endpoint, std::string sender, int high_water_mark = 1000);
  // Fills the message's header (schema version, time, sender, sequence) and sends it; false when it
  // was dropped at the high-water mark. The message must be one of the bus's (field 1 its Header).
  bool Publish(const std::string& topic, google::protobuf::Message& message, double sim_time_s);
  // A frame as it is: replays (the header already filled) and tests (garbage).
  bool PublishRaw(std::string_view topic, std::string_view payload);
  // Waits until a subscriber's subscription has reached us (through the proxy) or `timeout_ms` has
  // passed; true when one has. What is published before that is gone.
  bool WaitForSubscriber(int timeout_ms);
  const Counters& counters() const { return counters_; }
  const std::string& sender() const { return sender_; }

 private:
  Publisher(zmq::socket_t socket, std::string sender) : socket_(std::move(socket)), sender_(std::move(sender)) {}
  void ReadSubscriptions();
  bool Send(zmq::message_t& frame);
  zmq::socket_t socket_;
  std::string sender_;
  std::uint64_t sequence_ = 0;
  bool subscribed_ = false;
  Counters counters_;
};

struct Received {
  std::string topic;
  Kind kind = Kind::kBelief;
  std::unique_ptr<google::protobuf::Message> message;
  Header header;
  std::string payload;  // the Protobuf bytes as received (recorders keep them as they are)
};

struct SubscriberOptions {
  std::vector<std::string> prefixes = {""};  // topics starting with one of these ("" is every topic)
  // Latest value only: the socket keeps one message, the newest (ZeroMQ's conflate; meant for one
  // topic, e.g. an agent's team plan).
  bool conflate = false;
  int high_water_mark = 1000;
  double max_time_skew_s = 5.0;  // a message this far from the reader's time is dropped
  bool check_time = true;
};

class Subscriber {
 public:
  static Result<std::unique_ptr<Subscriber>> Connect(const std::string& endpoint, const SubscriberOptions& options = {});
  // The next good message within `timeout_ms` (0: only what has arrived; -1: wait), the bad ones
  // before it counted and dropped. `now_s` is the reader's simulation time for the time check (NaN:
  // no check).
  std::optional<Received> Receive(int timeout_ms, double now_s = std::nan(""));
  const Counters& counters() const { return counters_; }
  zmq::socket_t& socket() { return socket_; }

 private:
  Subscriber(zmq::socket_t socket, SubscriberOptions options) : socket_(std::move(socket)), options_(std::move(options)) {}
  std::optional<Received> Decode(const zmq::message_t& frame, double now_s);
  zmq::socket_t socket_;
  SubscriberOptions options_;
  Counters counters_;
};

// The meeting point of a bus: binds both of the endpoint's sockets and forwards between them on its
// own thread until destroyed.
class Proxy {
 public:
  static Result<std::unique_ptr<Proxy>> Start(const std::string& endpoint);
  ~Proxy();
  Proxy(const Proxy&) = delete;
  Proxy& operator=(const Proxy&) = delete;
  const Endpoints& endpoints() const { return endpoints_; }

 private:
  Proxy() = default;
  Endpoints endpoints_;
  std::string control_;
  std::shared_ptr<std::atomic<bool>> finished_ = std::make_shared<std::atomic<bool>>(false);
  zmq::socket_t control_socket_;
  std::thread thread_;
};

}  // namespace nomo::bus
