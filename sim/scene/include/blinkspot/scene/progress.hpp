// progress.hpp: a one-line progress bar on stderr, redrawn only when its text changes.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace blinkspot::scene {

class Progress {
 public:
  Progress(std::string label, int total, bool enabled = true)
      : label_(std::move(label)),
        total_(total),
        enabled_(enabled),
        start_(std::chrono::steady_clock::now()) {}
  void update(int done) {
    if (!enabled_ || total_ <= 0) return;
    constexpr int kWidth = 30;
    const int filled = done * kWidth / total_;
    const int pct = done * 100 / total_;
    if (pct == last_pct_) return;
    last_pct_ = pct;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r%s [%s%s] %3d%% %d/%d %.1f fps", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), pct,
                 done, total_, s > 0 ? done / s : 0.0);
    if (done >= total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  int total_;
  bool enabled_;
  int last_pct_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace blinkspot::scene
