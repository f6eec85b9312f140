#include "nomo/bus/mcap.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "nomo/core/check.h"

namespace nomo::bus::mcap {
namespace {

// The spec's opcodes; 0x00 is reserved and 0x80-0xFF are for private records, which readers skip like any other
// unknown opcode.
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// 0x89 "MCAP" then the major version byte '0', then "\r\n" (catches text-mode line-ending damage).
constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
constexpr std::uint64_t kRecordHeaderSize = 1 + 8;  // opcode, content length
constexpr std::uint64_t kMessagePrefixSize = 2 + 4 + 8 + 8;
constexpr std::uint64_t kFooterContentSize = 8 + 8 + 4;

constexpr std::uint32_t kCrcInit = 0xFFFFFFFFu;

constexpr std::array<std::uint32_t, 256> MakeCrcTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = MakeCrcTable();

std::uint32_t CrcUpdate(std::uint32_t state, std::string_view bytes) {
  for (const char c : bytes) state = kCrcTable[(state ^ static_cast<std::uint8_t>(c)) & 0xFFu] ^ (state >> 8);
  return state;
}
std::uint32_t CrcFinal(std::uint32_t state) { return state ^ 0xFFFFFFFFu; }

std::string Hex32(std::uint32_t value) {
  char text[11];
  std::snprintf(text, sizeof(text), "0x%08x", value);
  return text;
}

std::string OpcodeName(std::uint8_t opcode) {
  switch (opcode) {
    case kHeader:
      return "Header";
    case kFooter:
      return "Footer";
    case kSchema:
      return "Schema";
    case kChannel:
      return "Channel";
    case kMessage:
      return "Message";
    case kChunk:
      return "Chunk";
    case kMessageIndex:
      return "Message Index";
    case kChunkIndex:
      return "Chunk Index";
    case kAttachment:
      return "Attachment";
    case kAttachmentIndex:
      return "Attachment Index";
    case kStatistics:
      return "Statistics";
    case kMetadata:
      return "Metadata";
    case kMetadataIndex:
      return "Metadata Index";
    case kSummaryOffset:
      return "Summary Offset";
    case kDataEnd:
      return "Data End";
  }
  char text[24];
  std::snprintf(text, sizeof(text), "opcode 0x%02x", opcode);
  return text;
}

bool IsKnownOpcode(std::uint8_t opcode) { return opcode >= kHeader && opcode <= kDataEnd; }

// Little-endian field encoding (the spec's only byte order).
class FieldWriter {
 public:
  void U8(std::uint8_t value) { bytes_.push_back(static_cast<char>(value)); }
  void U16(std::uint16_t value) { Integer(value, 2); }
  void U32(std::uint32_t value) { Integer(value, 4); }
  void U64(std::uint64_t value) { Integer(value, 8); }
  // Strings and byte arrays carry a uint32 length prefix.
  void String(std::string_view text) {
    NOMO_CHECK(text.size() <= std::numeric_limits<std::uint32_t>::max());
    U32(static_cast<std::uint32_t>(text.size()));
    bytes_.append(text);
  }
  void Raw(std::string_view bytes) { bytes_.append(bytes); }
  // A whole record: opcode, uint64 content length, content.
  void Record(std::uint8_t opcode, std::string_view content) {
    U8(opcode);
    U64(content.size());
    Raw(content);
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void Integer(std::uint64_t value, int size) {
    for (int i = 0; i < size; ++i) bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xFFu));
  }
  std::string bytes_;
};

// Bounds-checked field decoding: every read fails (returns false) instead of running past the end.
class FieldReader {
 public:
  explicit FieldReader(std::string_view bytes) : bytes_(bytes) {}

