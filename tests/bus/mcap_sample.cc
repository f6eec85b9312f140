// nomo_mcap_sample OUT.mcap OUT.json: writes a deterministic recording with nomo::bus::mcap::Writer and, as JSON, what
// a reader must find in it. tests/bus/mcap_reference/check.mjs reads both with the reference TypeScript reader.
//
// The content is chosen to catch encoding slips: schema data with every byte value, metadata with quotes and UTF-8,
// times above 2^53 (wrong if read as doubles), sequence numbers that wrap past 2^32, equal log times, empty messages
// and messages above 64 KiB so the file has several chunks.

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "nomo/bus/mcap.h"
#include "nomo/bus/recording.h"

namespace {

using nomo::bus::mcap::Message;
using nomo::bus::mcap::Writer;

// splitmix64: fixed output on every platform, unlike the standard distributions.
class SampleRandom {
 public:
  explicit SampleRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t Below(std::uint64_t bound) { return Next() % bound; }

 private:
  std::uint64_t state_;
};

// FNV-1a 64, recomputed with BigInt in check.mjs.
std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (const char c : bytes) {
    hash ^= static_cast<std::uint8_t>(c);
    hash *= 0x100000001B3ull;
  }
  return hash;
}

std::string Hex(std::string_view bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string text;
  text.reserve(bytes.size() * 2);
  for (const char c : bytes) {
    const auto b = static_cast<std::uint8_t>(c);
    text += kDigits[b >> 4];
    text += kDigits[b & 0x0Fu];
  }
  return text;
}

