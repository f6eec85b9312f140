#include "nomo/bus/mcap.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace nomo::bus::mcap {
namespace {

// Opcodes and magic written out from the spec here, not taken from the implementation.
constexpr std::uint8_t kOpHeader = 0x01;
constexpr std::uint8_t kOpFooter = 0x02;
constexpr std::uint8_t kOpSchema = 0x03;
constexpr std::uint8_t kOpChannel = 0x04;
constexpr std::uint8_t kOpMessage = 0x05;
constexpr std::uint8_t kOpChunk = 0x06;
constexpr std::uint8_t kOpMessageIndex = 0x07;
constexpr std::uint8_t kOpChunkIndex = 0x08;
constexpr std::uint8_t kOpAttachment = 0x09;
constexpr std::uint8_t kOpStatistics = 0x0B;
constexpr std::uint8_t kOpSummaryOffset = 0x0E;
constexpr std::uint8_t kOpDataEnd = 0x0F;
const std::string kMagic("\x89MCAP0\r\n", 8);

// Little-endian byte building, for files made by hand.
class Bytes {
 public:
  Bytes& U8(std::uint8_t v) { return Int(v, 1); }
  Bytes& U16(std::uint16_t v) { return Int(v, 2); }
  Bytes& U32(std::uint32_t v) { return Int(v, 4); }
  Bytes& U64(std::uint64_t v) { return Int(v, 8); }
  Bytes& Str(std::string_view s) {
    U32(static_cast<std::uint32_t>(s.size()));
    return Raw(s);
  }
  Bytes& Raw(std::string_view s) {
    bytes_.append(s);
    return *this;
  }
  Bytes& Record(std::uint8_t opcode, const Bytes& content) {
    U8(opcode).U64(content.str().size());
    return Raw(content.str());
  }
  const std::string& str() const { return bytes_; }

 private:
  Bytes& Int(std::uint64_t v, int size) {
    for (int i = 0; i < size; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  std::string bytes_;
};

std::uint64_t Le(const std::string& bytes, std::size_t offset, int size) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i)
    v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(bytes.at(offset + i))) << (8 * i);
  return v;
}

struct RawRecord {
  std::uint8_t opcode;
  std::size_t offset;  // of the opcode byte
  std::uint64_t length;
};

// The top-level records after the leading magic, up to and including the Footer.
std::vector<RawRecord> TopLevelRecords(const std::string& file) {
  std::vector<RawRecord> records;
  std::size_t position = 8;
  while (position + 9 <= file.size()) {
    const RawRecord r{static_cast<std::uint8_t>(file[position]), position, Le(file, position + 1, 8)};
    records.push_back(r);
    position += 9 + r.length;
    if (r.opcode == kOpFooter) break;
  }
  return records;
}

std::vector<RawRecord> WithOpcode(const std::vector<RawRecord>& records, std::uint8_t opcode) {
  std::vector<RawRecord> found;
  for (const RawRecord& r : records) {
    if (r.opcode == opcode) found.push_back(r);
  }
  return found;
}

Bytes HeaderContent() { return Bytes().Str("").Str("hand"); }
Bytes SchemaContent(std::uint16_t id) { return Bytes().U16(id).Str("nomo.Test").Str("protobuf").Str("\x01\x02"); }
Bytes ChannelContent(std::uint16_t id, std::uint16_t schema_id) {
  return Bytes().U16(id).U16(schema_id).Str("/t").Str("protobuf").U32(0);
}
Bytes MessageContent(std::uint16_t channel_id, std::uint32_t sequence, std::string_view data) {
  return Bytes().U16(channel_id).U32(sequence).U64(100 + sequence).U64(50 + sequence).Raw(data);
}
Bytes ChunkContent(const std::string& records, const std::string& compression, bool with_crc) {
  return Bytes()
      .U64(0)
      .U64(0)
      .U64(records.size())
      .U32(with_crc ? Crc32(records) : 0)
      .Str(compression)
      .U64(records.size())
      .Raw(records);
}

