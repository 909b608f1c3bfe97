#include "blinkspot/host/select.hpp"

#include <algorithm>
#include <limits>

namespace blinkspot::host {
namespace {

constexpr int kBucketBits = 8;
constexpr std::size_t kBuckets = std::size_t{1} << kBucketBits;
// Copies of the histogram, key i counted into copy i % kWays: the sizes of a frame's regions
// cluster, and a run of keys in one bucket would otherwise be a chain of increments each
// waiting for the one before (a store, then a load of the same counter).
constexpr std::size_t kWays = 4;

int bit_width(std::uint64_t v) {
  return v == 0 ? 0 : std::numeric_limits<std::uint64_t>::digits - __builtin_clzll(v);
}

template <class K>
K select(K* keys, std::size_t n, std::size_t rank) {
  K lo = keys[0], hi = keys[0];
  for (std::size_t i = 1; i < n; ++i) {
    lo = keys[i] < lo ? keys[i] : lo;
    hi = keys[i] > hi ? keys[i] : hi;
  }
  std::uint32_t counts[kWays][kBuckets];
  while (lo != hi) {
    // The smallest shift that maps lo .. hi onto at most kBuckets buckets.
    const int shift = std::max(0, bit_width(static_cast<K>(hi - lo)) - kBucketBits);
    const std::size_t buckets = static_cast<std::size_t>(static_cast<K>(hi - lo) >> shift) + 1;
    for (auto& c : counts) std::fill_n(c, buckets, 0u);
    auto bucket = [&](K k) { return static_cast<std::size_t>(static_cast<K>(k - lo) >> shift); };
    std::size_t i = 0;
    for (; i + kWays <= n; i += kWays)
      for (std::size_t w = 0; w < kWays; ++w) ++counts[w][bucket(keys[i + w])];
    for (; i < n; ++i) ++counts[0][bucket(keys[i])];
    std::size_t b = 0, below = 0;
    for (;; ++b) {
      std::size_t in = 0;
      for (const auto& c : counts) in += c[b];
      if (below + in > rank) break;
      below += in;
    }
    rank -= below;
    // Buckets one key wide: bucket b holds one value.
    if (shift == 0) return static_cast<K>(lo + b);
    // Bucket b's keys, moved to the front (each is written at or before the index it is read
    // from), and their range; without a branch on whether a key is kept, which would mispredict
    // (a key outside the bucket takes part in the range as the largest key, or as 0).
    K new_lo = std::numeric_limits<K>::max(), new_hi = 0;
    std::size_t m = 0;
    for (i = 0; i < n; ++i) {
      const K k = keys[i];
      const K kept = static_cast<K>(0) - static_cast<K>(bucket(k) == b);  // all ones or 0
      keys[m] = k;
      m += static_cast<std::size_t>(kept & 1);
      const K as_lo = k | static_cast<K>(~kept), as_hi = k & kept;
      new_lo = as_lo < new_lo ? as_lo : new_lo;
      new_hi = as_hi > new_hi ? as_hi : new_hi;
    }
    n = m;
    lo = new_lo;
    hi = new_hi;
  }
  return lo;
}

}  // namespace

std::uint64_t select_rank(std::uint64_t* keys, std::size_t n, std::size_t rank) {
  return select(keys, n, rank);
}
std::uint32_t select_rank(std::uint32_t* keys, std::size_t n, std::size_t rank) {
  return select(keys, n, rank);
}

}  // namespace blinkspot::host