  bool U8(std::uint8_t& value) { return Integer(value); }
  bool U16(std::uint16_t& value) { return Integer(value); }
  bool U32(std::uint32_t& value) { return Integer(value); }
  bool U64(std::uint64_t& value) { return Integer(value); }
  bool Bytes(std::uint64_t length, std::string_view& value) {
    if (length > remaining()) return false;
    value = bytes_.substr(position_, static_cast<std::size_t>(length));
    position_ += static_cast<std::size_t>(length);
    return true;
  }
  bool String(std::string& value) {
    std::uint32_t length = 0;
    std::string_view view;
    if (!U32(length) || !Bytes(length, view)) return false;
    value.assign(view);
    return true;
  }
  // Map<string, string>: a uint32 byte length, then key/value pairs that must fill it exactly.
  bool StringMap(std::map<std::string, std::string>& value) {
    std::uint32_t length = 0;
    std::string_view view;
    if (!U32(length) || !Bytes(length, view)) return false;
    FieldReader entries(view);
    value.clear();
    while (entries.remaining() > 0) {
      std::string key;
      std::string entry;
      if (!entries.String(key) || !entries.String(entry)) return false;
      value[std::move(key)] = std::move(entry);
    }
    return true;
  }
  std::string_view Rest() const { return bytes_.substr(position_); }
  std::size_t position() const { return position_; }
  std::size_t remaining() const { return bytes_.size() - position_; }

 private:
  template <typename T>
  bool Integer(T& value) {
    if (remaining() < sizeof(T)) return false;
    std::uint64_t decoded = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      decoded |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes_[position_ + i])) << (8 * i);
    }
    value = static_cast<T>(decoded);
    position_ += sizeof(T);
    return true;
  }

  std::string_view bytes_;
  std::size_t position_ = 0;
};

std::string SchemaRecord(const Schema& schema) {
  FieldWriter content;
  content.U16(schema.id);
  content.String(schema.name);
  content.String(schema.encoding);
  content.String(schema.data);
  FieldWriter record;
  record.Record(kSchema, content.bytes());
  return record.bytes();
}

std::string ChannelRecord(const Channel& channel) {
  FieldWriter entries;
  for (const auto& [key, value] : channel.metadata) {
    entries.String(key);
    entries.String(value);
  }
  FieldWriter content;
  content.U16(channel.id);
  content.U16(channel.schema_id);
  content.String(channel.topic);
  content.String(channel.message_encoding);
  content.String(entries.bytes());  // a map is prefixed by its byte length, like a string
  FieldWriter record;
  record.Record(kChannel, content.bytes());
  return record.bytes();
}

}  // namespace

std::uint32_t Crc32(std::string_view bytes) { return CrcFinal(CrcUpdate(kCrcInit, bytes)); }

// ---------------------------------------------------------------------------------------------------------------
// Writer

Writer::Writer(std::string path) : path_(std::move(path)), running_crc_(kCrcInit) {}

Writer::~Writer() {
  if (closed_) return;
  const Status status = Close();
  if (!status) std::fprintf(stderr, "nomo::bus::mcap::Writer: %s\n", status.error().message.c_str());
}

Result<std::unique_ptr<Writer>> Writer::Open(const std::string& path, const std::string& profile,
                                             const std::string& library) {
  std::unique_ptr<Writer> writer(new Writer(path));
  writer->file_.open(path, std::ios::binary | std::ios::out | std::ios::trunc);
  if (!writer->file_.is_open()) {
    writer->closed_ = true;
    return Error{path + ": cannot open for writing: " + std::strerror(errno)};
  }
  FieldWriter header;
  header.String(profile);
  header.String(library);
  FieldWriter start;
  start.Raw(kMagic);
  start.Record(kHeader, header.bytes());
  Status status = writer->Emit(start.bytes());
  if (status) {
    writer->file_.flush();
    if (!writer->file_) status = writer->Fail("write failed");
  }
  if (!status) {
    writer->closed_ = true;
    return status.error();
  }
  return writer;
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  NOMO_CHECK(schemas_.size() < std::numeric_limits<std::uint16_t>::max());
  NOMO_CHECK(data.size() <= std::numeric_limits<std::uint32_t>::max());
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_[id] = Schema{id, name, encoding, data};
  return id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  NOMO_CHECK(schema_id == 0 || schemas_.count(schema_id) == 1);
  NOMO_CHECK(channels_.size() < std::numeric_limits<std::uint16_t>::max());
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_[id] = Channel{id, schema_id, topic, message_encoding, metadata};
  return id;
}