// Finishes a hand-made data section: Data End with the right CRC, an empty footer (no summary), magic.
std::string Finish(const std::string& data_section) {
  Bytes end;
  end.Record(kOpDataEnd, Bytes().U32(Crc32(data_section)));
  end.Record(kOpFooter, Bytes().U64(0).U64(0).U32(0));
  end.Raw(kMagic);
  return data_section + end.str();
}

std::string StartFile() {
  Bytes b;
  b.Raw(kMagic).Record(kOpHeader, HeaderContent());
  return b.str();
}

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = std::filesystem::path(::testing::TempDir()) / (std::string("nomo_mcap_") + info->name());
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::string PathFor(const std::string& name) const { return (directory_ / name).string(); }

  static std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::string WriteBytes(const std::string& name, const std::string& bytes) const {
    const std::string path = PathFor(name);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
  }

  // A recording of `count` messages over three channels; sizes up to max_size.
  static std::vector<Message> MakeMessages(int count, std::size_t max_size, std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::vector<Message> messages;
    std::uint64_t time_ns = 1'700'000'000'000'000'000ull;
    for (int i = 0; i < count; ++i) {
      Message m;
      m.channel_id = static_cast<std::uint16_t>(1 + random() % 3);
      m.sequence = static_cast<std::uint32_t>(i);
      time_ns += random() % 1'000'000;
      m.log_time_ns = time_ns;
      m.publish_time_ns = time_ns - random() % 1000;
      m.data.resize(random() % (max_size + 1));
      for (char& c : m.data) c = static_cast<char>(random());
      messages.push_back(std::move(m));
    }
    return messages;
  }

  std::string WriteRecording(const std::string& name, const std::vector<Message>& messages) const {
    const std::string path = PathFor(name);
    auto writer = Writer::Open(path);
    EXPECT_TRUE(writer.ok());
    const std::uint16_t schema = (*writer)->AddSchema("nomo.Sample", "protobuf", std::string("\0\x01\xff", 3));
    (*writer)->AddChannel(schema, "/a", "protobuf");
    (*writer)->AddChannel(schema, "/b", "protobuf", {{"k", "v"}});
    (*writer)->AddChannel(0, "/c", "json");
    for (const Message& m : messages) EXPECT_TRUE((*writer)->Write(m).ok());
    EXPECT_TRUE((*writer)->Close().ok());
    return path;
  }

  // Reads until the end or an error; returns the messages read and sets `error` (empty on a clean end).
  static std::vector<Message> ReadUntilError(const std::string& path, std::string& error) {
    std::vector<Message> read;
    error.clear();
    auto reader = Reader::Open(path);
    if (!reader) {
      error = reader.error().message;
      return read;
    }
    Message m;
    while (true) {
      const Result<bool> next = (*reader)->Next(m);
      if (!next) {
        error = next.error().message;
        return read;
      }
      if (!*next) return read;
      read.push_back(m);
    }
  }

  std::filesystem::path directory_;
};

TEST_F(McapTest, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(Crc32(""), 0u);
}

