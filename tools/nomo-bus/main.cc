// nomo-bus: the bus's command line. `proxy` runs a bus's meeting point; `echo` prints its messages;
// `record` writes them to an MCAP file (Foxglove Studio and the mcap command line open it); `replay`
// publishes a recording again with its timing; `cat` prints a recording.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include "nomo/bus/bus.h"
#include "nomo/bus/recording.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

bool TimeUp(Clock::time_point start, double duration_s) {
  return duration_s > 0.0 && std::chrono::duration<double>(Clock::now() - start).count() >= duration_s;
}

int Proxy(const std::string& endpoint) {
  auto proxy = nomo::bus::Proxy::Start(endpoint);
  if (!proxy) {
    std::fprintf(stderr, "nomo-bus proxy: %s\n", proxy.error().message.c_str());
    return 1;
  }
  std::fprintf(stderr, "nomo-bus proxy: publishers to %s, subscribers to %s\n", (*proxy)->endpoints().publish.c_str(),
               (*proxy)->endpoints().subscribe.c_str());
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return 0;
}

// One message as a line: text ("TIME TOPIC fields") or a JSON object.
void PrintMessage(const std::string& topic, double sim_time_s, const google::protobuf::Message& m, bool json) {
  std::string text;
  if (json) {
    google::protobuf::util::JsonPrintOptions o;
    o.preserve_proto_field_names = true;
    (void)google::protobuf::util::MessageToJsonString(m, &text, o);
    std::printf("{\"topic\": \"%s\", \"message\": %s}\n", topic.c_str(), text.c_str());
  } else {
    google::protobuf::TextFormat::Printer p;
    p.SetSingleLineMode(true);
    p.PrintToString(m, &text);
    std::printf("%.3f %s %s\n", sim_time_s, topic.c_str(), text.c_str());
  }
}

int Echo(const std::string& endpoint, const std::vector<std::string>& topics, bool json, long count, double duration_s) {
  nomo::bus::SubscriberOptions so;
  so.prefixes = topics.empty() ? std::vector<std::string>{""} : topics;
  so.check_time = false;  // every message, whatever its time
  auto sub = nomo::bus::Subscriber::Connect(endpoint, so);
  if (!sub) {
    std::fprintf(stderr, "nomo-bus echo: %s\n", sub.error().message.c_str());
    return 1;
  }
  const auto start = Clock::now();
  long printed = 0;
  while (!g_stop && (count <= 0 || printed < count) && !TimeUp(start, duration_s)) {
    const std::optional<nomo::bus::Received> r = (*sub)->Receive(50);
    if (!r) continue;
    PrintMessage(r->topic, r->header.sim_time_s(), *r->message, json);
    std::fflush(stdout);
    ++printed;
  }
  std::fprintf(stderr, "nomo-bus echo: %s\n", nomo::bus::CountersText((*sub)->counters()).c_str());
  return 0;
}

int Record(const std::string& endpoint, const std::string& out, double duration_s) {
  nomo::bus::SubscriberOptions so;
  so.check_time = false;
  so.high_water_mark = nomo::bus::kRecorderHighWaterMark;
  auto sub = nomo::bus::Subscriber::Connect(endpoint, so);
  if (!sub) {
    std::fprintf(stderr, "nomo-bus record: %s\n", sub.error().message.c_str());
    return 1;
  }
  auto rec = nomo::bus::Recorder::Open(out);
  if (!rec) {
    std::fprintf(stderr, "nomo-bus record: %s\n", rec.error().message.c_str());
    return 1;
  }
  const auto start = Clock::now();
  int code = 0;
  while (!g_stop && !TimeUp(start, duration_s)) {
    const std::optional<nomo::bus::Received> r = (*sub)->Receive(50);
    if (!r) continue;
    if (auto st = (*rec)->Record(*r); !st) {
      std::fprintf(stderr, "nomo-bus record: %s\n", st.error().message.c_str());
      code = 1;
      break;
    }
  }
  if (auto st = (*rec)->Close(); !st) {
    std::fprintf(stderr, "nomo-bus record: %s\n", st.error().message.c_str());
    code = 1;
  }
  std::fprintf(stderr, "nomo-bus record: %llu messages to %s; %s\n", static_cast<unsigned long long>((*rec)->messages()), out.c_str(),
               nomo::bus::CountersText((*sub)->counters()).c_str());
  return code;
}

int Cat(const std::string& file, const std::vector<std::string>& topics, bool json) {
  auto play = nomo::bus::Playback::Open(file);
  if (!play) {
    std::fprintf(stderr, "nomo-bus cat: %s\n", play.error().message.c_str());
    return 1;
  }
  for (;;) {
    auto m = (*play)->Next();
    if (!m) {
      std::fprintf(stderr, "nomo-bus cat: %s\n", m.error().message.c_str());
      return 1;
    }
    if (!*m) return 0;
    bool wanted = topics.empty();
    for (const std::string& t : topics) wanted |= (*m)->topic.rfind(t, 0) == 0;
    if (!wanted) continue;
    std::unique_ptr<google::protobuf::Message> message = nomo::bus::NewMessage((*m)->kind);
    if (!message->ParseFromString((*m)->payload)) {
      std::fprintf(stderr, "nomo-bus cat: %s: a message on %s at %.3f s does not parse\n", file.c_str(), (*m)->topic.c_str(), (*m)->sim_time_s);
      return 1;
    }
    PrintMessage((*m)->topic, (*m)->sim_time_s, *message, json);
  }
}