Error Writer::Fail(const std::string& what) {
  if (!failed_) {
    failed_ = true;
    first_error_ = Error{path_ + ": " + what + " at byte " + std::to_string(position_) + ": " + std::strerror(errno)};
  }
  return first_error_;
}

Status Writer::Emit(std::string_view bytes) {
  if (failed_) return first_error_;
  file_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!file_) return Fail("write failed");
  running_crc_ = CrcUpdate(running_crc_, bytes);
  position_ += bytes.size();
  return Ok{};
}

Status Writer::Write(const Message& message) {
  if (closed_) return Error{path_ + ": Write after Close"};
  if (failed_) return first_error_;
  const auto channel = channels_.find(message.channel_id);
  if (channel == channels_.end()) {
    return Error{path_ + ": message on channel " + std::to_string(message.channel_id) + ", which was never added"};
  }
  // A streaming reader must meet the schema and channel before the first message that uses them.
  if (channels_written_.count(message.channel_id) == 0) {
    const std::uint16_t schema_id = channel->second.schema_id;
    if (schema_id != 0 && schemas_written_.insert(schema_id).second) {
      chunk_records_ += SchemaRecord(schemas_.at(schema_id));
    }
    chunk_records_ += ChannelRecord(channel->second);
    channels_written_.insert(message.channel_id);
  }

  FieldWriter record;
  record.U8(kMessage);
  record.U64(kMessagePrefixSize + message.data.size());
  record.U16(message.channel_id);
  record.U32(message.sequence);
  record.U64(message.log_time_ns);
  record.U64(message.publish_time_ns);
  chunk_message_index_[message.channel_id].emplace_back(message.log_time_ns, chunk_records_.size());
  chunk_records_ += record.bytes();
  chunk_records_ += message.data;

  if (!chunk_has_messages_ || message.log_time_ns < chunk_start_time_ns_) chunk_start_time_ns_ = message.log_time_ns;
  if (!chunk_has_messages_ || message.log_time_ns > chunk_end_time_ns_) chunk_end_time_ns_ = message.log_time_ns;
  chunk_has_messages_ = true;
  if (message_count_ == 0 || message.log_time_ns < message_start_time_ns_) message_start_time_ns_ = message.log_time_ns;
  if (message_count_ == 0 || message.log_time_ns > message_end_time_ns_) message_end_time_ns_ = message.log_time_ns;
  ++message_count_;
  ++channel_message_counts_[message.channel_id];

  if (chunk_records_.size() >= kChunkSizeBytes) return WriteChunk();
  return Ok{};
}

Status Writer::WriteChunk() {
  if (chunk_records_.empty()) return Ok{};
  ChunkIndexEntry index;
  index.message_start_time_ns = chunk_start_time_ns_;
  index.message_end_time_ns = chunk_end_time_ns_;
  index.chunk_start_offset = position_;
  index.records_size = chunk_records_.size();

  // Chunk content: start and end time, uncompressed size and CRC, compression "", then the records with a uint64
  // length prefix. The records go out straight from the buffer rather than through another copy.
  FieldWriter prefix;
  const std::uint64_t fixed_size = 8 + 8 + 8 + 4 + 4 + 8;
  prefix.U8(kChunk);
  prefix.U64(fixed_size + chunk_records_.size());
  prefix.U64(chunk_start_time_ns_);
  prefix.U64(chunk_end_time_ns_);
  prefix.U64(chunk_records_.size());
  prefix.U32(Crc32(chunk_records_));
  prefix.String("");
  prefix.U64(chunk_records_.size());
  if (Status s = Emit(prefix.bytes()); !s) return s;
  if (Status s = Emit(chunk_records_); !s) return s;
  index.chunk_length = position_ - index.chunk_start_offset;

  // One Message Index per channel in the chunk; offsets are into the uncompressed records.
  const std::uint64_t message_index_start = position_;
  for (const auto& [channel_id, entries] : chunk_message_index_) {
    FieldWriter content;
    content.U16(channel_id);
    content.U32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [log_time_ns, offset] : entries) {
      content.U64(log_time_ns);
      content.U64(offset);
    }
    FieldWriter record;
    record.Record(kMessageIndex, content.bytes());
    index.message_index_offsets[channel_id] = position_;
    if (Status s = Emit(record.bytes()); !s) return s;
  }
  index.message_index_length = position_ - message_index_start;
  chunk_indexes_.push_back(std::move(index));

  chunk_records_.clear();
  chunk_message_index_.clear();
  chunk_has_messages_ = false;
  // Whole chunks reach the disk, so a crash loses at most the one being filled.
  file_.flush();
  if (!file_) return Fail("flush failed");
  return Ok{};
}