TEST_F(McapTest, RoundTripAcrossSeveralChunks) {
  const std::string path = PathFor("round_trip.mcap");
  std::vector<Message> messages = MakeMessages(3000, 1500, 1);
  messages[100].data.assign(300'000, 'x');  // a message larger than a quarter chunk
  messages[2000].data.clear();
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  {
    auto writer = Writer::Open(path, "nomo", "nomo-test");
    ASSERT_TRUE(writer.ok()) << writer.error().message;
    Writer& w = *writer.value();
    const std::uint16_t a = w.AddSchema("nomo.A", "protobuf", std::string("\0\x01\x02\xff", 4));
    const std::uint16_t b = w.AddSchema("nomo.B", "jsonschema", "{}");
    const std::uint16_t unused = w.AddSchema("nomo.Unused", "protobuf", "");
    EXPECT_EQ(a, 1);
    EXPECT_EQ(b, 2);
    EXPECT_EQ(unused, 3);
    EXPECT_EQ(w.AddChannel(a, "/perception", "protobuf", {{"robot", "7"}, {"side", "left"}}), 1);
    EXPECT_EQ(w.AddChannel(b, "/debug", "json"), 2);
    EXPECT_EQ(w.AddChannel(0, "/raw", "raw"), 3);
    schemas = {{1, {1, "nomo.A", "protobuf", std::string("\0\x01\x02\xff", 4)}},
               {2, {2, "nomo.B", "jsonschema", "{}"}},
               {3, {3, "nomo.Unused", "protobuf", ""}}};
    channels = {{1, {1, 1, "/perception", "protobuf", {{"robot", "7"}, {"side", "left"}}}},
                {2, {2, 2, "/debug", "json", {}}},
                {3, {3, 0, "/raw", "raw", {}}}};
    for (const Message& m : messages) ASSERT_TRUE(w.Write(m).ok());
    ASSERT_TRUE(w.Close().ok());
  }

  std::map<std::uint16_t, Schema> read_schemas;
  std::map<std::uint16_t, Channel> read_channels;
  auto read = ReadAll(path, &read_schemas, &read_channels);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->size(), messages.size());
  EXPECT_TRUE(*read == messages);
  EXPECT_EQ(read_schemas, schemas);
  EXPECT_EQ(read_channels, channels);

  auto reader = Reader::Open(path);
  ASSERT_TRUE(reader.ok());
  EXPECT_EQ((*reader)->profile(), "nomo");
  EXPECT_EQ((*reader)->library(), "nomo-test");

  // Several chunks, each closed once it reached the chunk size (the last one at Close).
  const std::string file = Slurp(path);
  EXPECT_GT(file.size(), 2u << 20);
  const std::vector<RawRecord> records = TopLevelRecords(file);
  const std::vector<RawRecord> chunks = WithOpcode(records, kOpChunk);
  ASSERT_GE(chunks.size(), 3u);
  for (std::size_t i = 0; i + 1 < chunks.size(); ++i) {
    const std::uint64_t records_length = Le(file, chunks[i].offset + 9 + 8 + 8 + 8 + 4 + 4, 8);
    EXPECT_GE(records_length, Writer::kChunkSizeBytes);
    EXPECT_LT(records_length, Writer::kChunkSizeBytes + 300'100);
  }
  EXPECT_EQ(WithOpcode(records, kOpChunkIndex).size(), chunks.size());
  EXPECT_EQ(WithOpcode(records, kOpStatistics).size(), 1u);
  EXPECT_EQ(WithOpcode(records, kOpDataEnd).size(), 1u);
  // Schemas in the data section only where used (2 of 3), all of them in the summary; channels likewise.
  EXPECT_EQ(WithOpcode(records, kOpSchema).size(), 3u);
  EXPECT_EQ(WithOpcode(records, kOpChannel).size(), 3u);
}

TEST_F(McapTest, TinyFileBytesFollowTheSpec) {
  const std::string path = PathFor("tiny.mcap");
  {
    auto writer = Writer::Open(path, "p", "lib");
    ASSERT_TRUE(writer.ok());
    const std::uint16_t schema = (*writer)->AddSchema("S", "protobuf", "xy");
    const std::uint16_t channel = (*writer)->AddChannel(schema, "/t", "protobuf", {{"k", "v"}});
    ASSERT_TRUE((*writer)->Write({channel, 7, 1000, 900, "hello"}).ok());
    ASSERT_TRUE((*writer)->Close().ok());
  }
  const std::string file = Slurp(path);

  // Leading magic, then the Header: opcode 0x01, uint64 content length, profile and library as uint32-prefixed
  // strings.
  ASSERT_GT(file.size(), 100u);
  EXPECT_EQ(file.substr(0, 8), kMagic);
  EXPECT_EQ(static_cast<std::uint8_t>(file[8]), kOpHeader);
  EXPECT_EQ(Le(file, 9, 8), 4u + 1 + 4 + 3);
  EXPECT_EQ(Le(file, 17, 4), 1u);
  EXPECT_EQ(file.substr(21, 1), "p");
  EXPECT_EQ(Le(file, 22, 4), 3u);
  EXPECT_EQ(file.substr(26, 3), "lib");

  // The chunk follows: start/end time, uncompressed size and CRC, compression "", records with a uint64 length.
  std::size_t at = 29;
  ASSERT_EQ(static_cast<std::uint8_t>(file[at]), kOpChunk);
  const std::uint64_t chunk_length = Le(file, at + 1, 8);
  const std::size_t c = at + 9;
  EXPECT_EQ(Le(file, c, 8), 1000u);
  EXPECT_EQ(Le(file, c + 8, 8), 1000u);
  const std::uint64_t records_length = Le(file, c + 32, 8);
  EXPECT_EQ(Le(file, c + 16, 8), records_length);
  EXPECT_EQ(Le(file, c + 28, 4), 0u);  // compression: empty string
  EXPECT_EQ(chunk_length, 8u + 8 + 8 + 4 + 4 + 8 + records_length);
  const std::size_t r = c + 40;
  const std::string records = file.substr(r, records_length);
  EXPECT_EQ(Le(file, c + 24, 4), Crc32(records));
  // In the chunk: Schema (id, name, encoding, uint32-prefixed data), Channel (id, schema id, topic, encoding,
  // metadata map with its byte length), Message (channel, sequence, log and publish time, data to the end).
  const std::string schema_record = Bytes().Record(kOpSchema, Bytes().U16(1).Str("S").Str("protobuf").Str("xy")).str();
  const std::string channel_record =
      Bytes().Record(kOpChannel, Bytes().U16(1).U16(1).Str("/t").Str("protobuf").U32(10).Str("k").Str("v")).str();
  const std::string message_record =
      Bytes().Record(kOpMessage, Bytes().U16(1).U32(7).U64(1000).U64(900).Raw("hello")).str();
  EXPECT_EQ(records, schema_record + channel_record + message_record);

  // A Message Index after the chunk: channel id, then (log time, offset into the records) pairs with their byte
  // length.
  at = c + chunk_length;
  EXPECT_EQ(
      file.substr(at, 9 + 2 + 4 + 16),
      Bytes()
          .Record(kOpMessageIndex, Bytes().U16(1).U32(16).U64(1000).U64(schema_record.size() + channel_record.size()))
          .str());

  // The end: Footer (opcode 0x02, length 20, summary start, summary offset start, summary CRC), then the magic.
  const std::size_t footer = file.size() - 8 - 29;
  EXPECT_EQ(file.substr(file.size() - 8), kMagic);
  EXPECT_EQ(static_cast<std::uint8_t>(file[footer]), kOpFooter);
  EXPECT_EQ(Le(file, footer + 1, 8), 20u);
  const std::uint64_t summary_start = Le(file, footer + 9, 8);
  const std::uint64_t summary_offset_start = Le(file, footer + 17, 8);
  const std::uint64_t summary_crc = Le(file, footer + 25, 4);
  // Data End sits right before the summary, with the CRC of everything before it.
  const std::size_t data_end = summary_start - 13;
  EXPECT_EQ(static_cast<std::uint8_t>(file[data_end]), kOpDataEnd);
  EXPECT_EQ(Le(file, data_end + 1, 8), 4u);
  EXPECT_EQ(Le(file, data_end + 9, 4), Crc32(std::string_view(file).substr(0, data_end)));
  // The summary CRC covers the summary through the footer's summary_offset_start field.
  EXPECT_EQ(summary_crc, Crc32(std::string_view(file).substr(summary_start, footer + 25 - summary_start)));
  EXPECT_EQ(static_cast<std::uint8_t>(file[summary_start]), kOpSchema);
  EXPECT_EQ(static_cast<std::uint8_t>(file[summary_offset_start]), kOpSummaryOffset);
  // One Summary Offset (opcode, group start, group length) per group: Schema, Channel, Statistics, Chunk Index.
  std::vector<std::uint8_t> groups;
  for (std::size_t o = summary_offset_start; o < footer; o += 9 + 17) {
    ASSERT_EQ(static_cast<std::uint8_t>(file[o]), kOpSummaryOffset);
    ASSERT_EQ(Le(file, o + 1, 8), 17u);
    const auto opcode = static_cast<std::uint8_t>(file[o + 9]);
    groups.push_back(opcode);
    EXPECT_EQ(static_cast<std::uint8_t>(file[Le(file, o + 10, 8)]), opcode);
  }
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{kOpSchema, kOpChannel, kOpStatistics, kOpChunkIndex}));

  auto read = ReadAll(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->size(), 1u);
  EXPECT_EQ((*read)[0], (Message{1, 7, 1000, 900, "hello"}));
}

