#include "nomo/simserver_client/roboviz_draw.h"

#include <gtest/gtest.h>

namespace nomo::wire::roboviz {
namespace {

Shape Line(const std::string& set) {
  Shape s;
  s.kind = ShapeKind::kLine;
  s.points_m = {{1.5, -2.25, 0.0}, {-12.345, 3.0, 0.5}};
  s.thickness = 2.0;
  s.color = {255, 0, 10, 255};
  s.set = set;
  return s;
}

TEST(RobovizDraw, LineBytesAreTheProtocolsLayout) {
  const std::string bytes = Encode(Line("a.b"));
  // 2 header bytes, 7 numbers of 6 characters, 3 colour bytes, the set name and its NUL.
  ASSERT_EQ(bytes.size(), 2u + 7 * 6 + 3 + 3 + 1);
  EXPECT_EQ(bytes[0], 1);
  EXPECT_EQ(bytes[1], 1);
  EXPECT_EQ(bytes.substr(2, 6), "1.5000");
  EXPECT_EQ(bytes.substr(8, 6), "-2.250");
  EXPECT_EQ(bytes.substr(20, 6), "-12.34");  // cut, not rounded, as printf "%6f" then six characters
  EXPECT_EQ(static_cast<unsigned char>(bytes[44]), 255);
  EXPECT_EQ(bytes.substr(47), std::string("a.b") + '\0');
}

TEST(RobovizDraw, EveryShapeRoundTrips) {
  std::vector<Shape> shapes;
  Shape c;
  c.kind = ShapeKind::kCircle;
  c.points_m = {{3.0, 4.0, 0.0}};
  c.size = 0.25;
  c.thickness = 3.0;
  c.set = "t.1.pose";
  shapes.push_back(c);
  shapes.push_back(Line("t.1.path"));
  Shape p = c;
  p.kind = ShapeKind::kPoint;
  p.points_m = {{-1.0, 2.0, 0.3}};
  p.size = 5.0;
  shapes.push_back(p);
  Shape sp = p;
  sp.kind = ShapeKind::kSphere;
  sp.size = 0.06;
  shapes.push_back(sp);
  Shape poly;
  poly.kind = ShapeKind::kPolygon;
  poly.points_m = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.1}};
  poly.color = {1, 2, 3, 128};
  poly.set = "t.1.area";
  shapes.push_back(poly);
  Shape a = p;
  a.kind = ShapeKind::kAnnotation;
  a.text = "support";
  shapes.push_back(a);

  std::string datagram;
  for (const Shape& s : shapes) datagram += Encode(s);
  datagram += Encode(BufferSwap{"t.1."});
  const Decoded d = Decode(datagram);
  ASSERT_TRUE(d.error.empty()) << d.error;
  ASSERT_EQ(d.commands.size(), shapes.size() + 1);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const Shape& got = std::get<Shape>(d.commands[i]);
    EXPECT_EQ(got.kind, shapes[i].kind) << i;
    EXPECT_EQ(got.set, shapes[i].set) << i;
    ASSERT_EQ(got.points_m.size(), shapes[i].points_m.size()) << i;
    for (std::size_t k = 0; k < got.points_m.size(); ++k) {
      EXPECT_NEAR((got.points_m[k] - shapes[i].points_m[k]).norm(), 0.0, 0.01) << i;
    }
  }
  EXPECT_NEAR(std::get<Shape>(d.commands[0]).size, 0.25, 1e-6);
  EXPECT_NEAR(std::get<Shape>(d.commands[0]).thickness, 3.0, 1e-6);
  EXPECT_EQ(std::get<Shape>(d.commands[4]).color.a, 128);
  EXPECT_EQ(std::get<Shape>(d.commands[5]).text, "support");
  EXPECT_EQ(std::get<BufferSwap>(d.commands.back()).set, "t.1.");
}

TEST(RobovizDraw, HugeAndNonFiniteNumbersStaySixCharacters) {
  Shape s;
  s.kind = ShapeKind::kPoint;
  s.points_m = {{1e9, -1e9, std::nan("")}};
  const std::string bytes = Encode(s);
  ASSERT_EQ(bytes.size(), 2u + 4 * 6 + 3 + 1);
  const Decoded d = Decode(bytes);
  ASSERT_TRUE(d.error.empty()) << d.error;
  const Shape& got = std::get<Shape>(d.commands[0]);
  EXPECT_DOUBLE_EQ(got.points_m[0].x(), 999999.0);
  EXPECT_DOUBLE_EQ(got.points_m[0].y(), -99999.0);
  EXPECT_DOUBLE_EQ(got.points_m[0].z(), 0.0);
}

TEST(RobovizDraw, ACutShortDatagramKeepsTheCommandsBeforeIt) {
  const std::string first = Encode(Line("x"));
  const std::string second = Encode(Line("y"));
  const Decoded d = Decode(first + second.substr(0, 20));
  ASSERT_EQ(d.commands.size(), 1u);
  EXPECT_EQ(d.error, "byte " + std::to_string(first.size()) + ": line cut short or not six-character numbers");
}

TEST(RobovizDraw, UnknownCommandsAndGarbageAreErrorsNamingTheByte) {
  EXPECT_EQ(Decode(std::string("\x07\x01zzz", 5)).error, "byte 0: unknown command 7/1");
  std::string bad = Encode(Line("z"));
  bad.replace(2, 6, "abcdef");
  const Decoded d = Decode(bad);
  EXPECT_TRUE(d.commands.empty());
  EXPECT_EQ(d.error, "byte 0: line cut short or not six-character numbers");
  EXPECT_EQ(Decode(std::string("\x00", 1)).error, "byte 0: command cut short");
  EXPECT_EQ(Decode(std::string("\x00\x00noterminator", 14)).error, "byte 0: buffer swap without its set name");
}

}  // namespace
}  // namespace nomo::wire::roboviz
