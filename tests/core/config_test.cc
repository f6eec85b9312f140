#include "nomo/core/config.h"

#include <gtest/gtest.h>

namespace nomo {
namespace {

TEST(ConfigTest, ReadsTypedValues) {
  auto doc = ConfigDocument::Parse("a = 1.5\nn = 3\nflag = true\nname = \"x\"\nv = [1, 2.5, -3]\n[sub]\nk = 2\n", "t.toml");
  ASSERT_TRUE(doc.ok()) << doc.error().message;
  ConfigTable root = (*doc)->Root();
  EXPECT_DOUBLE_EQ(root.Double("a", 0, 10), 1.5);
  EXPECT_EQ(root.Int("n", 0, 10), 3);
  EXPECT_TRUE(root.Bool("flag"));
  EXPECT_EQ(root.String("name"), "x");
  EXPECT_EQ(root.Vector3("v"), Eigen::Vector3d(1, 2.5, -3));
  EXPECT_DOUBLE_EQ(root.Table("sub").Double("k", 0, 5), 2.0);  // integers read as doubles
  EXPECT_FALSE(root.OptionalDouble("absent", 0, 1).has_value());
  EXPECT_TRUE((*doc)->Finish().ok());
}

TEST(ConfigTest, UnknownKeysAreErrorsWithPosition) {
  auto doc = ConfigDocument::Parse("omega = 3.0\nalpha = 1.0\n[sub]\nk = 1\nextra = 2\n", "config/walk/type0.toml");
  ASSERT_TRUE(doc.ok());
  ConfigTable root = (*doc)->Root();
  root.Double("alpha", 0, 2);
  root.Table("sub").Double("k", 0, 2);
  const Status s = (*doc)->Finish();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("config/walk/type0.toml:1:1: unknown key \"omega\""), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("config/walk/type0.toml:5:1: unknown key \"sub.extra\""), std::string::npos)
      << s.error().message;
}

TEST(ConfigTest, RangeTypeAndMissingErrors) {
  auto doc = ConfigDocument::Parse("a = 11.0\nb = \"text\"\nc = 1.5\nd = nan\n", "x.toml");
  ASSERT_TRUE(doc.ok());
  ConfigTable root = (*doc)->Root();
  EXPECT_DOUBLE_EQ(root.Double("a", 0, 10, -1.0), -1.0);  // fallback returned, error recorded
  root.Double("b", 0, 10);
  root.Int("c", 0, 10);
  root.Double("d", -1, 1);
  root.Double("missing", 0, 1);
  const std::string msg = (*doc)->Finish().error().message;
  EXPECT_NE(msg.find("x.toml:1:5: a = 11 is out of range [0, 10]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x.toml:2:5: b must be a number"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x.toml:3:5: c must be an integer"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x.toml:4:5: d = nan is out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key \"missing\""), std::string::npos) << msg;
}

TEST(ConfigTest, SyntaxErrorHasLineAndColumn) {
  auto doc = ConfigDocument::Parse("a = 1\nb = = 2\n", "broken.toml");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.error().message.rfind("broken.toml:2:", 0), 0u) << doc.error().message;
}

TEST(ConfigTest, MissingFile) {
  auto doc = ConfigDocument::Load("/nonexistent/dir/none.toml");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.error().message, "/nonexistent/dir/none.toml: cannot open config file");
}

TEST(ConfigTest, GarbageBytesDoNotCrash) {
  std::string garbage;
  for (int i = 0; i < 4096; ++i) garbage.push_back(static_cast<char>((i * 131 + 7) % 256));
  auto doc = ConfigDocument::Parse(garbage, "garbage.toml");
  EXPECT_FALSE(doc.ok());
}

}  // namespace
}  // namespace nomo
