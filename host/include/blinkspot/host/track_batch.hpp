// track_batch.hpp: the tracker's candidates along one column (Eq. 4.15-4.16 run along Y,
// docs/host.md step 4) as a batch over the column's tracks held as arrays of their fields
// (reconstruct.cpp, ColumnTracks): every track's predicted Y where all of them are candidates
// (the usual case). Four tracks per step with AVX2, eight with AVX-512 F/DQ, where the CPU has
// them; every path bit for bit the scalar one (no fused multiply-add, the scalar expressions'
// operations in their order).
#pragma once

#include <cstddef>
#include <cstdint>

namespace blinkspot::host {

// The batch's paths, widest last: one track at a time, four per step (AVX2), eight (AVX-512F
// and DQ).
enum class TrackPath { kScalar, kAvx2, kAvx512 };
// The widest path this CPU runs (the one predict_tracks() takes).
TrackPath track_batch_path();

// The candidates' predicted Y of a column's n tracks, when every one of them is a candidate:
// false (pred and `unsorted` left unspecified) when some track's age k - last_frame[i] exceeds
// gap_max (or is below 1: a track seen in frame k or later). Else true, and pred[i] = y[i] + vy[i]
// * double(age) with `predict`, y[i] without, and `unsorted` set when some pred[i - 1] > pred[i]
// (ordered: false with a NaN), else cleared. gap_max >= 1.
bool predict_tracks(std::size_t n, const std::int64_t* last_frame, const double* y,
                    const double* vy, std::int64_t k, int gap_max, bool predict, double* pred,
                    bool& unsorted);

// predict_tracks() on `path`, or on the widest this CPU runs if that is narrower (for the tests
// of each path).
bool predict_tracks_on(TrackPath path, std::size_t n, const std::int64_t* last_frame,
                       const double* y, const double* vy, std::int64_t k, int gap_max, bool predict,
                       double* pred, bool& unsorted);

}  // namespace blinkspot::host
