// The tracker's batch over a column's tracks held in blocks of their fields (track_batch.hpp:
// the candidates' predictions and gates) against its scalar definition, bit for bit, on every
// path this CPU runs (scalar, AVX2, AVX-512): random columns of 0 to 70 tracks (multiples of
// four and eight among them, and every tail length), ages at and beyond the limits (and a track of
// this frame), with and without motion prediction, in order and out of it, NaN and infinite
// positions; the last block's lanes past the column's tracks hold values that would fail the
// age test or the order test (stale entries of the list before it shrank), which the batch must
// ignore.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "blinkspot/host/track_batch.hpp"

using namespace blinkspot::host;

namespace {

// The scalar definitions, written out as the header states them (and as the tracker's scalar
// loop reads).
bool predict_reference(std::size_t n, const std::int64_t* last, const double* y, const double* vy,
                       std::int64_t k, int gap_max, bool predict, std::vector<double>& pred,
                       bool& unsorted) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t age = k - last[i];
    if (age < 1 || age > gap_max) return false;
  }
  pred.assign(n, 0.0);
  double last_y = -std::numeric_limits<double>::infinity();
  unsorted = false;
  for (std::size_t i = 0; i < n; ++i) {
    const double p = predict ? y[i] + vy[i] * static_cast<double>(k - last[i]) : y[i];
    unsorted |= last_y > p;
    last_y = p;
    pred[i] = p;
  }
  return true;
}

struct Column {
  std::vector<double> y, vy, gate;
  std::vector<std::int64_t> last;
};

// The column's tracks as the tracker holds them: track i in lane i % kLanes of block
// i / kLanes, the lanes past the last track filled with an age of 0 (a track of this frame) and
// a very low Y and gate (a read of one fails the age test in any case).
std::vector<TrackBlock> to_blocks(const Column& c, std::int64_t k) {
  constexpr std::size_t lanes = TrackBlock::kLanes;
  const std::size_t n = c.y.size();
  std::vector<TrackBlock> blocks((n + lanes - 1) / lanes);
  for (std::size_t i = n; i < blocks.size() * lanes; ++i) {
    TrackBlock& b = blocks[i / lanes];
    b.last_frame[i % lanes] = k;
    b.y[i % lanes] = -1e9;
    b.vy[i % lanes] = 0.0;
    b.gate[i % lanes] = -1.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    TrackBlock& b = blocks[i / lanes];
    b.y[i % lanes] = c.y[i];
    b.vy[i % lanes] = c.vy[i];
    b.gate[i % lanes] = c.gate[i];
    b.last_frame[i % lanes] = c.last[i];
  }
  return blocks;
}

// Bitwise equality of two double arrays (NaN payloads included).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

double odd_value(std::mt19937_64& rng, double v) {
  switch (rng() % 40) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    default:
      return v;
  }
}

// A column of n tracks in the order of their Y, seen mostly in the frame before k, some up to
// gap_max frames ago.
Column random_column(std::mt19937_64& rng, std::size_t n, std::int64_t k, int gap_max) {
  std::uniform_real_distribution<double> pos(0, 500), vel(-3, 3);
  Column c;
  double y = pos(rng) * 0.1;
  for (std::size_t i = 0; i < n; ++i) {
    y += 5 + pos(rng) * 0.05;
    c.y.push_back(odd_value(rng, y));
    c.vy.push_back(odd_value(rng, vel(rng)));
    c.gate.push_back(odd_value(rng, 1 + pos(rng) * 0.01));
    const std::int64_t age = rng() % 4 == 0 ? 1 + static_cast<std::int64_t>(rng() % gap_max) : 1;
    c.last.push_back(k - age);
  }
  return c;
}

}  // namespace

TEST_CASE(
    "track batch: the candidates' predictions and gates on every path bit for bit the scalar "
    "definition, false whenever some age is out of 1..gap_max, the order test as the scalar "
    "one's, the last block's unused lanes ignored") {
  std::mt19937_64 rng(7);
  int accepted = 0, refused = 0, unordered = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = rng() % 71;
    const int gap_max = 1 + static_cast<int>(rng() % 6);
    const std::int64_t k = 1000 + static_cast<std::int64_t>(rng() % 100000);
    Column c = random_column(rng, n, k, gap_max);
    // Some columns with a track too old, or one seen in this frame.
    if (n > 0 && rng() % 5 == 0) c.last[rng() % n] = k - gap_max - 1 - (rng() % 20);
    if (n > 0 && rng() % 20 == 0) c.last[rng() % n] = k;
    // Some columns in order by construction (finite, ascending).
    if (rng() % 3 == 0)
      for (std::size_t i = 0; i < n; ++i) {
        c.y[i] = 10.0 * static_cast<double>(i);
        c.vy[i] = 0.5;
      }
    const bool predict = rng() % 4 != 0;
    std::vector<double> want;
    bool want_unsorted = false;
    const bool want_ok = predict_reference(n, c.last.data(), c.y.data(), c.vy.data(), k, gap_max,
                                           predict, want, want_unsorted);
    (want_ok ? accepted : refused)++;
    unordered += want_ok && want_unsorted ? 1 : 0;
    const std::vector<TrackBlock> blocks = to_blocks(c, k);
    for (TrackPath path : {TrackPath::kScalar, TrackPath::kAvx2, TrackPath::kAvx512}) {
      if (path > track_batch_path()) continue;
      INFO("trial " << trial << ", path " << static_cast<int>(path) << ", " << n << " tracks");
      std::vector<double> pred(n + 1, -7.0), gate(n + 1, -7.0);
      bool unsorted = !want_unsorted;
      const bool ok = predict_tracks_on(path, n, blocks.data(), k, gap_max, predict, pred.data(),
                                        gate.data(), unsorted);
      REQUIRE(ok == want_ok);
      // Nothing written past the n tracks.
      REQUIRE(pred[n] == -7.0);
      REQUIRE(gate[n] == -7.0);
      if (!ok) continue;
      pred.resize(n);
      gate.resize(n);
      REQUIRE(same_bits(pred, want));
      // The gates copied as they are.
      REQUIRE(same_bits(gate, c.gate));
      REQUIRE(unsorted == want_unsorted);
    }
  }
  // Each outcome ran often.
  REQUIRE(accepted > 1000);
  REQUIRE(refused > 500);
  REQUIRE(unordered > 500);
}
