#pragma once
// Bus recordings as MCAP files (mcap.h) that Foxglove Studio and the mcap command line open as they
// are: one channel per topic, message encoding "protobuf", each channel's schema the message's
// FileDescriptorSet (encoding "protobuf", named by the message's full name). A message's log and
// publish times are its header's simulation time (ns), so a replay runs at the game's pace.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "nomo/bus/bus.h"
#include "nomo/bus/mcap.h"
#include "nomo/core/error.h"

namespace nomo::bus {

// The FileDescriptorSet of a message type: its file and every file it imports, serialized.
std::string SchemaOf(const google::protobuf::Descriptor* d);

class Recorder {
 public:
  static Result<std::unique_ptr<Recorder>> Open(const std::string& path);
  // Records one message as it was received (its bytes as they came).
  Status Record(const Received& r);
  Status Record(const std::string& topic, Kind kind, const std::string& payload, double sim_time_s);
  Status Close();
  std::uint64_t messages() const { return messages_; }

 private:
  explicit Recorder(std::unique_ptr<mcap::Writer> w) : writer_(std::move(w)) {}
  std::unique_ptr<mcap::Writer> writer_;
  std::map<Kind, std::uint16_t> schemas_;
  std::map<std::string, std::uint16_t> channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t messages_ = 0;
};

// One recorded message: its topic, kind, bytes and simulation time.
struct RecordedMessage {
  std::string topic;
  Kind kind = Kind::kBelief;
  std::string payload;
  double sim_time_s = 0.0;
};

// Reads a recording back in file order; a channel whose topic is not a bus topic, or a schema that is
// not the bus's, is an error naming it.
class Playback {
 public:
  static Result<std::unique_ptr<Playback>> Open(const std::string& path);
  Result<std::optional<RecordedMessage>> Next();

 private:
  explicit Playback(std::unique_ptr<mcap::Reader> r, std::string path) : reader_(std::move(r)), path_(std::move(path)) {}
  std::unique_ptr<mcap::Reader> reader_;
  std::string path_;
};

}  // namespace nomo::bus
