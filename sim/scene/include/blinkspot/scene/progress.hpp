// progress.hpp: progress on stderr, decided as `blinkspot extract` does (docs/extract.md): on a
// terminal a one-line bar redrawn with '\r' when its text changes; otherwise (a log file, a
// pipe) no '\r' at all: for runs of more than kLineEvery frames, one plain line every
// kLineEvery frames and at the end, and nothing for shorter runs.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace blinkspot::scene {

class Progress {
 public:
  static constexpr int kLineEvery = 1000;

  Progress(std::string label, int total, bool enabled = true)
      : label_(std::move(label)),
        total_(total),
        enabled_(enabled),
        tty_(isatty(fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}
  void update(int done) {
    if (!enabled_ || total_ <= 0) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fps = s > 0 ? done / s : 0.0;
    if (!tty_) {
      if (total_ > kLineEvery && done != last_done_ && (done % kLineEvery == 0 || done == total_))
        std::fprintf(stderr, "%s: %d/%d frames, %.1f fps\n", label_.c_str(), done, total_, fps);
      last_done_ = done;
      return;
    }
    constexpr int kWidth = 30;
    const int filled = done * kWidth / total_;
    const int pct = done * 100 / total_;
    if (pct == last_pct_) return;
    last_pct_ = pct;
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %d/%d %.1f fps", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), pct,
                 done, total_, fps);
    if (done >= total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool tty_;
  int last_pct_ = -1;
  int last_done_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace blinkspot::scene
