// patterns.hpp: the blink-spot projection patterns (seed, section 4.2.1 (1), Eq. 4.1-4.4).
//
// L_X x L_Y square spots; over the Q patterns of one projection cycle each spot is small
// (edge 2 w_S + 1) or large (edge 2 w_L + 1). Pattern 0 (start bit) has every spot small,
// pattern Q-1 (end bit) every spot large, and patterns 1..Q-2 spell the spot's row eta in
// odd-inverted Gray code, most significant bit first. The column xi needs no code: the camera
// sees every projector column on its own image column (seed, section 4.2.1 (3) a).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace blinkspot::host {

// Largest grid the host supports (the 64 x 64; IDs then take 6 bits).
inline constexpr int kMaxSpotsPerAxis = 64;

// Largest projector side, in pixels. Real DLP/LCoS projectors stop at 4K (4096 x 2160); 8192
// leaves room beyond that, and keeps a pattern set in memory bounded (Q 8-bit images of at most
// 64 MB each, at most 512 MB for Q = 8) instead of letting a typo such as 100000x100000 run the
// machine out of memory.
inline constexpr int kMaxProjectorSide = 8192;

// Pattern parameters. Defaults are the thesis's (seed, section 4.3.1) on the DLP LightCrafter's
// 608 x 684 DMD (seed, section 4.2.2).
struct PatternParams {
  int spots_x = 16;  // L_X: columns of spots
  int spots_y = 16;  // L_Y: rows of spots
  int w_small = 2;   // w_S: a small spot covers |X_p - X_p^xi| <= w_S (edge 2 w_S + 1)
  int w_large = 4;   // w_L: a large spot covers |X_p - X_p^xi| <= w_L (edge 2 w_L + 1)
  // D_Xp, D_Yp: the interval between two adjacent spots, read as the dark gap between the
  // edges of two adjacent *large* spots in projector pixels (docs/host.md, deviation P1: read
  // as a centre pitch, the thesis's own D_Xp = 7 < 2 w_L + 1 = 9 would make spots overlap).
  int interval_x = 7;
  int interval_y = 26;
  // (X_p^0, Y_p^0): centre of spot (0, 0) in projector pixels; unset centres the grid.
  std::optional<int> first_x;
  std::optional<int> first_y;
  int projector_width = 608;
  int projector_height = 684;

  // Centre-to-centre distance of adjacent spots: D + 2 w_L + 1.
  int pitch_x() const { return interval_x + 2 * w_large + 1; }
  int pitch_y() const { return interval_y + 2 * w_large + 1; }
};

// Throws std::invalid_argument saying which parameter (or which two spots) is wrong: counts
// outside 1..kMaxSpotsPerAxis, w_S < 0 or w_S >= w_L, adjacent spots that overlap or touch,
// spots outside the projector image, a projector side above kMaxProjectorSide.
void validate(const PatternParams& p);

// Number of ID bits n = ceil(log2 L_Y) (0 for L_Y = 1).
int id_bits(int spots_y);
// Q = ceil(log2 L_Y) + 2 (Eq. 4.1-4.4).
int pattern_count(const PatternParams& p);

// Gray code and its inverse.
std::uint32_t gray_encode(std::uint32_t value);
std::uint32_t gray_decode(std::uint32_t gray);
// The bits that odd rows invert (Eq. 4.4): all n bits when n is even; all but the least
// significant when n is odd, where inverting all n bits would give two rows the same word
// (docs/host.md, deviation P2).
std::uint32_t odd_inversion_mask(int bits);
// The n-bit blink word of row eta: bit n-1 (MSB) is pattern 1, bit 0 is pattern Q-2.
std::uint32_t blink_word(int eta, int bits);
// Inverse of blink_word: the row, or -1 if the word is no row's word below `spots_y`.
int decode_blink_word(std::uint32_t word, int bits, int spots_y);

// b_i^eta: 1 when spot row eta is large in pattern i (0 <= i < Q); 0 at i = 0, 1 at i = Q-1.
int blink_state(const PatternParams& p, int pattern, int eta);
// w_i^eta (Eq. 4.3).
int spot_half_size(const PatternParams& p, int pattern, int eta);
// (X_p^xi, Y_p^eta) in projector pixels (Eq. 4.2), pixel centres at integer coordinates.
cv::Point2d spot_center(const PatternParams& p, int xi, int eta);
// The centre of spot (0, 0) after applying the "centre the grid" default.
cv::Point first_spot_center(const PatternParams& p);

// P_i (Eq. 4.1) as an 8-bit image of projector_height x projector_width: 255 lit, 0 dark.
cv::Mat render_pattern(const PatternParams& p, int pattern);
// All Q patterns, pattern 0 first. Validates p first.
std::vector<cv::Mat> render_patterns(const PatternParams& p);

// Writes the Q patterns as 8-bit PNGs `dir/pattern_NN.png` (projection order) and their
// description `dir/patterns.json` (parameters, Q, the role and bit of each image, every spot's
// centre and blink word). `dir` must exist. Returns the files written. Throws on error.
std::vector<std::string> write_pattern_set(const std::string& dir, const PatternParams& p);

}  // namespace blinkspot::host
