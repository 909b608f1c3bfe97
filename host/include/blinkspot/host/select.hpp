// select.hpp: the key of a given rank among n keys, the value std::nth_element places there, by
// counting keys into buckets of their high bits instead of partitioning around pivots. The
// tracker takes the median region size and cell-row count of every start-bit and end-bit frame
// (T14, T20); nth_element's data-dependent branches mispredicted on about half of its
// comparisons there, which cost those frames some 2 us at 16 x 16 spots. The value of a rank is
// unique, so any exact selection returns nth_element's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace blinkspot::host {

// The key of rank `rank` (0-based, below n) among keys[0 .. n) in ascending order. Overwrites
// keys[0 .. n) (scratch). Each round counts the keys into at most 256 buckets spanning the keys
// still in play and keeps the bucket that holds the rank, so a round shrinks their range by a
// factor of at least 128; the keys of one value end it.
std::uint64_t select_rank(std::uint64_t* keys, std::size_t n, std::size_t rank);
std::uint32_t select_rank(std::uint32_t* keys, std::size_t n, std::size_t rank);

// Keys in the order of the values: a positive double's bits (IEEE 754 orders the positive
// doubles as their bit patterns; zero, negatives and NaN are not positive), an int's with the
// sign bit flipped.
inline std::uint64_t order_key(double positive) {
  std::uint64_t k;
  std::memcpy(&k, &positive, sizeof k);
  return k;
}
inline double from_order_key(std::uint64_t k) {
  double v;
  std::memcpy(&v, &k, sizeof v);
  return v;
}
constexpr std::uint32_t kIntKeyFlip = 0x80000000u;
inline std::uint32_t order_key(int v) { return static_cast<std::uint32_t>(v) ^ kIntKeyFlip; }
inline int from_order_key(std::uint32_t k) {
  const std::uint32_t u = k ^ kIntKeyFlip;
  int v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

}  // namespace blinkspot::host