TEST_F(McapTest, TruncatedFilesGiveAnErrorAndAPrefixOfTheMessages) {
  const std::vector<Message> messages = MakeMessages(40, 60, 2);
  const std::string whole = Slurp(WriteRecording("whole.mcap", messages));
  ASSERT_FALSE(whole.empty());
  for (std::size_t cut = 0; cut < whole.size(); ++cut) {
    const std::string path = WriteBytes("cut.mcap", whole.substr(0, cut));
    std::string error;
    const std::vector<Message> read = ReadUntilError(path, error);
    ASSERT_FALSE(error.empty()) << "cut at " << cut;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find("byte "), std::string::npos) << error;
    ASSERT_LE(read.size(), messages.size());
    EXPECT_TRUE(std::equal(read.begin(), read.end(), messages.begin())) << "cut at " << cut;
  }
  std::string error;
  EXPECT_EQ(ReadUntilError(WriteBytes("cut.mcap", whole), error), messages);
  EXPECT_EQ(error, "");
}

TEST_F(McapTest, TruncatedMultiChunkFileKeepsTheCompleteChunks) {
  const std::vector<Message> messages = MakeMessages(2500, 2000, 3);
  const std::string whole = Slurp(WriteRecording("whole.mcap", messages));
  const std::vector<RawRecord> chunks = WithOpcode(TopLevelRecords(whole), kOpChunk);
  ASSERT_GE(chunks.size(), 2u);
  std::vector<std::size_t> cuts;
  for (std::size_t i = 1; i < 120; ++i) cuts.push_back(whole.size() * i / 120);
  for (const RawRecord& chunk : chunks) {
    for (std::size_t delta : {0, 1, 8, 9, 10, 50}) cuts.push_back(chunk.offset + delta);
    cuts.push_back(chunk.offset + 9 + chunk.length - 1);
    cuts.push_back(chunk.offset + 9 + chunk.length);
  }
  for (const std::size_t cut : cuts) {
    const std::string path = WriteBytes("cut.mcap", whole.substr(0, cut));
    std::string error;
    const std::vector<Message> read = ReadUntilError(path, error);
    ASSERT_FALSE(error.empty()) << "cut at " << cut;
    ASSERT_LE(read.size(), messages.size());
    EXPECT_TRUE(std::equal(read.begin(), read.end(), messages.begin())) << "cut at " << cut;
    // A cut past the end of the second chunk keeps at least the first chunk's messages.
    if (cut >= chunks[1].offset) {
      EXPECT_GT(read.size(), 0u) << "cut at " << cut;
    }
  }
}

