// Patterns (seed Eq. 4.1-4.4) on small hand-computed cases.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "blinkspot/host/patterns.hpp"

using namespace blinkspot::host;

TEST_CASE("Q = ceil(log2 L_Y) + 2 patterns (thesis: 9x9 and 16x16 give Q = 6)") {
  PatternParams p;
  const std::pair<int, int> cases[] = {{1, 2}, {2, 3},  {3, 4},  {4, 4},  {5, 5},  {8, 5},
                                       {9, 6}, {16, 6}, {17, 7}, {32, 7}, {33, 8}, {64, 8}};
  for (const auto& [ly, q] : cases) {
    p.spots_y = ly;
    INFO("L_Y = " << ly);
    REQUIRE(pattern_count(p) == q);
  }
}

TEST_CASE("Gray code: adjacent values differ in one bit and decoding inverts encoding") {
  for (std::uint32_t v = 0; v < 4096; ++v) {
    REQUIRE(gray_decode(gray_encode(v)) == v);
    REQUIRE(__builtin_popcount(gray_encode(v) ^ gray_encode(v + 1)) == 1);
  }
  REQUIRE(gray_encode(2) == 3u);
  REQUIRE(gray_encode(3) == 2u);
  REQUIRE(gray_encode(4) == 6u);
}

TEST_CASE(
    "Eq. 4.4 odd inversion for 16 rows: hand-computed words, adjacent rows differ in Q-3 "
    "bits") {
  // n = 4: even rows keep their Gray code, odd rows invert all four bits.
  REQUIRE(blink_word(0, 4) == 0b0000u);
  REQUIRE(blink_word(1, 4) == 0b1110u);   // gray 0001 inverted
  REQUIRE(blink_word(2, 4) == 0b0011u);   // gray 0011
  REQUIRE(blink_word(3, 4) == 0b1101u);   // gray 0010 inverted
  REQUIRE(blink_word(15, 4) == 0b0111u);  // gray 1000 inverted
  for (int eta = 0; eta + 1 < 16; ++eta)
    REQUIRE(__builtin_popcount(blink_word(eta, 4) ^ blink_word(eta + 1, 4)) == 3);
}

TEST_CASE("blink words are one-to-one and decode back for every L_Y up to 64 (odd n too)") {
  for (int ly = 1; ly <= kMaxSpotsPerAxis; ++ly) {
    const int n = id_bits(ly);
    std::set<std::uint32_t> seen;
    for (int eta = 0; eta < ly; ++eta) {
      const std::uint32_t w = blink_word(eta, n);
      INFO("L_Y = " << ly << " eta = " << eta);
      REQUIRE(seen.insert(w).second);
      REQUIRE(decode_blink_word(w, n, ly) == eta);
      if (eta > 0 && n >= 2) {
        // Adjacent rows stay far apart: n - 1 bits (even n) or at least n - 2 (odd n).
        REQUIRE(__builtin_popcount(w ^ blink_word(eta - 1, n)) >= (n % 2 == 0 ? n - 1 : n - 2));
      }
    }
    // Words of no row decode to "unknown".
    for (std::uint32_t w = 0; w < (1u << n); ++w)
      if (!seen.count(w)) REQUIRE(decode_blink_word(w, n, ly) == -1);
  }
}

TEST_CASE("the literal Eq. 4.4 (invert all n bits) is ambiguous for odd n, hence deviation P2") {
  // n = 3 (L_Y = 5..8): row 1 inverted equals row 4.
  const std::uint32_t all = 0b111;
  REQUIRE((gray_encode(1) ^ all) == gray_encode(4));
  REQUIRE(odd_inversion_mask(3) == 0b110u);
  REQUIRE(odd_inversion_mask(4) == 0b1111u);
}

TEST_CASE("Eq. 4.3: w_S at the start bit, w_L at the end bit, by blink state in between") {
  PatternParams p;  // 16 rows, Q = 6
  for (int eta = 0; eta < 16; ++eta) {
    REQUIRE(spot_half_size(p, 0, eta) == p.w_small);
    REQUIRE(spot_half_size(p, 5, eta) == p.w_large);
    for (int i = 1; i <= 4; ++i) {
      const int b = static_cast<int>((blink_word(eta, 4) >> (4 - i)) & 1u);
      REQUIRE(blink_state(p, i, eta) == b);
      REQUIRE(spot_half_size(p, i, eta) == (b ? p.w_large : p.w_small));
    }
  }
  // Row 1 = 1110: large in patterns 1-3, small in pattern 4.
  REQUIRE(spot_half_size(p, 1, 1) == 4);
  REQUIRE(spot_half_size(p, 4, 1) == 2);
}