Status Writer::Close() {
  if (closed_) return close_status_;
  closed_ = true;
  close_status_ = [this]() -> Status {
    if (Status s = WriteChunk(); !s) return s;

    FieldWriter data_end;
    FieldWriter data_end_content;
    // The data section CRC covers everything before Data End, the leading magic and Header included.
    data_end_content.U32(CrcFinal(running_crc_));
    data_end.Record(kDataEnd, data_end_content.bytes());
    if (Status s = Emit(data_end.bytes()); !s) return s;

    // The summary CRC runs from here through the footer's summary_offset_start.
    running_crc_ = kCrcInit;
    const std::uint64_t summary_start = position_;
    FieldWriter summary_offsets;
    const auto group = [&](std::uint8_t opcode, const std::string& records) -> Status {
      if (records.empty()) return Ok{};
      summary_offsets.U8(kSummaryOffset);
      summary_offsets.U64(1 + 8 + 8);
      summary_offsets.U8(opcode);
      summary_offsets.U64(position_);
      summary_offsets.U64(records.size());
      return Emit(records);
    };

    std::string schemas;
    for (const auto& [id, schema] : schemas_) schemas += SchemaRecord(schema);
    if (Status s = group(kSchema, schemas); !s) return s;

    std::string channels;
    for (const auto& [id, channel] : channels_) channels += ChannelRecord(channel);
    if (Status s = group(kChannel, channels); !s) return s;

    FieldWriter statistics;
    {
      FieldWriter counts;
      for (const auto& [channel_id, count] : channel_message_counts_) {
        counts.U16(channel_id);
        counts.U64(count);
      }
      FieldWriter content;
      content.U64(message_count_);
      content.U16(static_cast<std::uint16_t>(schemas_.size()));
      content.U32(static_cast<std::uint32_t>(channels_.size()));
      content.U32(0);  // attachments
      content.U32(0);  // metadata records
      content.U32(static_cast<std::uint32_t>(chunk_indexes_.size()));
      content.U64(message_start_time_ns_);
      content.U64(message_end_time_ns_);
      content.String(counts.bytes());
      statistics.Record(kStatistics, content.bytes());
    }
    if (Status s = group(kStatistics, statistics.bytes()); !s) return s;

    FieldWriter chunk_indexes;
    for (const ChunkIndexEntry& index : chunk_indexes_) {
      FieldWriter offsets;
      for (const auto& [channel_id, offset] : index.message_index_offsets) {
        offsets.U16(channel_id);
        offsets.U64(offset);
      }
      FieldWriter content;
      content.U64(index.message_start_time_ns);
      content.U64(index.message_end_time_ns);
      content.U64(index.chunk_start_offset);
      content.U64(index.chunk_length);
      content.String(offsets.bytes());
      content.U64(index.message_index_length);
      content.String("");               // compression
      content.U64(index.records_size);  // compressed size, the same when uncompressed
      content.U64(index.records_size);
      chunk_indexes.Record(kChunkIndex, content.bytes());
    }
    if (Status s = group(kChunkIndex, chunk_indexes.bytes()); !s) return s;

    const std::uint64_t summary_offset_start = position_;
    if (Status s = Emit(summary_offsets.bytes()); !s) return s;

    FieldWriter footer;
    footer.U8(kFooter);
    footer.U64(kFooterContentSize);
    footer.U64(summary_start);
    footer.U64(summary_offset_start);
    if (Status s = Emit(footer.bytes()); !s) return s;
    FieldWriter end;
    end.U32(CrcFinal(running_crc_));
    end.Raw(kMagic);
    if (Status s = Emit(end.bytes()); !s) return s;

    file_.flush();
    if (!file_) return Fail("flush failed");
    file_.close();
    if (!file_) return Fail("close failed");
    return Ok{};
  }();
  if (file_.is_open()) file_.close();
  return close_status_;
}

