// decode.hpp: the per-equation building blocks of tracking and ID decoding (seed section
// 4.2.1 (3)), as pure functions; Reconstructor runs them frame by frame. kUnknown is the
// thesis's φ.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace blinkspot::host::bsp {

inline constexpr int kUnknown = -1;

// Eq. 4.13: the column whose X_c^xi is nearest to x, if within θ_D; columns sorted by X.
int assign_column(double x, const std::vector<double>& column_x, double theta_d);

// Eq. 4.16: index of the entry of `ys` nearest to y; Eq. 4.15: kUnknown unless |Δ| < θ_G.
int nearest_within(double y, const std::vector<double>& ys, double theta_g);

// Eq. 4.17 as written: 0 when total / previous_total < θ_S, else previous_tau + 1
// (kUnknown stays kUnknown until the first start-bit frame).
int frame_order(int previous_tau, double total, double previous_total, double theta_s);

// Eq. 4.18: 0 (small) when |size - small_ref| < θ_I, 1 (large) when |size - large_ref| < θ_I;
// the nearer one when both hold; kUnknown otherwise or when the references do not differ.
// (Inline: the tracker calls it for every region of every frame.)
inline int blink_state(double size, double small_ref, double large_ref, double theta_i) {
  if (!(large_ref > small_ref)) return kUnknown;
  const double ds = std::fabs(size - small_ref), dl = std::fabs(size - large_ref);
  if (ds < theta_i && ds <= dl) return 0;
  if (dl < theta_i) return 1;
  return kUnknown;
}

// Eq. 4.19-4.20: the blink states of the ID patterns τ = 1..Q-2 (states[τ - 1], MSB first;
// the start- and end-bit frames carry no bit) to the row ID, undoing the odd inversion and
// the Gray code (L()). kUnknown if any state is unknown or the word is no row's.
int decode_states(const std::vector<int>& states, int spots_y);

// Eq. 4.21: IDs along a column (in Y order) must rise (order = +1) or fall (-1); entries off
// the longest strictly monotone subsequence become kUnknown.
std::vector<int> space_check(const std::vector<int>& q, int order);
void space_check(const std::vector<int>& q, int order, std::vector<int>& out);

// Eq. 4.22: an unknown entry takes its previous neighbour's ID + order, else its next
// neighbour's - order, when the result is a valid row and keeps the column monotone.
std::vector<int> interpolate(const std::vector<int>& q1, int order, int spots_y);
void interpolate(const std::vector<int>& q1, int order, int spots_y, std::vector<int>& out);

// Eq. 4.23: the most frequent known value; ties go to `prefer` if it is among them, else to
// the smallest; kUnknown if no value is known.
int mode(const std::vector<int>& values, int prefer = kUnknown);

}  // namespace blinkspot::host::bsp
