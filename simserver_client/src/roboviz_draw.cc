#include "nomo/simserver_client/roboviz_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace nomo::wire::roboviz {
namespace {

constexpr int kNumberChars = 6;

void PutNumber(std::string& out, double v) {
  if (!std::isfinite(v)) v = 0.0;
  v = std::clamp(v, -99999.0, 999999.0);  // what six characters can hold
  char text[64];
  const int n = std::snprintf(text, sizeof text, "%f", v);  // at least 8 characters ("0.000000")
  out.append(text, static_cast<std::size_t>(std::min(n, kNumberChars)));
}

void PutColor(std::string& out, const Rgba& c, bool alpha) {
  out += static_cast<char>(c.r);
  out += static_cast<char>(c.g);
  out += static_cast<char>(c.b);
  if (alpha) out += static_cast<char>(c.a);
}

void PutString(std::string& out, const std::string& s) {
  out.append(s.data(), std::min(s.size(), std::strlen(s.c_str())));  // never a NUL inside
  out += '\0';
}

// Reads one datagram front to back; every failure names the byte where the command began.
class Reader {
 public:
  explicit Reader(std::string_view data) : data_(data) {}
  bool done() const { return pos_ >= data_.size(); }
  std::size_t pos() const { return pos_; }

  bool Byte(std::uint8_t& b) {
    if (pos_ >= data_.size()) return false;
    b = static_cast<std::uint8_t>(data_[pos_++]);
    return true;
  }
  bool Number(double& v) {
    if (data_.size() - pos_ < kNumberChars) return false;
    char text[kNumberChars + 1];
    std::memcpy(text, data_.data() + pos_, kNumberChars);
    text[kNumberChars] = '\0';
    char* end = nullptr;
    v = std::strtod(text, &end);
    if (end == text || !std::isfinite(v)) return false;
    for (const char* c = end; *c; ++c) {
      if (*c != ' ') return false;
    }
    pos_ += kNumberChars;
    return true;
  }
  bool Point(Eigen::Vector3d& p, bool with_z) {
    p.z() = 0.0;
    return Number(p.x()) && Number(p.y()) && (!with_z || Number(p.z()));
  }
  bool Color(Rgba& c, bool alpha) {
    if (!Byte(c.r) || !Byte(c.g) || !Byte(c.b)) return false;
    c.a = 255;
    return !alpha || Byte(c.a);
  }
  bool String(std::string& s) {
    const std::size_t nul = data_.find('\0', pos_);
    if (nul == std::string_view::npos) return false;
    s.assign(data_.substr(pos_, nul - pos_));
    pos_ = nul + 1;
    return true;
  }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
};

const char* KindName(ShapeKind k) {
  switch (k) {
    case ShapeKind::kCircle: return "circle";
    case ShapeKind::kLine: return "line";
    case ShapeKind::kPoint: return "point";
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kPolygon: return "polygon";
    case ShapeKind::kAnnotation: return "annotation";
  }
  return "shape";
}

}  // namespace

void AppendEncoded(std::string& out, const Shape& s) {
  const auto point = [&](std::size_t i, bool with_z) {
    const Eigen::Vector3d p = i < s.points_m.size() ? s.points_m[i] : Eigen::Vector3d::Zero();
    PutNumber(out, p.x());
    PutNumber(out, p.y());
    if (with_z) PutNumber(out, p.z());
  };
  switch (s.kind) {
    case ShapeKind::kCircle:
      out += '\1', out += '\0';
      point(0, false);
      PutNumber(out, s.size);
      PutNumber(out, s.thickness);
      PutColor(out, s.color, false);
      break;
    case ShapeKind::kLine:
      out += '\1', out += '\1';
      point(0, true);
      point(1, true);
      PutNumber(out, s.thickness);
      PutColor(out, s.color, false);
      break;
    case ShapeKind::kPoint:
      out += '\1', out += '\2';
      point(0, true);
      PutNumber(out, s.size);
      PutColor(out, s.color, false);
      break;
    case ShapeKind::kSphere:
      out += '\1', out += '\3';
      point(0, true);
      PutNumber(out, s.size);
      PutColor(out, s.color, false);
      break;
    case ShapeKind::kPolygon: {
      const std::size_t n = std::min<std::size_t>(s.points_m.size(), 255);
      out += '\1', out += '\4';
      out += static_cast<char>(n);
      PutColor(out, s.color, true);
      for (std::size_t i = 0; i < n; ++i) point(i, true);
      break;
    }
    case ShapeKind::kAnnotation:
      out += '\2', out += '\0';
      point(0, true);
      PutColor(out, s.color, false);
      PutString(out, s.text);
      break;
  }
  PutString(out, s.set);
}

void AppendEncoded(std::string& out, const BufferSwap& swap) {
  out += '\0', out += '\0';
  PutString(out, swap.set);
}

std::string Encode(const Shape& shape) {
  std::string out;
  AppendEncoded(out, shape);
  return out;
}

std::string Encode(const BufferSwap& swap) {
  std::string out;
  AppendEncoded(out, swap);
  return out;
}

Decoded Decode(std::string_view datagram) {
  Decoded d;
  Reader r(datagram);
  while (!r.done()) {
    const std::size_t start = r.pos();
    std::uint8_t group = 0, kind = 0;
    if (!r.Byte(group) || !r.Byte(kind)) {
      d.error = "byte " + std::to_string(start) + ": command cut short";
      return d;
    }
    if (group == 0 && kind == 0) {
      BufferSwap swap;
      if (!r.String(swap.set)) {
        d.error = "byte " + std::to_string(start) + ": buffer swap without its set name";
        return d;
      }
      d.commands.emplace_back(std::move(swap));
      continue;
    }
    Shape s;
    bool ok = false;
    Eigen::Vector3d a, b;
    if (group == 1 && kind <= 4) {
      s.kind = static_cast<ShapeKind>(kind);
      switch (s.kind) {
        case ShapeKind::kCircle:
          ok = r.Point(a, false) && r.Number(s.size) && r.Number(s.thickness) && r.Color(s.color, false);
          s.points_m = {a};
          break;
        case ShapeKind::kLine:
          ok = r.Point(a, true) && r.Point(b, true) && r.Number(s.thickness) && r.Color(s.color, false);
          s.points_m = {a, b};
          break;
        case ShapeKind::kPoint:
        case ShapeKind::kSphere:
          ok = r.Point(a, true) && r.Number(s.size) && r.Color(s.color, false);
          s.points_m = {a};
          break;
        case ShapeKind::kPolygon: {
          std::uint8_t n = 0;
          ok = r.Byte(n) && r.Color(s.color, true);
          for (int i = 0; ok && i < n; ++i) {
            ok = r.Point(a, true);
            s.points_m.push_back(a);
          }
          break;
        }
        case ShapeKind::kAnnotation: break;
      }
    } else if (group == 2 && kind == 0) {
      s.kind = ShapeKind::kAnnotation;
      ok = r.Point(a, true) && r.Color(s.color, false) && r.String(s.text);
      s.points_m = {a};
    } else {
      d.error = "byte " + std::to_string(start) + ": unknown command " + std::to_string(group) + "/" + std::to_string(kind);
      return d;
    }
    if (!ok || !r.String(s.set)) {
      d.error = "byte " + std::to_string(start) + ": " + KindName(s.kind) + " cut short or not six-character numbers";
      return d;
    }
    d.commands.emplace_back(std::move(s));
  }
  return d;
}

}  // namespace nomo::wire::roboviz