// ---------------------------------------------------------------------------------------------------------------
// Reader

Reader::Reader(std::string path, std::ifstream file, std::uint64_t file_size)
    : path_(std::move(path)),
      file_(std::move(file)),
      file_size_(file_size),
      data_crc_state_(kCrcInit),
      summary_crc_state_(kCrcInit) {}

Error Reader::Fail(std::uint64_t offset, const std::string& what) {
  return Error{path_ + ": byte " + std::to_string(offset) + ": " + what};
}

Result<std::unique_ptr<Reader>> Reader::Open(const std::string& path) {
  // A directory opens as a stream on Linux and then fails every read.
  std::error_code ignored;
  if (std::filesystem::is_directory(path, ignored)) return Error{path + ": is a directory, not an MCAP file"};
  std::ifstream file(path, std::ios::binary);
  if (!file.is_open()) return Error{path + ": cannot open for reading: " + std::strerror(errno)};
  file.seekg(0, std::ios::end);
  const std::streamoff end = file.tellg();
  file.seekg(0, std::ios::beg);
  if (end < 0 || !file) return Error{path + ": cannot determine the file size"};
  std::unique_ptr<Reader> reader(new Reader(path, std::move(file), static_cast<std::uint64_t>(end)));

  if (reader->file_size_ < kMagic.size()) {
    return reader->Fail(0, "file of " + std::to_string(reader->file_size_) + " bytes is too short for the MCAP magic");
  }
  std::string magic;
  if (Status s = reader->ReadRaw(kMagic.size(), magic); !s) return s.error();
  if (magic != kMagic) {
    if (magic.substr(0, 5) == kMagic.substr(0, 5)) {
      return reader->Fail(5, "unsupported MCAP major version '" + magic.substr(5, 1) + "' (this reader knows '0')");
    }
    return reader->Fail(0, "bad magic: not an MCAP file");
  }
  reader->Account(magic);

  // The spec puts the Header first; the profile and library are all it holds.
  const std::uint64_t header_offset = reader->position_;
  std::string header;
  std::uint8_t opcode = 0;
  std::uint64_t length = 0;
  if (Status s = reader->ReadRecordHeader(header, opcode, length); !s) return s.error();
  if (opcode != kHeader) return reader->Fail(header_offset, "expected a Header record, found " + OpcodeName(opcode));
  std::string content;
  if (Status s = reader->ReadRaw(length, content); !s) return s.error();
  FieldReader fields(content);
  if (!fields.String(reader->profile_) || !fields.String(reader->library_)) {
    return reader->Fail(header_offset, "Header fields overrun the record");
  }
  reader->Account(header);
  reader->Account(content);
  return reader;
}

void Reader::Account(std::string_view bytes) {
  if (section_ == Section::kData) {
    data_crc_state_ = CrcUpdate(data_crc_state_, bytes);
  } else {
    summary_crc_state_ = CrcUpdate(summary_crc_state_, bytes);
  }
}

