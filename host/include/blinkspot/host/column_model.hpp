// column_model.hpp: Eq. 4.13 as the tracker runs it, for a whole frame at once. The columns'
// camera lines X_c^xi(y) = x[xi] + slope[xi] (y - y_ref), monotone in xi, about one pitch
// apart; a point belongs to the nearest column within θ_D, searched among the three columns
// around the one its X suggests. The batch takes eight points per step with AVX-512, four with
// AVX2, where the CPU has them, the same operations per lane as assign(), so the columns are the
// scalar ones exactly.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "blinkspot/host/decode.hpp"

namespace blinkspot::host {

struct ColumnModel {
  const double* x = nullptr;      // X_c^xi at y_ref, per column
  const double* slope = nullptr;  // dX_c^xi / dy, per column
  double y_ref = 0.0;
  double inv_pitch = 1.0;  // 1 / the mean pitch of the columns at y_ref
  double theta_d = 0.0;    // θ_D
  int lx = 0;              // number of columns, at least 1
  double guess_hi = 0.5;   // lx + 0.5

  double column_x(int xi, double y) const { return x[xi] + slope[xi] * (y - y_ref); }

  // The nearest column within θ_D of point (px, py), or bsp::kUnknown.
  int assign(double px, double py) const {
    constexpr int kNone = bsp::kUnknown;
    if (lx == 1) return std::fabs(px - column_x(0, py)) <= theta_d ? 0 : kNone;
    const double guess = (px - column_x(0, py)) * inv_pitch;
    if (!(guess > -1.5 && guess < guess_hi)) return kNone;
    int best = kNone;
    double best_d = theta_d;
    // floor(guess + 0.5) without the libm call: truncation, one less below zero (rounded > -1
    // here, so truncation is off by one only below zero).
    const double rounded = guess + 0.5;
    const int g = static_cast<int>(rounded) - (rounded < 0 ? 1 : 0);
    if (g > 0 && g < lx - 1) {
      // All three neighbours exist (the usual case): the loop below unrolled, its distances
      // and comparisons in the same order.
      const double dy = py - y_ref;
      const double d0 = std::fabs(px - (x[g - 1] + slope[g - 1] * dy));
      const double d1 = std::fabs(px - (x[g] + slope[g] * dy));
      const double d2 = std::fabs(px - (x[g + 1] + slope[g + 1] * dy));
      if (d0 <= best_d) {
        best_d = d0;
        best = g - 1;
      }
      if (d1 <= best_d) {
        best_d = d1;
        best = g;
      }
      if (d2 <= best_d) best = g + 1;
      return best;
    }
    for (int xi = std::max(0, g - 1); xi <= std::min(lx - 1, g + 1); ++xi) {
      const double d = std::fabs(px - column_x(xi, py));
      if (d <= best_d) {
        best_d = d;
        best = xi;
      }
    }
    return best;
  }
};

// column[i] = model.assign(ux[i], uy[i]) for i < n.
void assign_columns(const ColumnModel& model, std::size_t n, const double* ux, const double* uy,
                    int* column);
// The same, one point at a time on any CPU: the reference the vector path is tested against.
void assign_columns_scalar(const ColumnModel& model, std::size_t n, const double* ux,
                           const double* uy, int* column);
// The batch's paths, widest last: one point at a time, four per step (AVX2), eight (AVX-512F
// and DQ, the column table in registers).
enum class ColumnPath { kScalar, kAvx2, kAvx512 };
// The widest path this CPU runs; assign_columns() takes it for 3 to 64 columns.
ColumnPath assign_columns_path();
// assign_columns() on `path`, or on the widest this CPU runs if that is narrower: each path's
// results are the scalar ones, which the tests check path by path.
void assign_columns_on(ColumnPath path, const ColumnModel& model, std::size_t n, const double* ux,
                       const double* uy, int* column);

}  // namespace blinkspot::host
