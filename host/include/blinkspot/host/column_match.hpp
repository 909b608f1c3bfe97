// column_match.hpp: the shortcut of the tracker's matching along one column (Eq. 4.15-4.16 run
// along Y, docs/host.md T12, T15). The matching walks the column's spots and candidates (live
// tracks, by predicted Y) together, each spot claiming its nearest candidate within the
// candidate's gate, a nearer spot taking a claim over, the spots left without one trying the
// free candidates next to their nearest. In most frames every spot has simply moved a little:
// spot i ends with candidate i. spots_continue_in_place() recognises that case in one pass of
// comparisons (two spots per step with SSE2), without the walk's branches.
#pragma once

#include <cstddef>

namespace blinkspot::host {

// Whether the walk gives spot i candidate i for every spot i < ns: true exactly when ns <= nt
// and each spot lies within its candidate's gate, no farther from it than from the candidate
// before (the walk steps onto it) and nearer to it than to the next (the walk stops there).
// Then the walk claims each of the first ns candidates once and leaves no spot without one.
// A NaN distance fails every test (the walk is left to decide). The caller has excluded the
// columns with a spot that may continue no track (T16, T20).
// `ys`: the spots' Y, ascending; `cand_y`: the candidates' predicted Y, ascending, with
// cand_y[-1] = -inf and cand_y[nt] = +inf readable (sentinels for the column's two ends);
// `gate`: each candidate's gate.
bool spots_continue_in_place(const double* ys, std::size_t ns, const double* cand_y,
                             const double* gate, std::size_t nt);

}  // namespace blinkspot::host
