#include "nomo/bus/recording.h"

#include <cmath>
#include <set>

#include <google/protobuf/descriptor.pb.h>

namespace nomo::bus {

namespace {

void AddFile(const google::protobuf::FileDescriptor* f, std::set<std::string>& seen, google::protobuf::FileDescriptorSet& set) {
  if (!seen.insert(f->name()).second) return;
  for (int i = 0; i < f->dependency_count(); ++i) AddFile(f->dependency(i), seen, set);  // imports first
  f->CopyTo(set.add_file());
}

// Simulation seconds as MCAP's nanoseconds; a time that is not one (negative, NaN, past 2^63 ns) is 0.
std::uint64_t Nanoseconds(double s) { return s > 0.0 && s < 9.2e9 ? static_cast<std::uint64_t>(std::llround(s * 1e9)) : 0; }

}  // namespace

std::string SchemaOf(const google::protobuf::Descriptor* d) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> seen;
  AddFile(d->file(), seen, set);
  return set.SerializeAsString();
}

Result<std::unique_ptr<Recorder>> Recorder::Open(const std::string& path) {
  auto w = mcap::Writer::Open(path, "", "nomo-bus");
  if (!w) return w.error();
  return std::unique_ptr<Recorder>(new Recorder(std::move(w).value()));
}

Status Recorder::Record(const Received& r) { return Record(r.topic, r.kind, r.payload, r.header.sim_time_s()); }

Status Recorder::Record(const std::string& topic, Kind kind, const std::string& payload, double sim_time_s) {
  auto channel = channels_.find(topic);
  if (channel == channels_.end()) {
    auto schema = schemas_.find(kind);
    if (schema == schemas_.end()) {
      const google::protobuf::Descriptor* d = DescriptorOf(kind);
      schema = schemas_.emplace(kind, writer_->AddSchema(d->full_name(), "protobuf", SchemaOf(d))).first;
    }
    channel = channels_.emplace(topic, writer_->AddChannel(schema->second, topic, "protobuf")).first;
  }
  mcap::Message m;
  m.channel_id = channel->second;
  m.sequence = ++sequence_[channel->second];
  m.log_time_ns = m.publish_time_ns = Nanoseconds(sim_time_s);
  m.data = payload;
  if (auto st = writer_->Write(m); !st) return st;
  ++messages_;
  return Ok{};
}

Status Recorder::Close() { return writer_->Close(); }

Result<std::unique_ptr<Playback>> Playback::Open(const std::string& path) {
  auto r = mcap::Reader::Open(path);
  if (!r) return r.error();
  return std::unique_ptr<Playback>(new Playback(std::move(r).value(), path));
}

Result<std::optional<RecordedMessage>> Playback::Next() {
  mcap::Message m;
  auto more = reader_->Next(m);
  if (!more) return more.error();
  if (!*more) return std::optional<RecordedMessage>();
  const auto channel = reader_->channels().find(m.channel_id);
  if (channel == reader_->channels().end()) return Error{path_ + ": a message on channel " + std::to_string(m.channel_id) + ", which was never defined"};
  const std::optional<Kind> kind = KindOfTopic(channel->second.topic);
  if (!kind) return Error{path_ + ": channel \"" + channel->second.topic + "\" is not a bus topic"};
  const auto schema = reader_->schemas().find(channel->second.schema_id);
  if (schema == reader_->schemas().end() || schema->second.name != DescriptorOf(*kind)->full_name()) {
    return Error{path_ + ": channel \"" + channel->second.topic + "\" does not carry " + DescriptorOf(*kind)->full_name()};
  }
  RecordedMessage out;
  out.topic = channel->second.topic;
  out.kind = *kind;
  out.payload = std::move(m.data);
  out.sim_time_s = static_cast<double>(m.log_time_ns) * 1e-9;
  return std::optional<RecordedMessage>(std::move(out));
}

}  // namespace nomo::bus