TEST_F(McapTest, FlippedByteInAChunkGivesACrcError) {
  const std::string whole = Slurp(WriteRecording("whole.mcap", MakeMessages(200, 300, 4)));
  const std::vector<RawRecord> chunks = WithOpcode(TopLevelRecords(whole), kOpChunk);
  ASSERT_FALSE(chunks.empty());
  std::string damaged = whole;
  damaged[chunks[0].offset + 9 + 40 + 500] ^= 0x10;  // inside the records, past the chunk's own fields
  std::string error;
  const std::vector<Message> read = ReadUntilError(WriteBytes("damaged.mcap", damaged), error);
  EXPECT_NE(error.find("chunk CRC mismatch"), std::string::npos) << error;
  EXPECT_NE(error.find("byte " + std::to_string(chunks[0].offset)), std::string::npos) << error;
  EXPECT_TRUE(read.empty());  // the chunk is checked before any of its messages is returned
}

TEST_F(McapTest, FlippedByteOutsideChunksGivesASectionCrcError) {
  const std::string whole = Slurp(WriteRecording("whole.mcap", MakeMessages(200, 300, 5)));
  const std::vector<RawRecord> records = TopLevelRecords(whole);
  {
    // A Message Index is in the data section but outside any chunk: only the data section CRC covers it.
    const RawRecord index = WithOpcode(records, kOpMessageIndex).at(0);
    std::string damaged = whole;
    damaged[index.offset + 9 + 2 + 4 + 3] ^= 0x01;  // a log time in the index
    std::string error;
    ReadUntilError(WriteBytes("damaged.mcap", damaged), error);
    EXPECT_NE(error.find("data section CRC mismatch"), std::string::npos) << error;
  }
  {
    const RawRecord statistics = WithOpcode(records, kOpStatistics).at(0);
    std::string damaged = whole;
    damaged[statistics.offset + 9] ^= 0x01;  // the message count
    std::string error;
    const std::vector<Message> read = ReadUntilError(WriteBytes("damaged.mcap", damaged), error);
    EXPECT_NE(error.find("summary CRC mismatch"), std::string::npos) << error;
    EXPECT_EQ(read.size(), 200u);
  }
}

