#include "blinkspot/host/decode.hpp"

#include <cmath>
#include <limits>
#include <map>

#include "blinkspot/host/patterns.hpp"

namespace blinkspot::host::bsp {

int assign_column(double x, const std::vector<double>& column_x, double theta_d) {
  int best = kUnknown;
  double best_d = theta_d;
  for (std::size_t i = 0; i < column_x.size(); ++i) {
    const double d = std::fabs(x - column_x[i]);
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int nearest_within(double y, const std::vector<double>& ys, double theta_g) {
  int best = kUnknown;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ys.size(); ++i) {
    const double d = std::fabs(y - ys[i]);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best_d < theta_g ? best : kUnknown;
}

int frame_order(int previous_tau, double total, double previous_total, double theta_s) {
  if (previous_total > 0 && total / previous_total < theta_s) return 0;
  return previous_tau == kUnknown ? kUnknown : previous_tau + 1;
}

int decode_states(const std::vector<int>& states, int spots_y) {
  const int bits = static_cast<int>(states.size());
  std::uint32_t word = 0;
  for (int i = 0; i < bits; ++i) {
    if (states[static_cast<std::size_t>(i)] == kUnknown) return kUnknown;
    word = (word << 1) | static_cast<std::uint32_t>(states[static_cast<std::size_t>(i)] & 1);
  }
  return decode_blink_word(word, bits, spots_y);
}

std::vector<int> space_check(const std::vector<int>& q, int order) {
  std::vector<int> out;
  space_check(q, order, out);
  return out;
}

void space_check(const std::vector<int>& q, int order, std::vector<int>& out) {
  // Per-thread scratch: the pipeline calls this once per column per frame.
  thread_local std::vector<int> idx, tail, prev, tail_idx;
  out.assign(q.size(), kUnknown);
  idx.clear();
  tail.clear();
  tail_idx.clear();
  prev.assign(q.size(), kUnknown);
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q[i] != kUnknown) idx.push_back(static_cast<int>(i));
  for (std::size_t n = 0; n < idx.size(); ++n) {
    const int v =
        order > 0 ? q[static_cast<std::size_t>(idx[n])] : -q[static_cast<std::size_t>(idx[n])];
    std::size_t lo = 0, hi = tail.size();
    while (lo < hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (tail[mid] < v)
        lo = mid + 1;
      else
        hi = mid;
    }
    if (lo > 0) prev[n] = tail_idx[lo - 1];
    if (lo == tail.size()) {
      tail.push_back(v);
      tail_idx.push_back(static_cast<int>(n));
    } else {
      tail[lo] = v;
      tail_idx[lo] = static_cast<int>(n);
    }
  }
  if (tail_idx.empty()) return;
  for (int n = tail_idx.back(); n != kUnknown; n = prev[static_cast<std::size_t>(n)]) {
    const std::size_t i = static_cast<std::size_t>(idx[static_cast<std::size_t>(n)]);
    out[i] = q[i];
  }
}

std::vector<int> interpolate(const std::vector<int>& q1, int order, int spots_y) {
  std::vector<int> out;
  interpolate(q1, order, spots_y, out);
  return out;
}

void interpolate(const std::vector<int>& q1, int order, int spots_y, std::vector<int>& out) {
  out = q1;
  const std::size_t n = q1.size();
  for (std::size_t j = 0; j < n; ++j) {
    if (q1[j] != kUnknown) continue;
    const int prev = j > 0 ? q1[j - 1] : kUnknown;
    const int next = j + 1 < n ? q1[j + 1] : kUnknown;
    int cand = kUnknown;
    if (prev != kUnknown)
      cand = prev + order;
    else if (next != kUnknown)
      cand = next - order;
    if (cand < 0 || cand >= spots_y) continue;
    if (next != kUnknown && (next - cand) * order <= 0) continue;
    out[j] = cand;
  }
}

int mode(const std::vector<int>& values, int prefer) {
  std::map<int, int> counts;
  for (int v : values)
    if (v != kUnknown) ++counts[v];
  int best = kUnknown, best_count = 0;
  for (const auto& [v, c] : counts) {
    if (c > best_count || (c == best_count && v == prefer)) {
      best = v;
      best_count = c;
    }
  }
  return best;
}

}  // namespace blinkspot::host::bsp