std::string Hex64(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// JSON string literal; bytes >= 0x80 pass through (the inputs are valid UTF-8).
std::string Quote(std::string_view text) {
  std::string quoted = "\"";
  for (const char c : text) {
    const auto b = static_cast<std::uint8_t>(c);
    if (c == '"' || c == '\\') {
      quoted += '\\';
      quoted += c;
    } else if (b < 0x20) {
      char escape[7];
      std::snprintf(escape, sizeof(escape), "\\u%04x", b);
      quoted += escape;
    } else {
      quoted += c;
    }
  }
  return quoted + "\"";
}

// The expected JSON of any MCAP file, as our reader reads it.
int Describe(const std::string& mcap_path, const std::string& json_path) {
  auto reader = nomo::bus::mcap::Reader::Open(mcap_path);
  if (!reader) {
    std::cerr << reader.error().message << "\n";
    return 1;
  }
  std::string messages_json;
  nomo::bus::mcap::Message m;
  for (bool first = true;; first = false) {
    auto more = (*reader)->Next(m);
    if (!more) {
      std::cerr << more.error().message << "\n";
      return 1;
    }
    if (!*more) break;
    if (!first) messages_json += ",\n";
    messages_json += "    {\"channel_id\": " + std::to_string(m.channel_id) + ", \"sequence\": " + std::to_string(m.sequence) +
                     ", \"log_time\": \"" + std::to_string(m.log_time_ns) + "\", \"publish_time\": \"" + std::to_string(m.publish_time_ns) +
                     "\", \"size\": " + std::to_string(m.data.size()) + ", \"fnv1a64\": \"" + Hex64(Fnv1a64(m.data)) + "\"}";
  }
  std::string json = "{\n  \"profile\": " + Quote((*reader)->profile()) + ",\n  \"library\": " + Quote((*reader)->library()) +
                     ",\n  \"schemas\": [\n";
  std::size_t i = 0;
  for (const auto& [id, sc] : (*reader)->schemas()) {
    json += "    {\"id\": " + std::to_string(id) + ", \"name\": " + Quote(sc.name) + ", \"encoding\": " + Quote(sc.encoding) +
            ", \"data_hex\": \"" + Hex(sc.data) + "\"}";
    json += ++i < (*reader)->schemas().size() ? ",\n" : "\n";
  }
  json += "  ],\n  \"channels\": [\n";
  i = 0;
  for (const auto& [id, c] : (*reader)->channels()) {
    std::string metadata;
    for (const auto& [key, value] : c.metadata) metadata += (metadata.empty() ? "" : ", ") + Quote(key) + ": " + Quote(value);
    json += "    {\"id\": " + std::to_string(id) + ", \"schema_id\": " + std::to_string(c.schema_id) + ", \"topic\": " + Quote(c.topic) +
            ", \"message_encoding\": " + Quote(c.message_encoding) + ", \"metadata\": {" + metadata + "}}";
    json += ++i < (*reader)->channels().size() ? ",\n" : "\n";
  }
  json += "  ],\n  \"messages\": [\n" + messages_json + "\n  ]\n}\n";
  std::ofstream out(json_path, std::ios::binary | std::ios::trunc);
  out << json;
  return out ? 0 : 1;
}

// A bus recording as nomo-bus record writes one: beliefs of eleven agents, plans, the ground truth.
int BusRecording(const std::string& mcap_path) {
  auto rec = nomo::bus::Recorder::Open(mcap_path);
  if (!rec) {
    std::cerr << rec.error().message << "\n";
    return 1;
  }
  for (int cycle = 0; cycle < 1500; ++cycle) {
    const double t = 0.02 * cycle;
    for (int u = 1; u <= 11; ++u) {
      nomo::bus::AgentBelief b;
      b.mutable_header()->set_schema_version(nomo::bus::kSchemaVersion);
      b.mutable_header()->set_sim_time_s(t);
      b.mutable_header()->set_sender("NomoFC/" + std::to_string(u));
      b.set_team("NomoFC");
      b.set_unum(static_cast<std::uint32_t>(u));
      b.set_x_m(-10.0 + u + 0.01 * cycle);
      for (int k = 0; k < u; ++k) b.add_players()->set_unum(static_cast<std::uint32_t>(k + 1));
      if (auto st = (*rec)->Record(nomo::bus::BeliefTopic("NomoFC", u), nomo::bus::Kind::kBelief, b.SerializeAsString(), t); !st) {
        std::cerr << st.error().message << "\n";
        return 1;
      }
    }
    if (cycle % 5 == 0) {
      nomo::bus::TeamPlan p;
      p.mutable_header()->set_schema_version(nomo::bus::kSchemaVersion);
      p.mutable_header()->set_sim_time_s(t);
      p.set_ball_player(static_cast<std::uint32_t>(cycle % 10 + 2));
      if (auto st = (*rec)->Record(nomo::bus::PlanTopic("NomoFC"), nomo::bus::Kind::kPlan, p.SerializeAsString(), t); !st) return 1;
      nomo::bus::GroundTruth g;
      g.mutable_header()->set_schema_version(nomo::bus::kSchemaVersion);
      g.mutable_header()->set_sim_time_s(t);
      g.mutable_ball_m()->set_x(0.001 * cycle);
      if (auto st = (*rec)->Record(nomo::bus::TruthTopic(), nomo::bus::Kind::kTruth, g.SerializeAsString(), t); !st) return 1;
    }
  }
  return (*rec)->Close() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--describe") return Describe(argv[2], argv[3]);
  if (argc == 3 && std::string(argv[1]) == "--bus-recording") return BusRecording(argv[2]);
  if (argc != 3) {
    std::cerr << "usage: nomo_mcap_sample OUT.mcap OUT.json | --bus-recording OUT.mcap | --describe IN.mcap OUT.json\n";
    return 2;
  }
  const std::string mcap_path = argv[1];
  const std::string json_path = argv[2];

  auto opened = Writer::Open(mcap_path, "nomo", "nomo-bus mcap_sample");
  if (!opened) {
    std::cerr << opened.error().message << "\n";
    return 1;
  }
  Writer& writer = *opened.value();

  std::string descriptor_bytes;
  for (int i = 0; i < 300; ++i) descriptor_bytes += static_cast<char>(i % 256);
  const std::string json_schema = R"({"type":"object","properties":{"text":{"type":"string"}}})";
  struct SchemaInfo {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  std::vector<SchemaInfo> schemas;
  schemas.push_back({0, "nomo.bus.Sample", "protobuf", descriptor_bytes});
  schemas.push_back({0, "nomo.bus.DebugText", "jsonschema", json_schema});
  for (SchemaInfo& s : schemas) s.id = writer.AddSchema(s.name, s.encoding, s.data);

  struct ChannelInfo {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  std::vector<ChannelInfo> channels;
  channels.push_back({0,
                      schemas[0].id,
                      "/nomo/perception",
                      "protobuf",
                      {{"robot", "nomo-7"}, {"note", "say \"hi\" \\ \xCE\xA9 (ohm)"}, {"", "empty key"}}});
  channels.push_back({0, schemas[0].id, "/nomo/world_state", "protobuf", {}});
  channels.push_back({0, schemas[1].id, "/nomo/debug", "json", {}});
  for (ChannelInfo& c : channels) c.id = writer.AddChannel(c.schema_id, c.topic, c.message_encoding, c.metadata);

  SampleRandom random(20240611);
  std::map<std::uint16_t, std::uint32_t> next_sequence = {
      {channels[0].id, 0}, {channels[1].id, 1000}, {channels[2].id, 4294967000u}};
  std::string messages_json;
  constexpr int kMessageCount = 3000;
  std::uint64_t log_time_ns = 1'700'000'000'123'456'789ull;  // above 2^53
  for (int i = 0; i < kMessageCount; ++i) {
    Message m;
    m.channel_id = channels[random.Below(channels.size())].id;
    m.sequence = next_sequence[m.channel_id]++;
    if (i % 50 != 49) log_time_ns += 1 + random.Below(20'000'000);  // every 50th repeats the last log time
    m.log_time_ns = log_time_ns;
    m.publish_time_ns = log_time_ns - random.Below(5'000'000);
    std::size_t size = static_cast<std::size_t>(random.Below(2000));
    if (i % 97 == 13) size = 65'536 + static_cast<std::size_t>(random.Below(200'000));
    if (i % 500 == 7) size = 0;
    if (m.channel_id == channels[2].id) {
      m.data = "{\"text\":\"message " + std::to_string(i) + "\"}";
      m.data.resize(m.data.size() + size / 8, ' ');
    } else {
      m.data.resize(size);
      for (char& c : m.data) c = static_cast<char>(random.Below(256));
    }
    if (nomo::Status written = writer.Write(m); !written) {
      std::cerr << written.error().message << "\n";
      return 1;
    }
    if (i > 0) messages_json += ",\n";
    messages_json += "    {\"channel_id\": " + std::to_string(m.channel_id) +
                     ", \"sequence\": " + std::to_string(m.sequence) + ", \"log_time\": \"" +
                     std::to_string(m.log_time_ns) + "\", \"publish_time\": \"" + std::to_string(m.publish_time_ns) +
                     "\", \"size\": " + std::to_string(m.data.size()) + ", \"fnv1a64\": \"" + Hex64(Fnv1a64(m.data)) +
                     "\"}";
  }
  if (nomo::Status closed = writer.Close(); !closed) {
    std::cerr << closed.error().message << "\n";
    return 1;
  }

  std::string json = "{\n  \"profile\": \"nomo\",\n  \"library\": \"nomo-bus mcap_sample\",\n  \"schemas\": [\n";
  for (std::size_t i = 0; i < schemas.size(); ++i) {
    const SchemaInfo& s = schemas[i];
    json += "    {\"id\": " + std::to_string(s.id) + ", \"name\": " + Quote(s.name) +
            ", \"encoding\": " + Quote(s.encoding) + ", \"data_hex\": \"" + Hex(s.data) + "\"}";
    json += i + 1 < schemas.size() ? ",\n" : "\n";
  }
  json += "  ],\n  \"channels\": [\n";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const ChannelInfo& c = channels[i];
    std::string metadata;
    for (const auto& [key, value] : c.metadata) {
      metadata += (metadata.empty() ? "" : ", ") + Quote(key) + ": " + Quote(value);
    }
    json += "    {\"id\": " + std::to_string(c.id) + ", \"schema_id\": " + std::to_string(c.schema_id) +
            ", \"topic\": " + Quote(c.topic) + ", \"message_encoding\": " + Quote(c.message_encoding) +
            ", \"metadata\": {" + metadata + "}}";
    json += i + 1 < channels.size() ? ",\n" : "\n";
  }
  json += "  ],\n  \"messages\": [\n" + messages_json + "\n  ]\n}\n";

  std::ofstream out(json_path, std::ios::binary | std::ios::trunc);
  out << json;
  out.close();
  if (!out) {
    std::cerr << json_path << ": cannot write\n";
    return 1;
  }
  return 0;
}
