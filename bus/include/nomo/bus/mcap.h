#pragma once
// MCAP recordings (https://mcap.dev/spec, major version 0), written from the spec with the standard library only.
//
// The writer streams to disk: magic, Header, then uncompressed Chunks (each closed at about 1 MiB of records and
// followed by its Message Index records), Data End, a Summary (Schema, Channel, Statistics, Chunk Index records),
// Summary Offsets, Footer, magic. Schemas and channels go into the chunk where they are first used and again into the
// summary, so both streaming and indexed readers find them. A crash loses at most the open chunk.
//
// The reader streams a file front to back, so it also reads files that have no summary or that keep messages outside
// chunks (other writers). It checks every CRC it meets and every length against what is left; bad input gives an
// Error naming the path and byte offset, never a crash.

#include <cstdint>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "nomo/core/error.h"

namespace nomo::bus::mcap {

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;  // e.g. "protobuf" (data is a FileDescriptorSet), "jsonschema"
  std::string data;

  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: the channel has no schema
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;

  bool operator==(const Channel&) const = default;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string data;

  bool operator==(const Message&) const = default;
};

// CRC-32 as MCAP uses it (ISO-HDLC / zlib: reflected polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF).
std::uint32_t Crc32(std::string_view bytes);

class Writer {
 public:
  // Records a chunk is closed at; a single larger message gets a chunk of its own.
  static constexpr std::size_t kChunkSizeBytes = 1 << 20;

  // Creates (truncates) the file and writes the magic and Header.
  static Result<std::unique_ptr<Writer>> Open(const std::string& path, const std::string& profile = "",
                                              const std::string& library = "nomo-bus");
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids count from 1 (0 means "no schema" to a channel).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  // schema_id must be 0 or an id returned by AddSchema.
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});

  // Errors: a channel id not returned by AddChannel, a write after Close, a failed write (sticky).
  Status Write(const Message& message);

  // Writes the open chunk, Data End, summary and footer, then closes the file. Idempotent: later calls return the
  // result of the first. The destructor closes too (and can only print a failure to stderr).
  Status Close();

 private:
  explicit Writer(std::string path);

  struct ChunkIndexEntry {
    std::uint64_t message_start_time_ns = 0;
    std::uint64_t message_end_time_ns = 0;
    std::uint64_t chunk_start_offset = 0;
    std::uint64_t chunk_length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0;
    std::uint64_t records_size = 0;
  };

  Status WriteChunk();
  // Appends to the file, counting bytes and the CRC of the section being written.
  Status Emit(std::string_view bytes);
  Error Fail(const std::string& what);

  std::string path_;
  std::ofstream file_;
  std::uint64_t position_ = 0;
  std::uint32_t running_crc_ = 0;  // CRC register (before the final xor) of the section being written
  bool closed_ = false;
  bool failed_ = false;
  Status close_status_ = Ok{};
  Error first_error_;

  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::set<std::uint16_t> schemas_written_;
  std::set<std::uint16_t> channels_written_;

  // The open chunk.
  std::string chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_message_index_;
  std::uint64_t chunk_start_time_ns_ = 0;
  std::uint64_t chunk_end_time_ns_ = 0;
  bool chunk_has_messages_ = false;

  // For the summary.
  std::vector<ChunkIndexEntry> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t message_start_time_ns_ = 0;
  std::uint64_t message_end_time_ns_ = 0;
};

class Reader {
 public:
  // Opens the file and checks the leading magic and the Header record.
  static Result<std::unique_ptr<Reader>> Open(const std::string& path);

  // The next message in file order. false after the Footer and closing magic; an Error naming the path and byte
  // offset on bad input. Errors are sticky: later calls return the same error.
  Result<bool> Next(Message& out);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  // Filled as records are read (inside chunks, outside them and from the summary).
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }

 private:
  enum class Step { kMessage, kContinue, kEnd };
  enum class Section { kData, kSummary };

  Reader(std::string path, std::ifstream file, std::uint64_t file_size);

  Result<Step> NextInFile(Message& out);
  Result<Step> NextInChunk(Message& out);
  Result<Step> HandleRecord(std::uint8_t opcode, std::string_view content, std::uint64_t offset, Message& out);
  Status StartChunk(std::uint64_t offset);
  // Reads the opcode and content length, checking the content fits in what is left of the file.
  Status ReadRecordHeader(std::string& header, std::uint8_t& opcode, std::uint64_t& length);
  Status ReadRaw(std::uint64_t length, std::string& out);
  Status SkipRecordContent(std::uint64_t length);
  // Adds bytes to the CRC of the section they belong to.
  void Account(std::string_view bytes);
  Error Fail(std::uint64_t offset, const std::string& what);

  std::string path_;
  std::ifstream file_;
  std::uint64_t file_size_ = 0;
  std::uint64_t position_ = 0;
  std::string profile_;
  std::string library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;

  // Running CRCs of what has been read: the data section (from the start of the file up to Data End) and the
  // summary (from after Data End through the footer's summary_offset_start).
  Section section_ = Section::kData;
  std::uint32_t data_crc_state_ = 0;
  std::uint32_t summary_crc_state_ = 0;
  std::uint64_t summary_start_ = 0;

  std::string buffer_;  // content of the current record outside chunks
  // The chunk being read: its whole content, the records' range in it, and the content's offset in the file.
  std::string chunk_buffer_;
  std::size_t chunk_cursor_ = 0;
  std::size_t chunk_end_ = 0;
  std::uint64_t chunk_content_offset_ = 0;
  bool chunk_active_ = false;

  bool done_ = false;
  bool failed_ = false;
  Error error_;
};

// Reads every message of a file in file order, optionally with the schemas and channels.
Result<std::vector<Message>> ReadAll(const std::string& path, std::map<std::uint16_t, Schema>* schemas = nullptr,
                                     std::map<std::uint16_t, Channel>* channels = nullptr);

}  // namespace nomo::bus::mcap
