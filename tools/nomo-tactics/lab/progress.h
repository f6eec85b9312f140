#pragma once
// A progress bar on stderr for long runs: redrawn in place on a terminal, a line per tenth otherwise
// (logs stay readable).

#include <cstdio>
#include <string>

#include <unistd.h>

namespace nomo::tactics {

class Progress {
 public:
  Progress(std::string what, bool enabled) : what_(std::move(what)), enabled_(enabled), tty_(isatty(2) != 0) {}
  void Update(int done, int total) {
    if (!enabled_ || total <= 0) return;
    if (tty_) {
      const int width = 30, filled = done * width / total;
      std::fprintf(stderr, "\r%s [%s%s] %d/%d", what_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), done, total);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done * 10 / total != last_tenth_ || done == total) {
      last_tenth_ = done * 10 / total;
      std::fprintf(stderr, "%s: %d/%d\n", what_.c_str(), done, total);
    }
  }

 private:
  std::string what_;
  bool enabled_, tty_;
  int last_tenth_ = 0;
};

}  // namespace nomo::tactics
