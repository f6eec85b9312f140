#pragma once
// nomo-view's web server (Boost.Beast): the viewer's static files, a small JSON API over HTTP and a
// WebSocket that pushes what changes. Bound to 127.0.0.1 unless told otherwise.
//   GET /                      the viewer (index.html and its assets from the web folder)
//   GET /api/status            {"status": FrameStore status, "timeline": [[frame, t, mode, l, r], ...]}
//   GET /api/frames?from=N&count=M   {"from": N, "frames": [frame, ...]} (M <= 2000)
//   GET /api/drawings          the drawings shown now (DrawingBoard::Shown)
//   GET /api/beliefs?t=T       {"t": T, "beliefs": BeliefLog::At(T)} (empty without a bus recording)
//   WS  /ws                    {"type": "status"|"frames"|"draw", ...}: status when it changes, every new
//                              frame of a live game, the drawings at each new version

#include <atomic>
#include <memory>
#include <string>

#include "nomo/core/error.h"
#include "view/beliefs.h"
#include "view/drawings.h"
#include "view/frames.h"

namespace nomo::view {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8300;  // 0: any free port (the bound one is port())
  std::string web_dir;
  const BeliefLog* beliefs = nullptr;  // a bus recording's beliefs, when given
};

class ViewServer {
 public:
  // Binds or says why not.
  static Result<std::unique_ptr<ViewServer>> Start(const ServerOptions& options, FrameStore& frames, DrawingBoard* drawings);
  ~ViewServer();
  int port() const;
  // Serves until `stop`.
  void Run(const std::atomic<bool>& stop);

  struct Impl;

 private:
  explicit ViewServer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace nomo::view
