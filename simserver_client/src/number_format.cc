#include <charconv>
#include <cmath>
#include <string>

#include "nomo/simserver_client/perception_codec.h"

namespace nomo::wire {

void AppendFixed2(std::string& out, double value) {
  if (!std::isfinite(value)) value = 0.0;  // never put nan/inf on the wire; the server cannot produce them
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value, std::chars_format::fixed, 2);
  if (res.ec != std::errc()) {
    out += "0.00";  // |value| beyond 1e60: not a physical quantity
    return;
  }
  out.append(buf, res.ptr);
}

}  // namespace nomo::wire