TEST_F(McapTest, BadMagicIsAnError) {
  {
    const std::string path = WriteBytes("text.mcap", "this is not an MCAP file, just text");
    auto reader = Reader::Open(path);
    ASSERT_FALSE(reader.ok());
    EXPECT_NE(reader.error().message.find(path), std::string::npos);
    EXPECT_NE(reader.error().message.find("bad magic"), std::string::npos);
  }
  {
    std::string file = Finish(StartFile());
    file[5] = '1';  // the major version byte
    auto reader = Reader::Open(WriteBytes("v1.mcap", file));
    ASSERT_FALSE(reader.ok());
    EXPECT_NE(reader.error().message.find("major version"), std::string::npos) << reader.error().message;
  }
  {
    std::string file = Finish(StartFile());
    file[file.size() - 1] = 'X';
    std::string error;
    ReadUntilError(WriteBytes("tail.mcap", file), error);
    EXPECT_NE(error.find("bad closing magic"), std::string::npos) << error;
  }
  {
    std::string error;
    ReadUntilError(WriteBytes("short.mcap", std::string("\x89MC", 3)), error);
    EXPECT_NE(error.find("too short"), std::string::npos) << error;
  }
  {
    // A Schema where the Header must be.
    Bytes b;
    b.Raw(kMagic).Record(kOpSchema, SchemaContent(1));
    std::string error;
    ReadUntilError(WriteBytes("no_header.mcap", Finish(b.str())), error);
    EXPECT_NE(error.find("expected a Header"), std::string::npos) << error;
  }
}

TEST_F(McapTest, UnknownOpcodesAreSkippedAndMessagesOutsideChunksRead) {
  Bytes chunk_records;
  chunk_records.Record(0x99, Bytes().Raw("private record inside a chunk"));
  chunk_records.Record(kOpMessage, MessageContent(1, 2, "in chunk"));
  Bytes data;
  data.Raw(StartFile());
  data.Record(0x80, Bytes().Raw("private record"));
  data.Record(0x00, Bytes());  // reserved opcode, empty
  data.Record(kOpSchema, SchemaContent(1));
  data.Record(kOpChannel, ChannelContent(1, 1));
  data.Record(kOpMessage, MessageContent(1, 1, "outside"));
  data.Record(0x20, Bytes().U64(12345).Str("a record from a future spec"));
  data.Record(kOpChunk, ChunkContent(chunk_records.str(), "", true));
  data.Record(kOpAttachment, Bytes().U64(1).U64(2).Str("name").Str("text/plain").U64(3).Raw("abc").U32(0));
  data.Record(kOpMessage, MessageContent(1, 3, ""));

  std::map<std::uint16_t, Channel> channels;
  auto read = ReadAll(WriteBytes("unknown.mcap", Finish(data.str())), nullptr, &channels);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->size(), 3u);
  EXPECT_EQ((*read)[0], (Message{1, 1, 101, 51, "outside"}));
  EXPECT_EQ((*read)[1], (Message{1, 2, 102, 52, "in chunk"}));
  EXPECT_EQ((*read)[2], (Message{1, 3, 103, 53, ""}));
  ASSERT_EQ(channels.size(), 1u);
  EXPECT_EQ(channels.at(1).topic, "/t");
}