int Replay(const std::string& endpoint, const std::string& file, double rate) {
  auto play = nomo::bus::Playback::Open(file);
  if (!play) {
    std::fprintf(stderr, "nomo-bus replay: %s\n", play.error().message.c_str());
    return 1;
  }
  auto pub = nomo::bus::Publisher::Connect(endpoint, "replay", nomo::bus::kRecorderHighWaterMark);
  if (!pub) {
    std::fprintf(stderr, "nomo-bus replay: %s\n", pub.error().message.c_str());
    return 1;
  }
  // Nothing is sent until someone listens (what is published before is gone).
  if (!(*pub)->WaitForSubscriber(10000)) std::fprintf(stderr, "nomo-bus replay: nobody subscribes to %s after 10 s; replaying anyway\n", endpoint.c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // every subscriber's, not only the first
  const auto start = Clock::now();
  double first_s = -1.0, last_s = 0.0, shift_s = 0.0;
  constexpr double kMaxGapS = 5.0;
  std::uint64_t n = 0;
  while (!g_stop) {
    auto m = (*play)->Next();
    if (!m) {
      std::fprintf(stderr, "nomo-bus replay: %s (after %llu messages)\n", m.error().message.c_str(), static_cast<unsigned long long>(n));
      return 1;
    }
    if (!*m) break;
    if (first_s < 0.0) first_s = last_s = (*m)->sim_time_s;
    if (rate > 0.0) {
      // Its place in the recording, at the rate; a message out of order goes at once, and a gap of
      // more than kMaxGapS in the recording is skipped (a pause of the game is not waited out).
      const double gap = (*m)->sim_time_s - last_s;
      if (gap > kMaxGapS) shift_s += gap - kMaxGapS;
      last_s = std::max(last_s, (*m)->sim_time_s);
      const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(((*m)->sim_time_s - first_s - shift_s) / rate));
      while (!g_stop && Clock::now() < due) std::this_thread::sleep_for(std::min<Clock::duration>(due - Clock::now(), std::chrono::milliseconds(100)));
    }
    (*pub)->PublishRaw((*m)->topic, (*m)->payload);
    ++n;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last ones leave
  std::fprintf(stderr, "nomo-bus replay: %llu messages from %s; %s\n", static_cast<unsigned long long>(n), file.c_str(),
               nomo::bus::CountersText((*pub)->counters()).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nomo-bus: the NomoFC message bus's proxy, echo, recorder and replay"};
  app.require_subcommand(1);
  std::string endpoint, team = "NomoFC", config_dir = NOMO_DEFAULT_CONFIG_DIR;
  app.add_option("--bus", endpoint, "the bus endpoint (tcp://127.0.0.1:PORT, ipc://PATH; default: --team's in CONFIG/bus.toml)");
  app.add_option("--team", team, "the team whose bus it is, from CONFIG/bus.toml")->capture_default_str();
  app.add_option("--config", config_dir, "config folder (bus.toml)")->check(CLI::ExistingDirectory);

  CLI::App* proxy = app.add_subcommand("proxy", "run the bus's meeting point (binds both of the endpoint's sockets)");
  CLI::App* echo = app.add_subcommand("echo", "print messages as text (or JSON lines)");
  std::vector<std::string> topics;
  bool json = false;
  long count = 0;
  double duration_s = 0.0;
  echo->add_option("topics", topics, "topic prefixes, e.g. /NomoFC/plan /NomoFC/belief/ (default: all)");
  echo->add_flag("--json", json, "one JSON object per line");
  echo->add_option("--count", count, "stop after this many messages")->check(CLI::NonNegativeNumber);
  echo->add_option("--duration", duration_s, "stop after this many seconds")->check(CLI::NonNegativeNumber);

  CLI::App* cat = app.add_subcommand("cat", "print a recording's messages (text, or JSON lines)");
  std::string cat_file;
  std::vector<std::string> cat_topics;
  cat->add_option("file", cat_file, "the MCAP recording")->required()->check(CLI::ExistingFile);
  cat->add_option("--topic", cat_topics, "only topics starting with this (repeatable)");
  cat->add_flag("--json", json, "one JSON object per line");

  CLI::App* record = app.add_subcommand("record", "record every topic to an MCAP file");
  std::string out;
  record->add_option("--out", out, "the MCAP file to write")->required();
  record->add_option("--duration", duration_s, "stop after this many seconds (default: at SIGINT/SIGTERM)")->check(CLI::NonNegativeNumber);

  CLI::App* replay = app.add_subcommand("replay", "publish a recording again with its timing");
  std::string file;
  double rate = 1.0;
  replay->add_option("file", file, "the MCAP recording")->required()->check(CLI::ExistingFile);
  replay->add_option("--rate", rate, "speed (1: as recorded, 0: as fast as possible)")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (cat->parsed()) return Cat(cat_file, cat_topics, json);
  if (endpoint.empty()) {
    auto e = nomo::bus::TeamEndpoint(config_dir + "/bus.toml", team);
    if (!e) {
      std::fprintf(stderr, "nomo-bus: %s\n", e.error().message.c_str());
      return 2;
    }
    endpoint = *e;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (proxy->parsed()) return Proxy(endpoint);
  if (echo->parsed()) return Echo(endpoint, topics, json, count, duration_s);
  if (record->parsed()) return Record(endpoint, out, duration_s);
  return Replay(endpoint, file, rate);
}
