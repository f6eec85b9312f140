#include "view/drawings.h"

#include <chrono>
#include <cstdio>

#include <poll.h>

#include <boost/asio.hpp>

namespace nomo::view {

namespace rv = wire::roboviz;

void DrawingBoard::Receive(std::string_view datagram) {
  rv::Decoded d = rv::Decode(datagram);
  std::lock_guard lock(mutex_);
  ++datagrams_;
  if (!d.error.empty()) {
    ++bad_;
    last_error_ = d.error;
  }
  for (rv::Command& c : d.commands) {
    if (auto* swap = std::get_if<rv::BufferSwap>(&c)) {
      bool any = false;
      for (auto it = sets_.lower_bound(swap->set); it != sets_.end() && it->first.compare(0, swap->set.size(), swap->set) == 0;) {
        back_shapes_ -= it->second.back.size();
        it->second.shown = std::move(it->second.back);
        it->second.back.clear();
        any = true;
        // A set swapped empty is shown as nothing: forget it, so that new names always find room.
        it = it->second.shown.empty() ? sets_.erase(it) : std::next(it);
      }
      if (any) ++version_;
      continue;
    }
    rv::Shape& s = std::get<rv::Shape>(c);
    if (s.set.size() > kMaxTextBytes) s.set.resize(kMaxTextBytes);
    if (s.text.size() > kMaxTextBytes) s.text.resize(kMaxTextBytes);
    if (back_shapes_ >= kMaxShapes) {
      ++dropped_;
      continue;
    }
    auto it = sets_.find(s.set);
    if (it == sets_.end()) {
      if (sets_.size() >= kMaxSets) {
        ++dropped_;
        continue;
      }
      it = sets_.emplace(s.set, Set{}).first;
    }
    if (it->second.back.size() >= kMaxShapesPerSet) {
      ++dropped_;
      continue;
    }
    it->second.back.push_back(std::move(s));
    ++back_shapes_;
  }
}

std::int64_t DrawingBoard::version() const {
  std::lock_guard lock(mutex_);
  return version_;
}
std::int64_t DrawingBoard::datagrams() const {
  std::lock_guard lock(mutex_);
  return datagrams_;
}
std::int64_t DrawingBoard::bad_datagrams() const {
  std::lock_guard lock(mutex_);
  return bad_;
}
std::string DrawingBoard::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

nlohmann::json DrawingBoard::Shown() const {
  static const char* kKinds[] = {"circle", "line", "point", "sphere", "polygon", "annotation"};
  std::lock_guard lock(mutex_);
  nlohmann::json sets = nlohmann::json::object();
  for (const auto& [name, set] : sets_) {
    if (set.shown.empty()) continue;
    nlohmann::json shapes = nlohmann::json::array();
    for (const rv::Shape& s : set.shown) {
      nlohmann::json p = nlohmann::json::array();
      for (const Eigen::Vector3d& v : s.points_m) p.push_back({v.x(), v.y(), v.z()});
      nlohmann::json j = {{"k", kKinds[static_cast<int>(s.kind)]}, {"p", std::move(p)}, {"s", s.size}, {"w", s.thickness},
                          {"c", {s.color.r, s.color.g, s.color.b, s.color.a}}};
      if (s.kind == rv::ShapeKind::kAnnotation) j["text"] = s.text;
      shapes.push_back(std::move(j));
    }
    sets[name] = std::move(shapes);
  }
  return {{"version", version_}, {"sets", std::move(sets)}, {"datagrams", datagrams_}, {"bad", bad_},
          {"error", last_error_}};
}

bool ReceiveDrawings(const std::string& host, int port, DrawingBoard& board, const std::atomic<bool>& stop) {
  namespace net = boost::asio;
  using net::ip::udp;
  net::io_context io;
  udp::socket socket(io);
  boost::system::error_code ec;
  const auto address = net::ip::make_address(host, ec);
  if (!ec) socket.open(address.is_v6() ? udp::v6() : udp::v4(), ec);
  if (!ec) socket.bind(udp::endpoint(address, static_cast<unsigned short>(port)), ec);
  if (ec) {
    std::fprintf(stderr, "nomo-view: drawings on %s:%d (UDP): %s\n", host.c_str(), port, ec.message().c_str());
    return false;
  }
  socket.non_blocking(true);
  std::string buffer(65536, '\0');
  while (!stop) {
    udp::endpoint from;
    const std::size_t n = socket.receive_from(net::buffer(buffer), from, 0, ec);
    if (ec == net::error::would_block || ec == net::error::try_again) {
      pollfd fd{socket.native_handle(), POLLIN, 0};
      ::poll(&fd, 1, 100);  // a timeout, so that `stop` is seen
      continue;
    }
    if (ec) continue;
    board.Receive(std::string_view(buffer.data(), n));
  }
  return true;
}

}  // namespace nomo::view
