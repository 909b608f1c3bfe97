// track_batch.hpp: the tracker's candidates along one column (Eq. 4.15-4.16 run along Y,
// docs/host.md step 4) as a batch over the column's tracks held in blocks of their fields
// (reconstruct.cpp, ColumnTracks): every track's predicted Y and gate where all of them are
// candidates (the usual case). Four tracks per step with AVX2, eight (one block) with AVX-512
// F/DQ, where the CPU has them; every path bit for bit the scalar one (no fused multiply-add,
// the scalar expressions' operations in their order).
#pragma once

#include <cstddef>  // offsetof
#include <cstdint>

namespace blinkspot::host {

// The motion fields of up to kLanes consecutive tracks of a column (in the list's order of last
// Y: track i of the column is lane i % kLanes of block i / kLanes), each field an array of
// kLanes, all of them at fixed offsets from the block's start. The tracker's update loop then
// holds one pointer for all of a track's fields instead of one per field (GCC kept the loop's
// field pointers on the stack), and a block's field is one AVX-512 vector, on one cache line.
struct alignas(64) TrackBlock {
  static constexpr std::size_t kLanes = 8;
  double y[kLanes];   // last undistorted Y
  double vy[kLanes];  // velocity along the column, pixels per frame
  // The matching gate: θ_G while the track has been seen once, else the gate of an
  // established track (the same for every established track of the stream).
  double gate[kLanes];
  // The latest observation's size (which the next frame's blink-state step receives as the one
  // before) and frame.
  double last_size[kLanes];
  std::int64_t last_frame[kLanes];
  int id[kLanes];  // the track slot
  // Whether the track has been seen more than once (T19: only an established track's region
  // can be off its prediction). Set with the established gate at a track's first continuation;
  // the aligned update loop skips both stores for a track already established (the gate is
  // fixed for the stream), the other path repeats them.
  bool established[kLanes];
};
// predict_tracks() loads y, vy, gate and last_frame as whole aligned vectors (AVX2 halves,
// AVX-512 blocks): each must start a cache line of the block.
static_assert(offsetof(TrackBlock, y) % 64 == 0 && offsetof(TrackBlock, vy) % 64 == 0 &&
                  offsetof(TrackBlock, gate) % 64 == 0 &&
                  offsetof(TrackBlock, last_frame) % 64 == 0,
              "the fields predict_tracks() loads must be cache-line aligned in TrackBlock");

// The batch's paths, widest last: one track at a time, four per step (AVX2), eight (AVX-512F
// and DQ).
enum class TrackPath { kScalar, kAvx2, kAvx512 };
// The widest path this CPU runs (the one predict_tracks() takes).
TrackPath track_batch_path();

// The candidates' predicted Y and gates of a column's n tracks (blocks[0 .. ceil(n / kLanes))),
// when every one of them is a candidate: false (pred, gate and `unsorted` left unspecified)
// when some track's age k - last_frame exceeds gap_max (or is below 1: a track seen in frame k
// or later). Else true, and for track i pred[i] = y + vy * double(age) with `predict`, y
// without, gate[i] its gate, and `unsorted` set when some pred[i - 1] > pred[i] (ordered: false
// with a NaN), else cleared. Writes nothing past pred[n - 1] and gate[n - 1]. gap_max >= 1.
bool predict_tracks(std::size_t n, const TrackBlock* blocks, std::int64_t k, int gap_max,
                    bool predict, double* pred, double* gate, bool& unsorted);

// predict_tracks() on `path`, or on the widest this CPU runs if that is narrower (for the tests
// of each path).
bool predict_tracks_on(TrackPath path, std::size_t n, const TrackBlock* blocks, std::int64_t k,
                       int gap_max, bool predict, double* pred, double* gate, bool& unsorted);

}  // namespace blinkspot::host
