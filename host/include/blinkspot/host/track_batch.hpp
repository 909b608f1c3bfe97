// track_batch.hpp: the tracker's per-column passes over its tracks' motion fields (Eq. 4.15-4.16
// run along one column, docs/host.md step 4), as batches over a column's tracks held as arrays
// of their fields (reconstruct.cpp, ColumnTracks): the candidates' predicted Y, and the motion
// update of the usual case where every spot continues the track at its own place
// (spots_continue_in_place(), column_match.hpp). Four tracks per step with AVX2, eight with
// AVX-512 F/DQ, where the CPU has them; every path bit for bit the scalar one (no fused
// multiply-add, the scalar expressions' operations in their order).
#pragma once

#include <cstddef>
#include <cstdint>

namespace blinkspot::host {

// The batches' paths, widest last: one track at a time, four per step (AVX2), eight (AVX-512F
// and DQ).
enum class TrackPath { kScalar, kAvx2, kAvx512 };
// The widest path this CPU runs (the one predict_tracks() and move_tracks() take).
TrackPath track_batch_path();

// The candidates' predicted Y of a column's n tracks, when every one of them is a candidate:
// false (pred and `unsorted` left unspecified) when some track's age k - last_frame[i] exceeds
// gap_max (or is below 1: a track seen in frame k or later). Else true, and pred[i] = y[i] + vy[i]
// * double(age) with `predict`, y[i] without, and `unsorted` set when some pred[i - 1] > pred[i]
// (ordered: false with a NaN), else cleared. gap_max >= 1.
bool predict_tracks(std::size_t n, const std::int64_t* last_frame, const double* y,
                    const double* vy, std::int64_t k, int gap_max, bool predict, double* pred,
                    bool& unsorted);

// A column's tracks' motion fields, n entries (ColumnTracks' arrays).
struct TrackMotion {
  double* y;
  double* vy;
  double* gate;
  std::int64_t* last_frame;
  std::int64_t* prev_frame;
};
// Bits of move_tracks()'s flags.
constexpr std::uint8_t kTrackShifted = 1;  // T19: |ys - pred| > shift_limit, an established track
constexpr std::uint8_t kTrackResumed = 2;  // dt != 1: the track's run of frames starts again

// Tracks 0 .. n-1 continue at the spots of Y ys[0 .. n) in frame k (the in-place case, spot i
// on track i, each seen within the last gap_max frames: 1 <= k - last_frame[i] <= 2^31 - 1):
// dt = k - last_frame[i], step = (ys[i] - y[i]) / dt (no division when dt = 1), vy[i] += gain
// (step - vy[i]), gate[i] = gate, prev_frame[i] = last_frame[i], last_frame[i] = k, y[i] = ys[i];
// flags[i]: kTrackShifted when |ys[i] - pred[i]| > shift_limit and prev_frame[i] was not
// `never` (before the update), kTrackResumed when dt != 1.
void move_tracks(std::size_t n, const double* ys, const double* pred, const TrackMotion& m,
                 std::int64_t k, double gain, double shift_limit, double gate, std::int64_t never,
                 std::uint8_t* flags);

// The two batches on `path`, or on the widest this CPU runs if that is narrower (for the tests
// of each path).
bool predict_tracks_on(TrackPath path, std::size_t n, const std::int64_t* last_frame,
                       const double* y, const double* vy, std::int64_t k, int gap_max, bool predict,
                       double* pred, bool& unsorted);
void move_tracks_on(TrackPath path, std::size_t n, const double* ys, const double* pred,
                    const TrackMotion& m, std::int64_t k, double gain, double shift_limit,
                    double gate, std::int64_t never, std::uint8_t* flags);

}  // namespace blinkspot::host