TEST_F(McapTest, BadRecordsAreErrorsNamingThePlace) {
  const auto error_for = [&](const std::string& name, const std::string& file) {
    std::string error;
    ReadUntilError(WriteBytes(name, file), error);
    return error;
  };
  const std::string start = StartFile();
  const std::string defined =
      start + Bytes().Record(kOpSchema, SchemaContent(1)).Record(kOpChannel, ChannelContent(1, 1)).str();

  // A message on a channel never defined, at the message's offset.
  std::string error =
      error_for("unknown_channel.mcap", Finish(defined + Bytes().Record(kOpMessage, MessageContent(7, 0, "x")).str()));
  EXPECT_NE(error.find("channel 7"), std::string::npos) << error;
  EXPECT_NE(error.find("byte " + std::to_string(defined.size())), std::string::npos) << error;

  // A channel whose schema was never defined.
  error = error_for("unknown_schema.mcap", Finish(start + Bytes().Record(kOpChannel, ChannelContent(1, 4)).str()));
  EXPECT_NE(error.find("schema 4"), std::string::npos) << error;

  // A compression this reader does not handle.
  const std::string records = Bytes().Record(kOpMessage, MessageContent(1, 0, "x")).str();
  error = error_for("zstd.mcap", Finish(defined + Bytes().Record(kOpChunk, ChunkContent(records, "zstd", true)).str()));
  EXPECT_NE(error.find("compression \"zstd\""), std::string::npos) << error;

  // A record inside a chunk that claims more bytes than the chunk holds (CRC 0: not checked).
  std::string overrun = records;
  overrun[1] = static_cast<char>(overrun[1] + 5);
  error = error_for("overrun.mcap", Finish(defined + Bytes().Record(kOpChunk, ChunkContent(overrun, "", false)).str()));
  EXPECT_NE(error.find("overruns its chunk"), std::string::npos) << error;

  // A top-level record claiming 2^64 - 1 bytes: rejected from the length, nothing allocated.
  Bytes huge;
  huge.U8(kOpAttachment).U64(~std::uint64_t{0}).Raw("abc");
  error = error_for("huge.mcap", defined + huge.str());
  EXPECT_NE(error.find("overruns the end of the file"), std::string::npos) << error;

  // A schema whose data length runs past its record.
  Bytes schema;
  schema.U16(1).Str("S").Str("protobuf").U32(0xFFFFFFFFu).Raw("ab");
  error = error_for("schema_overrun.mcap", Finish(start + Bytes().Record(kOpSchema, schema).str()));
  EXPECT_NE(error.find("Schema fields overrun"), std::string::npos) << error;

  // A message shorter than its fixed fields.
  error = error_for("short_message.mcap", Finish(defined + Bytes().Record(kOpMessage, Bytes().U16(1).U32(0)).str()));
  EXPECT_NE(error.find("shorter than"), std::string::npos) << error;

  // The same channel id defined twice differently.
  Bytes other;
  other.U16(1).U16(1).Str("/other").Str("protobuf").U32(0);
  error = error_for("redefined.mcap", Finish(defined + Bytes().Record(kOpChannel, other).str()));
  EXPECT_NE(error.find("redefined"), std::string::npos) << error;

  // No Footer at all: the file just stops after a record.
  error = error_for("no_footer.mcap", defined);
  EXPECT_NE(error.find("without a Footer"), std::string::npos) << error;

  // Errors are sticky.
  auto reader = Reader::Open(WriteBytes("sticky.mcap", defined));
  ASSERT_TRUE(reader.ok());
  Message m;
  const Result<bool> first = (*reader)->Next(m);
  const Result<bool> second = (*reader)->Next(m);
  ASSERT_FALSE(first.ok());
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(first.error().message, second.error().message);
}

