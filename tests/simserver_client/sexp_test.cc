#include "nomo/simserver_client/sexp.h"

#include <gtest/gtest.h>

namespace nomo::wire {
namespace {

TEST(SexpTest, ParsesNestedLists) {
  SexpParser p;
  ASSERT_FALSE(p.Parse("(time (now 1.82))(GS (sl 0) (pm PlayOn))").has_value());
  ASSERT_EQ(p.top_level_count(), 2u);
  const Sexp time = p.top_level(0);
  EXPECT_EQ(time.head(), "time");
  EXPECT_EQ(time.child(1).head(), "now");
  EXPECT_EQ(time.child(1).child(1).atom(), "1.82");
  EXPECT_FALSE(time.child(2).valid());
  EXPECT_EQ(p.top_level(1).child(2).child(1).atom(), "PlayOn");
  EXPECT_EQ(p.top_level(1).offset(), 17u);
}

TEST(SexpTest, ErrorsCarryTheByteOffset) {
  SexpParser p;
  auto err = p.Parse("(a b))");
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->offset, 5u);
  EXPECT_EQ(p.top_level_count(), 1u);  // the complete list before the error survives
  err = p.Parse("(a (b c) (d");
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->offset, 0u);
  EXPECT_NE(err->what.find("unbalanced '('"), std::string::npos);
  err = p.Parse("(a \x01)");
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->offset, 3u);
  err = p.Parse("stray (a)");
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->offset, 0u);
}

TEST(SexpTest, LenientModeSkipsLikeTheServer) {
  SexpParser p;
  const SexpOptions lenient{.allow_top_level_atoms = true, .skip_invalid_bytes = true};
  ASSERT_FALSE(p.Parse("junk (he1 1.0) \xff\xfe (syn)", lenient).has_value());
  ASSERT_EQ(p.top_level_count(), 2u);
  EXPECT_EQ(p.top_level(1).head(), "syn");
}

TEST(SexpTest, EnforcesLimits) {
  SexpParser p(SexpLimits{.max_message_bytes = 64, .max_depth = 4, .max_nodes = 10});
  EXPECT_TRUE(p.Parse(std::string(65, 'a')).has_value());
  EXPECT_TRUE(p.Parse("(((((a)))))").has_value());
  EXPECT_FALSE(p.Parse("((((a))))").has_value());
  EXPECT_TRUE(p.Parse("(a b c d e f g h i j k)").has_value());
  SexpParser deep;
  EXPECT_TRUE(deep.Parse(std::string(100000, '(')).has_value());
}

TEST(SexpTest, StrictNumbers) {
  EXPECT_EQ(ParseDouble("-0.00"), 0.0);
  EXPECT_EQ(ParseDouble("8.74228e-08"), 8.74228e-08);
  EXPECT_EQ(ParseDouble("+1.5"), 1.5);
  EXPECT_FALSE(ParseDouble("nan").has_value());
  EXPECT_FALSE(ParseDouble("inf").has_value());
  EXPECT_FALSE(ParseDouble("1e999").has_value());
  EXPECT_FALSE(ParseDouble("1.0abc").has_value());
  EXPECT_FALSE(ParseDouble("").has_value());
  EXPECT_FALSE(ParseDouble("abc").has_value());
  EXPECT_EQ(ParseInt("11"), 11);
  EXPECT_FALSE(ParseInt("1.5").has_value());
  EXPECT_FALSE(ParseInt("99999999999999999999999").has_value());
}

}  // namespace
}  // namespace nomo::wire