TEST_CASE("Eq. 4.2: spot centres on the grid, centred by default") {
  PatternParams p;
  p.first_x = 10;
  p.first_y = 20;
  REQUIRE(p.pitch_x() == 7 + 9);
  REQUIRE(p.pitch_y() == 26 + 9);
  REQUIRE(spot_center(p, 0, 0) == cv::Point2d(10, 20));
  REQUIRE(spot_center(p, 3, 2) == cv::Point2d(10 + 3 * 16, 20 + 2 * 35));
  PatternParams c;  // centred: (608 - 1 - 15 * 16) / 2 = 183, (684 - 1 - 15 * 35) / 2 = 79
  REQUIRE(first_spot_center(c) == cv::Point(183, 79));
}

TEST_CASE("Eq. 4.1: a 2x2 grid rendered pixel by pixel") {
  PatternParams p;
  p.spots_x = 2;
  p.spots_y = 2;  // n = 1, Q = 3
  p.w_small = 0;
  p.w_large = 1;
  p.interval_x = 1;
  p.interval_y = 2;
  p.first_x = 2;
  p.first_y = 3;
  p.projector_width = 12;
  p.projector_height = 12;
  REQUIRE_NOTHROW(validate(p));
  const auto imgs = render_patterns(p);
  REQUIRE(imgs.size() == 3);
  // Start bit: single pixels at (2,3), (6,3), (2,8), (6,8).
  REQUIRE(cv::countNonZero(imgs[0]) == 4);
  REQUIRE(imgs[0].at<std::uint8_t>(3, 2) == 255);
  REQUIRE(imgs[0].at<std::uint8_t>(8, 6) == 255);
  // End bit: 3x3 squares.
  REQUIRE(cv::countNonZero(imgs[2]) == 36);
  REQUIRE(imgs[2].at<std::uint8_t>(2, 1) == 255);
  REQUIRE(imgs[2].at<std::uint8_t>(4, 3) == 255);
  REQUIRE(imgs[2].at<std::uint8_t>(5, 3) == 0);
  // Pattern 1 (n = 1, mask 0): row 0 word 0 small, row 1 word 1 large.
  REQUIRE(cv::countNonZero(imgs[1]) == 2 + 18);
  REQUIRE(imgs[1].type() == CV_8UC1);
  REQUIRE(imgs[1].rows == 12);
  REQUIRE(imgs[1].cols == 12);
}

TEST_CASE("overlapping or touching spots are rejected with a message naming them") {
  PatternParams p;
  p.interval_x = 0;
  try {
    validate(p);
    FAIL("accepted touching spots");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    REQUIRE(m.find("(0, 0) and (1, 0)") != std::string::npos);
    REQUIRE(m.find("overlap") != std::string::npos);
    REQUIRE(m.find("D_Xp") != std::string::npos);
  }
  p = PatternParams();
  p.interval_y = -3;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("(0, 0) and (0, 1)"));
}

TEST_CASE("other bad pattern parameters are rejected with the parameter named") {
  PatternParams p;
  p.spots_x = 65;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("L_X"));
  p = PatternParams();
  p.w_small = 4;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("w_L"));
  p = PatternParams();
  p.first_x = 2;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("outside the 608x684"));
  p = PatternParams();
  p.spots_x = 64;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("reaches outside"));
}

TEST_CASE("projector sides above 8192 pixels are rejected before any image is allocated") {
  PatternParams p;
  p.projector_width = p.projector_height = 100000;
  REQUIRE_THROWS_WITH(validate(p),
                      Catch::Contains("100000x100000") && Catch::Contains("at most 8192"));
  REQUIRE_THROWS(render_patterns(p));
  p.projector_width = kMaxProjectorSide + 1;
  p.projector_height = 684;
  REQUIRE_THROWS_WITH(validate(p), Catch::Contains("at most 8192"));
  p.projector_width = kMaxProjectorSide;
  REQUIRE_NOTHROW(validate(p));
}

TEST_CASE("64x64 spots fit a projector large enough and every spot keeps a dark border") {
  PatternParams p;
  p.spots_x = 64;
  p.spots_y = 64;
  p.interval_x = 2;
  p.interval_y = 2;
  p.projector_width = 1024;
  p.projector_height = 1024;
  const auto imgs = render_patterns(p);
  REQUIRE(imgs.size() == 8);
  // End bit: 4096 separate 9x9 squares. Separate under 8-connectivity means that no two touch,
  // not even at a corner: each keeps a dark border.
  REQUIRE(cv::countNonZero(imgs.back()) == 4096 * 81);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(imgs.back() > 0, labels, stats, centroids, 8);
  REQUIRE(n == 4096 + 1);  // and the background
  for (int i = 1; i < n; ++i) {
    REQUIRE(stats.at<int>(i, cv::CC_STAT_WIDTH) == 9);
    REQUIRE(stats.at<int>(i, cv::CC_STAT_HEIGHT) == 9);
    REQUIRE(stats.at<int>(i, cv::CC_STAT_AREA) == 81);
  }
}