Status Reader::ReadRaw(std::uint64_t length, std::string& out) {
  if (length > file_size_ - position_) {
    return Fail(position_, "truncated file: " + std::to_string(length) + " bytes needed, " +
                               std::to_string(file_size_ - position_) + " left");
  }
  out.resize(static_cast<std::size_t>(length));
  file_.read(out.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(file_.gcount()) != length) {
    return Fail(position_, "read failed (the file shrank while reading?)");
  }
  position_ += length;
  return Ok{};
}

Status Reader::ReadRecordHeader(std::string& header, std::uint8_t& opcode, std::uint64_t& length) {
  const std::uint64_t offset = position_;
  const std::uint64_t left = file_size_ - position_;
  if (left == 0) return Fail(offset, "file ends without a Footer record (truncated?)");
  if (left < kRecordHeaderSize) {
    return Fail(offset, "truncated record header: " + std::to_string(left) + " of 9 bytes left");
  }
  if (Status s = ReadRaw(kRecordHeaderSize, header); !s) return s;
  FieldReader fields(header);
  fields.U8(opcode);
  fields.U64(length);
  if (length > left - kRecordHeaderSize) {
    return Fail(offset, OpcodeName(opcode) + " record of " + std::to_string(length) +
                            " bytes overruns the end of the file (" + std::to_string(left - kRecordHeaderSize) +
                            " bytes left; truncated?)");
  }
  return Ok{};
}

Status Reader::SkipRecordContent(std::uint64_t length) {
  // Unknown records (attachments, private opcodes) can be large: stream them through a bounded buffer.
  constexpr std::uint64_t kBlockSize = 1 << 16;
  std::string block;
  while (length > 0) {
    const std::uint64_t part = std::min(length, kBlockSize);
    if (Status s = ReadRaw(part, block); !s) return s;
    Account(block);
    length -= part;
  }
  return Ok{};
}

Result<bool> Reader::Next(Message& out) {
  if (failed_) return error_;
  if (done_) return false;
  while (true) {
    Result<Step> step = chunk_active_ ? NextInChunk(out) : NextInFile(out);
    if (!step) {
      failed_ = true;
      error_ = step.error();
      return error_;
    }
    if (*step == Step::kMessage) return true;
    if (*step == Step::kEnd) {
      done_ = true;
      return false;
    }
  }
}

Result<Reader::Step> Reader::NextInFile(Message& out) {
  const std::uint64_t offset = position_;
  std::string header;
  std::uint8_t opcode = 0;
  std::uint64_t length = 0;
  if (Status s = ReadRecordHeader(header, opcode, length); !s) return s.error();
  if (section_ == Section::kSummary && (opcode == kMessage || opcode == kChunk || opcode == kHeader)) {
    return Fail(offset, OpcodeName(opcode) + " record after Data End");
  }

  switch (opcode) {
    case kDataEnd: {
      // Not part of either CRC: the data section ends before it and the summary starts after it.
      if (section_ != Section::kData) return Fail(offset, "second Data End record");
      if (Status s = ReadRaw(length, buffer_); !s) return s.error();
      FieldReader fields(buffer_);
      std::uint32_t stored = 0;
      if (!fields.U32(stored)) return Fail(offset, "Data End record too short");
      const std::uint32_t computed = CrcFinal(data_crc_state_);
      if (stored != 0 && stored != computed) {
        return Fail(offset, "data section CRC mismatch: Data End says " + Hex32(stored) +
                                ", the bytes before it give " + Hex32(computed));
      }
      section_ = Section::kSummary;
      summary_start_ = position_;
      return Step::kContinue;
    }
    case kFooter: {
      Account(header);
      if (Status s = ReadRaw(length, buffer_); !s) return s.error();
      FieldReader fields(buffer_);
      std::uint64_t summary_start = 0;
      std::uint64_t summary_offset_start = 0;
      std::uint32_t summary_crc = 0;
      if (!fields.U64(summary_start) || !fields.U64(summary_offset_start) || !fields.U32(summary_crc)) {
        return Fail(offset, "Footer record too short");
      }
      Account(std::string_view(buffer_).substr(0, 16));
      if (section_ == Section::kSummary && summary_start != 0) {
        if (summary_start != summary_start_) {
          return Fail(offset, "Footer says the summary starts at byte " + std::to_string(summary_start) +
                                  ", but Data End ends at byte " + std::to_string(summary_start_));
        }
        const std::uint32_t computed = CrcFinal(summary_crc_state_);
        if (summary_crc != 0 && summary_crc != computed) {
          return Fail(offset, "summary CRC mismatch: Footer says " + Hex32(summary_crc) + ", the summary gives " +
                                  Hex32(computed));
        }
      }
      const std::uint64_t magic_offset = position_;
      if (file_size_ - position_ < kMagic.size()) return Fail(magic_offset, "truncated closing magic");
      std::string magic;
      if (Status s = ReadRaw(kMagic.size(), magic); !s) return s.error();
      if (magic != kMagic) return Fail(magic_offset, "bad closing magic");
      if (position_ != file_size_) {
        return Fail(position_, std::to_string(file_size_ - position_) + " bytes after the closing magic");
      }
      return Step::kEnd;
    }
    case kHeader:
      return Fail(offset, "second Header record");
    case kSchema:
    case kChannel:
    case kMessage: {
      Account(header);
      if (Status s = ReadRaw(length, buffer_); !s) return s.error();
      Account(buffer_);
      return HandleRecord(opcode, buffer_, offset, out);
    }
    case kChunk: {
      Account(header);
      if (Status s = ReadRaw(length, chunk_buffer_); !s) return s.error();
      Account(chunk_buffer_);
      if (Status s = StartChunk(offset); !s) return s.error();
      return Step::kContinue;
    }
    default:
      // Indexes, attachments, metadata and unknown opcodes carry no messages; the spec has readers skip the unknown.
      Account(header);
      if (Status s = SkipRecordContent(length); !s) return s.error();
      return Step::kContinue;
  }
}

