// patterns.hpp: flag maps (CV_8U, rows = cell rows, cols = cells per row, 1 = active) for the
// labeler's directed tests and cycle measurements.
#pragma once

#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

namespace labeler_tb {

inline cv::Mat blank(int wc, int hc) { return cv::Mat::zeros(hc, wc, CV_8U); }

inline void set(cv::Mat& f, int x, int y) {
  if (x >= 0 && y >= 0 && x < f.cols && y < f.rows) f.at<std::uint8_t>(y, x) = 1;
}

inline cv::Mat checkerboard(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  for (int y = 0; y < hc; ++y)
    for (int x = (y & 1); x < wc; x += 2) set(f, x, y);
  return f;
}

inline cv::Mat vertical_stripes(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  for (int y = 0; y < hc; ++y)
    for (int x = 0; x < wc; x += 2) set(f, x, y);
  return f;
}

// Teeth on even columns for `teeth` rows, then a full spine row, then a blank row; repeated.
// Each spine row merges wc/2 classes; the next row frees them.
inline cv::Mat combs(int wc, int hc, int teeth = 1) {
  cv::Mat f = blank(wc, hc);
  const int period = teeth + 2;
  for (int y = 0; y < hc; ++y) {
    const int p = y % period;
    if (p < teeth)
      for (int x = 0; x < wc; x += 2) set(f, x, y);
    else if (p == teeth)
      for (int x = 0; x < wc; ++x) set(f, x, y);
  }
  return f;
}

// A comb hanging from a spine: spine row first, teeth below (many live labels, no merges).
inline cv::Mat inverted_comb(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  for (int x = 0; x < wc; ++x) set(f, x, 0);
  for (int y = 1; y < hc; ++y)
    for (int x = 0; x < wc; x += 2) set(f, x, y);
  return f;
}

// Diagonal staircases: 4-connected steps going down-right, one every `pitch` columns.
inline cv::Mat staircases(int wc, int hc, int pitch = 6) {
  cv::Mat f = blank(wc, hc);
  for (int s = -hc; s < wc; s += pitch)
    for (int y = 0; y < hc; ++y) {
      set(f, s + y, y);
      set(f, s + y + 1, y);
    }
  return f;
}

// Staircases going down-left (merges from the right).
inline cv::Mat staircases_left(int wc, int hc, int pitch = 6) {
  cv::Mat f = staircases(wc, hc, pitch);
  cv::Mat g;
  cv::flip(f, g, 1);
  return g;
}

// A square spiral: one path of width 1, arms 1 cell apart, walked inwards from the top-left
// corner. One region whose arms the scan sees as many separate classes that merge.
inline cv::Mat spiral(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  int x = 0, y = 0, l = 0, t = 0, r = wc - 1, b = hc - 1;
  set(f, x, y);
  while (l <= r && t <= b) {
    while (x < r) set(f, ++x, y);
    t += 2;
    if (t > b) break;
    while (y < b) set(f, x, ++y);
    r -= 2;
    if (l > r) break;
    while (x > l) set(f, --x, y);
    b -= 2;
    if (t > b) break;
    while (y > t) set(f, x, --y);
    l += 2;
  }
  return f;
}

// U shapes side by side (two bars joined at the bottom: the join merges two classes).
inline cv::Mat u_shapes(int wc, int hc, int w = 5, int h = 6) {
  cv::Mat f = blank(wc, hc);
  for (int oy = 0; oy + h <= hc; oy += h + 1)
    for (int ox = 0; ox + w <= wc; ox += w + 1) {
      for (int y = oy; y < oy + h; ++y) {
        set(f, ox, y);
        set(f, ox + w - 1, y);
      }
      for (int x = ox; x < ox + w; ++x) set(f, x, oy + h - 1);
    }
  return f;
}

// Nested U's: concentric U's, each closed at its bottom; the innermost finishes first.
inline cv::Mat nested_us(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  for (int k = 0; 2 * k < wc / 2 && 2 * k < hc; ++k) {
    const int x0 = 2 * k, x1 = wc - 1 - 2 * k, y1 = hc - 1 - 2 * k;
    if (x1 <= x0 || y1 < 0) break;
    for (int y = 0; y <= y1; ++y) {
      set(f, x0, y);
      set(f, x1, y);
    }
    for (int x = x0; x <= x1; ++x) set(f, x, y1);
  }
  return f;
}

// Many nested U's opening upwards, side by side: merge chains inside one row.
inline cv::Mat nested_u_rows(int wc, int hc, int depth = 4) {
  cv::Mat f = blank(wc, hc);
  const int w = 4 * depth;
  const int h = 2 * depth + 1;
  for (int oy = 0; oy + h <= hc; oy += h + 1)
    for (int ox = 0; ox + w <= wc; ox += w + 1)
      for (int k = 0; k < depth; ++k) {
        const int x0 = ox + 2 * k, x1 = ox + w - 1 - 2 * k, y1 = oy + h - 1 - 2 * k;
        for (int y = oy; y <= y1; ++y) {
          set(f, x0, y);
          set(f, x1, y);
        }
        for (int x = x0; x <= x1; ++x) set(f, x, y1);
      }
  return f;
}

// Brick wall: bricks 7 cells wide, 2 rows high, mortar 1 cell, alternate courses offset.
inline cv::Mat bricks(int wc, int hc) {
  cv::Mat f = blank(wc, hc);
  for (int y = 0; y < hc; ++y) {
    if (y % 3 == 2) continue;
    const int off = ((y / 3) & 1) ? 4 : 0;
    for (int x = 0; x < wc; ++x)
      if ((x + off) % 8 != 7) set(f, x, y);
  }
  return f;
}

// Random blobs: n discs of random radius (cells), plus salt with density p.
inline cv::Mat random_blobs(int wc, int hc, int n, int rmax, double p, std::mt19937& rng) {
  cv::Mat f = blank(wc, hc);
  std::uniform_int_distribution<int> ux(0, wc - 1), uy(0, hc - 1), ur(0, rmax);
  for (int i = 0; i < n; ++i) {
    const int cx = ux(rng), cy = uy(rng), r = ur(rng);
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x)
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) set(f, x, y);
  }
  std::bernoulli_distribution salt(p);
  for (int y = 0; y < hc; ++y)
    for (int x = 0; x < wc; ++x)
      if (salt(rng)) set(f, x, y);
  return f;
}

}  // namespace labeler_tb