TEST_F(McapTest, RandomDamageNeverCrashes) {
  const std::vector<Message> messages = MakeMessages(60, 100, 6);
  const std::string whole = Slurp(WriteRecording("whole.mcap", messages));
  std::mt19937_64 random(7);
  int errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string damaged = whole;
    const int flips = 1 + static_cast<int>(random() % 4);
    for (int i = 0; i < flips; ++i) {
      damaged[random() % damaged.size()] = static_cast<char>(random());
    }
    std::string error;
    const std::vector<Message> read = ReadUntilError(WriteBytes("damaged.mcap", damaged), error);
    EXPECT_LE(read.size(), messages.size() + 10);  // a damaged opcode can turn an index into a message
    if (!error.empty()) ++errors;
  }
  // Almost every change is caught by a CRC, a length or a magic check.
  EXPECT_GT(errors, 380);
}

TEST_F(McapTest, EmptyRecordingHasSchemasAndChannelsInTheSummary) {
  const std::string path = PathFor("empty.mcap");
  {
    auto writer = Writer::Open(path);
    ASSERT_TRUE(writer.ok());
    const std::uint16_t schema = (*writer)->AddSchema("S", "protobuf", "");
    (*writer)->AddChannel(schema, "/t", "protobuf");
  }  // the destructor closes
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  auto read = ReadAll(path, &schemas, &channels);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(read->empty());
  EXPECT_EQ(schemas.size(), 1u);
  EXPECT_EQ(channels.size(), 1u);
  EXPECT_TRUE(WithOpcode(TopLevelRecords(Slurp(path)), kOpChunk).empty());
}

TEST_F(McapTest, WriterReportsMisuseAndBadPaths) {
  const std::string path = PathFor("closed.mcap");
  auto writer = Writer::Open(path);
  ASSERT_TRUE(writer.ok());
  const std::uint16_t channel = (*writer)->AddChannel(0, "/t", "raw");
  ASSERT_TRUE((*writer)->Write({channel, 0, 1, 1, "a"}).ok());

  const Status unknown = (*writer)->Write({99, 0, 1, 1, "a"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("channel 99"), std::string::npos);

  ASSERT_TRUE((*writer)->Close().ok());
  EXPECT_TRUE((*writer)->Close().ok());  // idempotent
  const Status late = (*writer)->Write({channel, 1, 2, 2, "b"});
  ASSERT_FALSE(late.ok());
  EXPECT_NE(late.error().message.find(path), std::string::npos);
  EXPECT_NE(late.error().message.find("after Close"), std::string::npos);
  auto read = ReadAll(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->size(), 1u);

  const std::string missing_directory = PathFor("no/such/dir/x.mcap");
  auto unopened = Writer::Open(missing_directory);
  ASSERT_FALSE(unopened.ok());
  EXPECT_NE(unopened.error().message.find(missing_directory), std::string::npos);
  auto unread = Reader::Open(missing_directory);
  ASSERT_FALSE(unread.ok());
  EXPECT_NE(unread.error().message.find(missing_directory), std::string::npos);
  auto directory = Reader::Open(directory_.string());
  ASSERT_FALSE(directory.ok());
  EXPECT_NE(directory.error().message.find("is a directory"), std::string::npos);
}

TEST_F(McapTest, WriteErrorsAreReportedWithThePath) {
  // /dev/full accepts the open and fails every write with ENOSPC.
  ASSERT_TRUE(std::filesystem::exists("/dev/full")) << "Linux's /dev/full is the test's full disk";
  auto writer = Writer::Open("/dev/full");
  Status status = Ok{};
  if (writer.ok()) {
    const std::uint16_t channel = (*writer)->AddChannel(0, "/t", "raw");
    status = (*writer)->Write({channel, 0, 1, 1, std::string(Writer::kChunkSizeBytes, 'x')});
    if (status.ok()) status = (*writer)->Close();
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.error().message.find("/dev/full"), std::string::npos) << status.error().message;
    EXPECT_FALSE((*writer)->Close().ok());  // the first result, again
  } else {
    EXPECT_NE(writer.error().message.find("/dev/full"), std::string::npos);
  }
}

}  // namespace
}  // namespace nomo::bus::mcap
