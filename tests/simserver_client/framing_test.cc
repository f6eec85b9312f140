#include "nomo/simserver_client/framing.h"

#include <gtest/gtest.h>

namespace nomo::wire {
namespace {

TEST(FramingTest, BigEndianLengthPrefix) {
  std::string out;
  AppendFrame("(syn)", out);
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out.substr(0, 4), std::string("\0\0\0\x05", 4));
  EXPECT_EQ(out.substr(4), "(syn)");
}

TEST(FramingTest, ReassemblesArbitraryPieces) {
  std::string stream;
  for (int i = 0; i < 50; ++i) AppendFrame("(msg " + std::to_string(i) + ")", stream);
  AppendFrame("", stream);
  for (std::size_t piece : {1u, 3u, 7u, 64u, 100000u}) {
    FrameReader reader;
    std::vector<std::string> got;
    for (std::size_t i = 0; i < stream.size(); i += piece) {
      reader.Append(stream.data() + i, std::min(piece, stream.size() - i));
      while (auto f = reader.Next()) got.emplace_back(*f);
    }
    ASSERT_EQ(got.size(), 51u) << piece;
    EXPECT_EQ(got[49], "(msg 49)");
    EXPECT_EQ(got[50], "");
    EXPECT_EQ(reader.buffered_bytes(), 0u);
    EXPECT_FALSE(reader.error().has_value());
  }
}

TEST(FramingTest, MissingPrefixIsDetectedNotWaitedFor) {
  // "(scene ..." without a prefix reads as 0x28736365 = 678,650,725 bytes (reference, edge_cases.txt).
  FrameReader reader;
  const std::string raw = "(scene rsg/agent/nao/nao.rsg)";
  reader.Append(raw.data(), raw.size());
  EXPECT_FALSE(reader.Next().has_value());
  ASSERT_TRUE(reader.error().has_value());
  EXPECT_NE(reader.error()->find("678650725"), std::string::npos) << *reader.error();
}

TEST(FramingTest, TenMegabyteHeaderRejected) {
  FrameReader reader(1u << 20);
  const std::string header("\x00\xa0\x00\x00", 4);  // 10,485,760 bytes
  reader.Append(header.data(), header.size());
  EXPECT_FALSE(reader.Next().has_value());
  EXPECT_TRUE(reader.error().has_value());
}

}  // namespace
}  // namespace nomo::wire