Status Reader::StartChunk(std::uint64_t offset) {
  FieldReader fields(chunk_buffer_);
  std::uint64_t start_time_ns = 0;
  std::uint64_t end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::uint64_t records_length = 0;
  if (!fields.U64(start_time_ns) || !fields.U64(end_time_ns) || !fields.U64(uncompressed_size) ||
      !fields.U32(uncompressed_crc) || !fields.String(compression) || !fields.U64(records_length)) {
    return Fail(offset, "Chunk fields overrun the record");
  }
  if (!compression.empty()) {
    return Fail(offset, "unsupported chunk compression \"" + compression + "\" (only uncompressed chunks are read)");
  }
  std::string_view records;
  if (!fields.Bytes(records_length, records)) {
    return Fail(offset, "Chunk records of " + std::to_string(records_length) + " bytes overrun the record (" +
                            std::to_string(fields.remaining()) + " bytes left)");
  }
  if (uncompressed_size != records_length) {
    return Fail(offset, "uncompressed Chunk says " + std::to_string(uncompressed_size) + " bytes but holds " +
                            std::to_string(records_length));
  }
  if (uncompressed_crc != 0) {
    const std::uint32_t computed = Crc32(records);
    if (computed != uncompressed_crc) {
      return Fail(offset, "chunk CRC mismatch: Chunk says " + Hex32(uncompressed_crc) + ", its records give " +
                              Hex32(computed));
    }
  }
  chunk_cursor_ = fields.position() - records.size();
  chunk_end_ = fields.position();
  chunk_content_offset_ = offset + kRecordHeaderSize;
  chunk_active_ = true;
  return Ok{};
}

