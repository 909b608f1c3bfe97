// stall_model.cpp: the host's stall windows (stall_model.hpp). Pure arithmetic on integer
// picoseconds, so that the DMA engine and the host consumer see exactly the same windows.
#include "blinkspot/board/stall_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace blinkspot::board {
namespace {

constexpr double kPsPerUs = 1e6;
constexpr double kPsPerMs = 1e9;

std::int64_t to_ps(double value, double scale) {
  return static_cast<std::int64_t>(std::llround(value * scale));
}

}  // namespace

std::string StallSpec::describe() const {
  std::ostringstream s;
  switch (kind) {
    case Kind::kSteady:
      s << "steady reader (no stalls)";
      break;
    case Kind::kPeriodic:
      s << "stall " << stall_us << " us every " << every_ms << " ms";
      break;
    case Kind::kTrace:
      s << "stall trace " << trace_path << " (" << windows.size() << " windows)";
      break;
  }
  return s.str();
}

std::vector<StallWindow> read_stall_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the stall trace");
  std::vector<StallWindow> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    double start = 0, length = 0;
    if (!(ls >> start)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 'START_US LENGTH_US'");
    }
    std::string rest;
    if (!(ls >> length) || (ls >> rest))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 'START_US LENGTH_US'");
    if (!(start >= 0) || !(length > 0) || !std::isfinite(start) || !std::isfinite(length))
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": start must be >= 0 and length > 0 (microseconds)");
    StallWindow w{to_ps(start, kPsPerUs), to_ps(start + length, kPsPerUs)};
    if (!out.empty() && w.start_ps < out.back().end_ps)
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": windows must be in time order and must not overlap");
    out.push_back(w);
  }
  if (out.empty()) throw std::runtime_error(path + ": the stall trace holds no window");
  return out;
}

StallModel::StallModel(const StallSpec& spec, std::int64_t frame_period_ps) : kind_(spec.kind) {
  if (kind_ == StallSpec::Kind::kPeriodic) {
    period_ = to_ps(spec.every_ms, kPsPerMs);
    length_ = to_ps(spec.stall_us, kPsPerUs);
    phase_ = spec.phase_us < 0 ? frame_period_ps : to_ps(spec.phase_us, kPsPerUs);
    if (period_ <= 0 || length_ <= 0 || length_ >= period_)
      throw std::invalid_argument("periodic stalls need 0 < stall length < period");
  } else if (kind_ == StallSpec::Kind::kTrace) {
    windows_ = spec.windows;
  }
}

bool StallModel::window_after(std::int64_t t, StallWindow& w) const {
  switch (kind_) {
    case StallSpec::Kind::kSteady:
      return false;
    case StallSpec::Kind::kPeriodic: {
      if (t < phase_) {
        w = {phase_, phase_ + length_};
        return true;
      }
      const std::int64_t k = (t - phase_) / period_;
      w.start_ps = phase_ + k * period_;
      w.end_ps = w.start_ps + length_;
      if (w.end_ps <= t) {
        w.start_ps += period_;
        w.end_ps += period_;
      }
      return true;
    }
    case StallSpec::Kind::kTrace: {
      auto it = std::upper_bound(windows_.begin(), windows_.end(), t,
                                 [](std::int64_t v, const StallWindow& x) { return v < x.end_ps; });
      if (it == windows_.end()) return false;
      w = *it;
      return true;
    }
  }
  return false;
}

std::int64_t StallModel::run_time(std::int64_t t) const {
  StallWindow w;
  if (window_after(t, w) && w.start_ps <= t) return w.end_ps;
  return t;
}

std::int64_t StallModel::finish_time(std::int64_t t, std::int64_t work_ps) const {
  t = run_time(t);
  while (true) {
    StallWindow w;
    if (!window_after(t, w) || t + work_ps <= w.start_ps) return t + work_ps;
    work_ps -= w.start_ps - t;
    t = w.end_ps;
  }
}

std::int64_t StallModel::stalled_before(std::int64_t t) const {
  std::int64_t total = 0;
  std::int64_t cur = 0;
  StallWindow w;
  while (cur < t && window_after(cur, w) && w.start_ps < t) {
    total += std::min(w.end_ps, t) - std::max(w.start_ps, cur);
    cur = w.end_ps;
  }
  return total;
}

}  // namespace blinkspot::board
