// The tracker's batches over a column's tracks held as arrays of their fields (track_batch.hpp:
// the candidates' predictions and the in-place case's motion update) against their scalar
// definitions, bit for bit, on every path this CPU runs (scalar, AVX2, AVX-512): random columns
// of 0 to 70 tracks (no multiple of four or eight, so that every tail runs), ages at and beyond
// the limits, frames since the last observation other than one (a division), tracks seen once,
// shifts at and beyond the limit, the limit off (infinite), and NaN and infinite positions.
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

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min() / 4;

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
  std::vector<double> y, vy, gate, ys, pred;
  std::vector<std::int64_t> last, prev;
  TrackMotion motion() { return {y.data(), vy.data(), gate.data(), last.data(), prev.data()}; }
};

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

Column random_column(std::mt19937_64& rng, std::size_t n, std::int64_t k, int gap_max,
                     double shift_limit) {
  std::uniform_real_distribution<double> pos(0, 500), vel(-3, 3), jitter(-1, 1);
  Column c;
  double y = pos(rng) * 0.1;
  for (std::size_t i = 0; i < n; ++i) {
    y += 5 + pos(rng) * 0.05;
    c.y.push_back(odd_value(rng, y));
    c.vy.push_back(odd_value(rng, vel(rng)));
    c.gate.push_back(pos(rng));
    // Mostly seen in the frame before; sometimes gap_max frames ago or more.
    const std::int64_t age = rng() % 4 == 0 ? 1 + static_cast<std::int64_t>(rng() % gap_max) : 1;
    c.last.push_back(k - age);
    c.prev.push_back(rng() % 8 == 0 ? kNever : k - age - 1 - static_cast<std::int64_t>(rng() % 3));
    // Predictions and spots near the track, some just at or beyond the shift limit.
    const double p = y + jitter(rng);
    c.pred.push_back(odd_value(rng, p));
    const double off = rng() % 6 == 0 ? shift_limit : jitter(rng) * 2;
    c.ys.push_back(odd_value(rng, p + (std::isfinite(off) ? off : 0.0)));
  }
  return c;
}

}  // namespace

TEST_CASE(
    "track batch: the candidates' predictions on every path bit for bit the scalar definition, "
    "false whenever some age is out of 1..gap_max, the order test as the scalar one's") {
  std::mt19937_64 rng(7);
  int accepted = 0, refused = 0, unordered = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = rng() % 71;
    const int gap_max = 1 + static_cast<int>(rng() % 6);
    const std::int64_t k = 1000 + static_cast<std::int64_t>(rng() % 100000);
    Column c = random_column(rng, n, k, gap_max, 1.5);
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
    for (TrackPath path : {TrackPath::kScalar, TrackPath::kAvx2, TrackPath::kAvx512}) {
      if (path > track_batch_path()) continue;
      INFO("trial " << trial << ", path " << static_cast<int>(path) << ", " << n << " tracks");
      std::vector<double> pred(n + 1, -7.0);
      bool unsorted = !want_unsorted;
      const bool ok = predict_tracks_on(path, n, c.last.data(), c.y.data(), c.vy.data(), k, gap_max,
                                        predict, pred.data(), unsorted);
      REQUIRE(ok == want_ok);
      // Nothing written past the n tracks.
      REQUIRE(pred[n] == -7.0);
      if (!ok) continue;
      pred.resize(n);
      REQUIRE(same_bits(pred, want));
      REQUIRE(unsorted == want_unsorted);
    }
  }
  // Each outcome ran often.
  REQUIRE(accepted > 1000);
  REQUIRE(refused > 500);
  REQUIRE(unordered > 500);
}

TEST_CASE(
    "track batch: the in-place motion update on every path bit for bit the scalar one, "
    "divisions where a track was last seen frames ago, the T19 shift at and beyond its limit, "
    "tracks seen once never shifted, the limit off") {
  std::mt19937_64 rng(11);
  int shifted = 0, resumed = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const std::size_t n = rng() % 71;
    const int gap_max = 1 + static_cast<int>(rng() % 6);
    const std::int64_t k = 1000 + static_cast<std::int64_t>(rng() % 100000);
    const double shift_limit =
        rng() % 5 == 0 ? std::numeric_limits<double>::infinity() : 0.5 + 0.25 * (rng() % 8);
    const double gain = 0.25 * static_cast<double>(1 + rng() % 4);
    const double gate = 8.0;
    const Column start = random_column(rng, n, k, gap_max, shift_limit);
    // The reference: the tracker's scalar expressions, track by track.
    Column want = start;
    std::vector<std::uint8_t> want_flags(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double uy = want.ys[i];
      const bool sh = std::fabs(uy - want.pred[i]) > shift_limit && want.prev[i] != kNever;
      const std::int64_t dt = k - want.last[i];
      const double step = dt == 1 ? uy - want.y[i] : (uy - want.y[i]) / static_cast<double>(dt);
      want.vy[i] += gain * (step - want.vy[i]);
      want.gate[i] = gate;
      want.prev[i] = want.last[i];
      want.last[i] = k;
      want.y[i] = uy;
      want_flags[i] =
          static_cast<std::uint8_t>((sh ? kTrackShifted : 0) | (dt != 1 ? kTrackResumed : 0));
      shifted += sh ? 1 : 0;
      resumed += dt != 1 ? 1 : 0;
    }
    for (TrackPath path : {TrackPath::kScalar, TrackPath::kAvx2, TrackPath::kAvx512}) {
      if (path > track_batch_path()) continue;
      INFO("trial " << trial << ", path " << static_cast<int>(path) << ", " << n << " tracks");
      Column got = start;
      // One entry more in every array, which must stay as it was.
      for (auto* v : {&got.y, &got.vy, &got.gate}) v->push_back(-7.0);
      got.last.push_back(-7);
      got.prev.push_back(-7);
      std::vector<std::uint8_t> flags(n + 1, 0xEE);
      move_tracks_on(path, n, got.ys.data(), got.pred.data(), got.motion(), k, gain, shift_limit,
                     gate, kNever, flags.data());
      REQUIRE(flags[n] == 0xEE);
      REQUIRE(got.y[n] == -7.0);
      REQUIRE(got.vy[n] == -7.0);
      REQUIRE(got.gate[n] == -7.0);
      REQUIRE(got.last[n] == -7);
      REQUIRE(got.prev[n] == -7);
      for (auto* v : {&got.y, &got.vy, &got.gate}) v->pop_back();
      got.last.pop_back();
      got.prev.pop_back();
      flags.pop_back();
      REQUIRE(flags == want_flags);
      REQUIRE(same_bits(got.y, want.y));
      REQUIRE(same_bits(got.vy, want.vy));
      REQUIRE(same_bits(got.gate, want.gate));
      REQUIRE(got.last == want.last);
      REQUIRE(got.prev == want.prev);
    }
    // The dispatched batch is one of the paths above.
    Column got = start;
    std::vector<std::uint8_t> flags(n);
    move_tracks(n, got.ys.data(), got.pred.data(), got.motion(), k, gain, shift_limit, gate, kNever,
                flags.data());
    REQUIRE(flags == want_flags);
    REQUIRE(same_bits(got.vy, want.vy));
  }
  REQUIRE(shifted > 1000);
  REQUIRE(resumed > 1000);
}