Result<Reader::Step> Reader::NextInChunk(Message& out) {
  if (chunk_cursor_ == chunk_end_) {
    chunk_active_ = false;
    return Step::kContinue;
  }
  // Uncompressed, so a position in the records is a position in the file.
  const std::uint64_t offset = chunk_content_offset_ + chunk_cursor_;
  const std::size_t left = chunk_end_ - chunk_cursor_;
  FieldReader fields(std::string_view(chunk_buffer_).substr(chunk_cursor_, left));
  std::uint8_t opcode = 0;
  std::uint64_t length = 0;
  if (!fields.U8(opcode) || !fields.U64(length)) return Fail(offset, "truncated record header inside a chunk");
  std::string_view content;
  if (!fields.Bytes(length, content)) {
    return Fail(offset, OpcodeName(opcode) + " record of " + std::to_string(length) + " bytes overruns its chunk (" +
                            std::to_string(left - kRecordHeaderSize) + " bytes left)");
  }
  chunk_cursor_ += fields.position();
  if (opcode == kSchema || opcode == kChannel || opcode == kMessage) return HandleRecord(opcode, content, offset, out);
  if (IsKnownOpcode(opcode)) return Fail(offset, OpcodeName(opcode) + " record inside a chunk");
  return Step::kContinue;
}

Result<Reader::Step> Reader::HandleRecord(std::uint8_t opcode, std::string_view content, std::uint64_t offset,
                                          Message& out) {
  FieldReader fields(content);
  switch (opcode) {
    case kSchema: {
      Schema schema;
      std::uint32_t data_length = 0;
      std::string_view data;
      if (!fields.U16(schema.id) || !fields.String(schema.name) || !fields.String(schema.encoding) ||
          !fields.U32(data_length) || !fields.Bytes(data_length, data)) {
        return Fail(offset, "Schema fields overrun the record");
      }
      // The spec reserves id 0 ("no schema"); a record with it is invalid and ignored.
      if (schema.id == 0) return Step::kContinue;
      schema.data.assign(data);
      const auto [known, inserted] = schemas_.try_emplace(schema.id, schema);
      if (!inserted && known->second != schema) {
        return Fail(offset, "schema " + std::to_string(schema.id) + " redefined with different content");
      }
      return Step::kContinue;
    }
    case kChannel: {
      Channel channel;
      if (!fields.U16(channel.id) || !fields.U16(channel.schema_id) || !fields.String(channel.topic) ||
          !fields.String(channel.message_encoding) || !fields.StringMap(channel.metadata)) {
        return Fail(offset, "Channel fields overrun the record");
      }
      if (channel.schema_id != 0 && schemas_.count(channel.schema_id) == 0) {
        return Fail(offset, "channel " + std::to_string(channel.id) + " (" + channel.topic + ") refers to schema " +
                                std::to_string(channel.schema_id) + ", which no Schema record defined before it");
      }
      const auto [known, inserted] = channels_.try_emplace(channel.id, channel);
      if (!inserted && known->second != channel) {
        return Fail(offset, "channel " + std::to_string(channel.id) + " redefined with different content");
      }
      return Step::kContinue;
    }
    case kMessage: {
      if (!fields.U16(out.channel_id) || !fields.U32(out.sequence) || !fields.U64(out.log_time_ns) ||
          !fields.U64(out.publish_time_ns)) {
        return Fail(offset, "Message record of " + std::to_string(content.size()) + " bytes is shorter than its " +
                                std::to_string(kMessagePrefixSize) + "-byte prefix");
      }
      if (channels_.count(out.channel_id) == 0) {
        return Fail(offset, "message on channel " + std::to_string(out.channel_id) +
                                ", which no Channel record defined before it");
      }
      out.data.assign(fields.Rest());
      return Step::kMessage;
    }
    default:
      NOMO_CHECK(false);
      return Step::kContinue;
  }
}

Result<std::vector<Message>> ReadAll(const std::string& path, std::map<std::uint16_t, Schema>* schemas,
                                     std::map<std::uint16_t, Channel>* channels) {
  auto reader = Reader::Open(path);
  if (!reader) return reader.error();
  std::vector<Message> messages;
  Message message;
  while (true) {
    const Result<bool> next = (*reader)->Next(message);
    if (!next) return next.error();
    if (!*next) break;
    messages.push_back(std::move(message));
  }
  if (schemas != nullptr) *schemas = (*reader)->schemas();
  if (channels != nullptr) *channels = (*reader)->channels();
  return messages;
}

}  // namespace nomo::bus::mcap
