// The fast path (blinkspot::fast) against the oracle (oracle.hpp): random and directed frames,
// the words variant, the fast engine, bad arguments.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "blinkspot/engine.hpp"
#include "blinkspot/fast_path.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/record.hpp"
#include "oracle.hpp"

using namespace blinkspot;

namespace {

Record run_fast(const cv::Mat& f, int theta_b, int theta_l, std::uint32_t index = 0) {
  return fast::extract_frame(f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step[0]),
                             theta_b, theta_l, index);
}

// The fast path must equal the oracle region by region, and both faces of the fast path must
// serialize to the same words.
std::size_t check_frame(const cv::Mat& f, int theta_b, int theta_l, std::uint32_t index = 7) {
  const Record want = test::oracle_record(f, theta_b, theta_l, index);
  const Record got = run_fast(f, theta_b, theta_l, index);
  INFO("frame " << f.cols << "x" << f.rows << " theta_b " << theta_b << " theta_l " << theta_l);
  REQUIRE(got.regions.size() == want.regions.size());
  for (std::size_t i = 0; i < want.regions.size(); ++i) {
    INFO("region " << i);
    REQUIRE(got.regions[i] == want.regions[i]);
  }
  REQUIRE(got.frame_index == want.frame_index);
  REQUIRE(got.width == want.width);
  REQUIRE(got.height == want.height);
  REQUIRE(got.theta_b == want.theta_b);
  REQUIRE(got.theta_l == want.theta_l);
  REQUIRE(got.flags == 0);
  REQUIRE(got.dropped_regions == 0);
  const std::vector<std::uint32_t> words = serialize_words(want);
  REQUIRE(got.crc == words.back());
  std::vector<std::uint32_t> fw = {0xDEADBEEFu};  // words are appended after what is there
  fast::extract_frame_words(f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step[0]), theta_b,
                            theta_l, index, fw);
  REQUIRE(fw.size() == words.size() + 1);
  REQUIRE(std::vector<std::uint32_t>(fw.begin() + 1, fw.end()) == words);
  return want.regions.size();
}

// A frame whose active cells (at theta_b 50, theta_l 1) are exactly `cells` (CV_8U, non-zero
// = active); each active cell gets a random non-empty set of bright pixels.
cv::Mat frame_from_cells(const cv::Mat& cells, std::mt19937& rng) {
  cv::Mat f(cells.rows * kCellSize, cells.cols * kCellSize, CV_8UC1, cv::Scalar(0));
  std::uniform_int_distribution<int> dark(0, 50), bright(51, 255), coin(0, 1);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x)
      f.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(dark(rng));
  for (int cy = 0; cy < cells.rows; ++cy) {
    for (int cx = 0; cx < cells.cols; ++cx) {
      if (!cells.at<std::uint8_t>(cy, cx)) continue;
      std::uniform_int_distribution<int> pick(0, kCellSize * kCellSize - 1);
      const int forced = pick(rng);
      for (int k = 0; k < kCellSize * kCellSize; ++k) {
        if (k == forced || coin(rng))
          f.at<std::uint8_t>(cy * kCellSize + k / kCellSize, cx * kCellSize + k % kCellSize) =
              static_cast<std::uint8_t>(bright(rng));
      }
    }
  }
  return f;
}

// Random frame: dark noise, random blobs (ellipses, rectangles, lines) of random brightness,
// random salt of random density.
cv::Mat random_frame(int w, int h, std::mt19937& rng) {
  cv::Mat f(h, w, CV_8UC1);
  std::uniform_int_distribution<int> base(0, 60);
  const int noise_hi = base(rng);
  cv::randu(f, cv::Scalar(0), cv::Scalar(noise_hi + 1));
  std::uniform_int_distribution<int> nblobs(0, 40), shape(0, 2), level(20, 255);
  std::uniform_int_distribution<int> px(-8, w + 8), py(-8, h + 8), rad(1, std::max(2, w / 6));
  std::uniform_real_distribution<double> ang(0, 180);
  const int blobs = nblobs(rng);
  for (int b = 0; b < blobs; ++b) {
    const cv::Point c(px(rng), py(rng));
    const cv::Scalar v(level(rng));
    switch (shape(rng)) {
      case 0:
        cv::ellipse(f, c, cv::Size(rad(rng), rad(rng)), ang(rng), 0, 360, v, cv::FILLED);
        break;
      case 1:
        cv::rectangle(f, c, cv::Point(px(rng), py(rng)), v, (rad(rng) % 3 == 0) ? 2 : cv::FILLED);
        break;
      default:
        cv::line(f, c, cv::Point(px(rng), py(rng)), v, 1 + rad(rng) % 4);
        break;
    }
  }
  std::uniform_real_distribution<double> density(0, 0.3), u01(0, 1);
  const double d = u01(rng) < 0.5 ? density(rng) : 0.0;
  std::uniform_int_distribution<int> salt(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (u01(rng) < d) f.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(salt(rng));
  return f;
}

cv::Mat cells_mat(const std::vector<std::string>& rows) {
  cv::Mat m(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<std::uint8_t>(y, x) = rows[y][x] == '#' ? 1 : 0;
  return m;
}

}  // namespace

TEST_CASE("fast path equals the OpenCV oracle on random frames of random size and thresholds") {
  std::mt19937 rng(20261212);
  std::uniform_int_distribution<int> wq(kMinWidth / kCellSize, 512 / kCellSize),
      hq(kMinHeight / kCellSize, 512 / kCellSize), tl(1, kMaxThetaL), tb(0, 255), pad(0, 40);
  std::size_t regions = 0, frames_with_regions = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int w = wq(rng) * kCellSize, h = hq(rng) * kCellSize;
    cv::Mat f = random_frame(w, h, rng);
    // Sometimes a view into a larger buffer (stride > width).
    const int p = pad(rng);
    if (p > 0) {
      cv::Mat big(h, w + p, CV_8UC1, cv::Scalar(255));
      f.copyTo(big(cv::Rect(0, 0, w, h)));
      f = big(cv::Rect(0, 0, w, h));
    }
    const int theta_b = (iter % 4 == 0) ? tb(rng) : 30 + tb(rng) % 120;
    const int theta_l = (iter % 3 == 0) ? 1 : tl(rng);
    const std::size_t n = check_frame(f, theta_b, theta_l, static_cast<std::uint32_t>(iter));
    regions += n;
    frames_with_regions += n > 0;
  }
  // The generator is not degenerate: most frames have regions, many in total.
  CHECK(frames_with_regions > 200);
  CHECK(regions > 3000);
  WARN("random frames: " << frames_with_regions << " of 300 with regions, " << regions
                         << " regions");
}

TEST_CASE("fast path equals the oracle on random cell maps of every density, all widths 16..132") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int w = kMinWidth; w <= 132; w += kCellSize) {
    for (int h : {4, 8, 20, 64}) {
      const double density = u01(rng);
      cv::Mat cells(h / kCellSize, w / kCellSize, CV_8UC1);
      for (int y = 0; y < cells.rows; ++y)
        for (int x = 0; x < cells.cols; ++x) cells.at<std::uint8_t>(y, x) = u01(rng) < density;
      check_frame(frame_from_cells(cells, rng), 50, 1);
    }
  }
}

TEST_CASE("all black frame has no regions and a valid record") {
  cv::Mat f(512, 512, CV_8UC1, cv::Scalar(0));
  const Record r = run_fast(f, 50, 1);
  REQUIRE(r.regions.empty());
  check_frame(f, 50, 1);
  check_frame(f, 0, 1);  // I > theta_B is strict: 0 > 0 is false
}

TEST_CASE("all white frame is one region covering the frame") {
  for (auto [w, h] : {std::pair{16, 4}, std::pair{512, 512}, std::pair{640, 480}}) {
    cv::Mat f(h, w, CV_8UC1, cv::Scalar(255));
    const Record r = run_fast(f, 50, 16);
    REQUIRE(r.regions.size() == 1);
    const Region& g = r.regions[0];
    REQUIRE(g.m00 == static_cast<std::uint32_t>(w * h));
    REQUIRE(g.m10 == static_cast<std::uint32_t>(h) * (w * (w - 1) / 2));
    REQUIRE(g.m01 == static_cast<std::uint32_t>(w) * (h * (h - 1) / 2));
    REQUIRE(g.cell_x0 == 0);
    REQUIRE(g.cell_y0 == 0);
    REQUIRE(g.cell_x1 == w / 4 - 1);
    REQUIRE(g.cell_y1 == h / 4 - 1);
    check_frame(f, 50, 16);
    REQUIRE(run_fast(f, 255, 1).regions.empty());  // nothing is above 255
  }
}

TEST_CASE("2048x2048 all white: m10 and m01 are exact in 32 bits (4292870144)") {
  cv::Mat f(2048, 2048, CV_8UC1, cv::Scalar(200));
  const Record r = run_fast(f, 50, 1);
  REQUIRE(r.regions.size() == 1);
  REQUIRE(r.regions[0].m00 == (1u << 22));
  REQUIRE(r.regions[0].m10 == 4292870144u);
  REQUIRE(r.regions[0].m01 == 4292870144u);
  REQUIRE(r.regions[0].cell_x1 == 511);
  REQUIRE(r.regions[0].cell_y1 == 511);
  check_frame(f, 50, 1);
}

TEST_CASE("single pixels at the corners and edges give exact one-pixel regions") {
  const int w = 68, h = 40;
  const std::vector<cv::Point> pts = {{0, 0},     {w - 1, 0}, {0, h - 1},  {w - 1, h - 1},
                                      {w / 2, 0}, {0, h / 2}, {w - 1, 21}, {33, h - 1},
                                      {15, 17},   {16, 17}};
  for (const cv::Point& p : pts) {
    cv::Mat f(h, w, CV_8UC1, cv::Scalar(10));
    f.at<std::uint8_t>(p) = 51;
    const Record r = run_fast(f, 50, 1);
    REQUIRE(r.regions.size() == 1);
    REQUIRE(r.regions[0].m00 == 1);
    REQUIRE(r.regions[0].m10 == static_cast<std::uint32_t>(p.x));
    REQUIRE(r.regions[0].m01 == static_cast<std::uint32_t>(p.y));
    REQUIRE(r.regions[0].cell_x0 == p.x / 4);
    REQUIRE(r.regions[0].cell_y1 == p.y / 4);
    REQUIRE(run_fast(f, 50, 2).regions.empty());
    check_frame(f, 50, 1);
  }
  // All of them at once.
  cv::Mat f(h, w, CV_8UC1, cv::Scalar(0));
  for (const cv::Point& p : pts) f.at<std::uint8_t>(p) = 255;
  check_frame(f, 50, 1);
}

TEST_CASE("512x512 checkerboard of active cells gives 8192 regions in raster order") {
  cv::Mat cells(128, 128, CV_8UC1);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) cells.at<std::uint8_t>(y, x) = (x + y) % 2 == 0;
  std::mt19937 rng(1);
  const cv::Mat f = frame_from_cells(cells, rng);
  const Record r = run_fast(f, 50, 1);
  REQUIRE(r.regions.size() == 8192);
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const int y = static_cast<int>(i) / 64;
    const int x = 2 * (static_cast<int>(i) % 64) + y % 2;
    REQUIRE(r.regions[i].cell_y1 == y);
    REQUIRE(r.regions[i].cell_x0 == x);
  }
  check_frame(f, 50, 1);
}

// The record order comes from each region's key run, kept with the run index in the low 17 bits
// (fast_path.cpp, RegionSums::last): a 2048x2048 checkerboard has the most runs a frame can have,
// 256 per cell row, 2^17 in all, the last one at the largest index.
TEST_CASE("the most runs a frame can have (2^17, a 2048x2048 checkerboard) keep raster order") {
  constexpr int kCells = 512;
  cv::Mat cells(kCells, kCells, CV_8UC1);
  for (int y = 0; y < kCells; ++y)
    for (int x = 0; x < kCells; ++x) cells.at<std::uint8_t>(y, x) = (x + y) % 2 == 0;
  std::mt19937 rng(2);
  const cv::Mat f = frame_from_cells(cells, rng);
  fast::Extractor ex;
  const Record r =
      ex.extract(f.data, f.cols, f.rows, static_cast<std::ptrdiff_t>(f.step[0]), 50, 1, 0);
  REQUIRE(ex.last_run_count() == (std::size_t{1} << 17));
  REQUIRE(r.regions.size() == (std::size_t{1} << 17));
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const int y = static_cast<int>(i) / (kCells / 2);
    const int x = 2 * (static_cast<int>(i) % (kCells / 2)) + y % 2;
    REQUIRE(r.regions[i].cell_y1 == y);
    REQUIRE(r.regions[i].cell_x0 == x);
  }
  check_frame(f, 50, 1);
}

// Runs of up to 70 cells (the AVX2 run moments take 16 columns = 4 cells at a time) at random
// places in a 1024-pixel-wide frame (256 cells: four 64-cell bitmap words per row), so that runs
// cross word edges and meet the runs above in every way: at, before and after a word edge.
TEST_CASE("long runs and runs across 64-cell bitmap words are linked and summed exactly") {
  std::mt19937 rng(64);
  constexpr int kCellsX = 256;
  std::uniform_int_distribution<int> start(0, kCellsX - 1), length(1, 70), per_row(0, 6);
  for (int frame = 0; frame < 20; ++frame) {
    cv::Mat cells(48, kCellsX, CV_8UC1, cv::Scalar(0));
    for (int y = 0; y < cells.rows; ++y) {
      const int n = per_row(rng);
      for (int k = 0; k < n; ++k) {
        // Half of the runs start just before a word edge (cell 64 k - 3 .. 64 k).
        int x0 = start(rng);
        if (k % 2 == 0) x0 = (x0 / 64) * 64 + 61 + x0 % 4;
        const int x1 = std::min(kCellsX - 1, x0 + length(rng) - 1);
        for (int x = std::min(x0, kCellsX - 1); x <= x1; ++x) cells.at<std::uint8_t>(y, x) = 1;
      }
    }
    const cv::Mat f = frame_from_cells(cells, rng);
    check_frame(f, 50, 1);
    check_frame(f, 50, 1 + frame % kMaxThetaL);
  }
}

TEST_CASE("a square spiral of cells is one region") {
  const int n = 41;
  cv::Mat cells(n, n, CV_8UC1, cv::Scalar(0));
  // Walk inwards: right, down, left, up with shrinking legs, leaving a one-cell gap.
  int x = 0, y = 0, dx = 1, dy = 0, leg = n - 1;
  cells.at<std::uint8_t>(y, x) = 1;
  for (int turn = 0; leg > 0; ++turn) {
    for (int s = 0; s < leg; ++s) {
      x += dx;
      y += dy;
      cells.at<std::uint8_t>(y, x) = 1;
    }
    const int ndx = -dy, ndy = dx;
    dx = ndx;
    dy = ndy;
    if (turn >= 1 && turn % 2 == 1) leg -= 2;
  }
  std::mt19937 rng(2);
  const cv::Mat f = frame_from_cells(cells, rng);
  const Record r = run_fast(f, 50, 1);
  REQUIRE(r.regions.size() == 1);
  check_frame(f, 50, 1);
  // And its inverse: the gaps form one more region plus whatever is enclosed.
  cv::Mat inv = 1 - cells;
  check_frame(frame_from_cells(inv, rng), 50, 1);
}

TEST_CASE("combs, U shapes and nested shapes are merged and ordered like the labeler") {
  const std::vector<std::vector<std::string>> maps = {
      // comb, teeth down: one region, last row has many runs; regions between teeth come after
      {"################", "#.#.#.#.#.#.#.#.", "#.#.#.#.#.#.#.#.", "#.#.#.#.#.#.#.#."},
      {"################", "#.#.#.#.#.#.#.#.", "#.#.#.#.#.#.#.#.", "#...#...#...#..#"},
      // comb, teeth up: many runs merge in the last row
      {"#.#.#.#.#.#.#.#.", "#.#.#.#.#.#.#.#.", "#.#.#.#.#.#.#.#.", "################"},
      // U, inverted U, with islands ending in the same row
      {"#......#..#.....", "#..##..#..#.....", "#......#..#..#..", "########..####.."},
      {"########....####", "#......#....#..#", "#..#...#.##.#..#", "#......#....#..#"},
      // W: three arms merging at different rows, a staircase, a region inside a ring
      {"#...#...#.......", "#...#...#.......", "#...#####.......", "#####...........",
       "................", "#######.........", "#.....#.........", "#.###.#.........",
       "#.#.#.#.........", "#.###.#.........", "#.....#.........", "#######........."},
      {"#...............", "##..............", ".##.............", "..##............",
       "...##...........", "....##..........", ".....##.........", "......##........"},
      // Interleaved: a region whose leftmost cell in its last row is right of another's
      {"....######......", "....#....#......", "....#.##.#......", "#...#.##.#...#..",
       "#.........#..#..", "##############.."},
  };
  std::mt19937 rng(3);
  for (const auto& m : maps) {
    const cv::Mat cells = cells_mat(m);
    check_frame(frame_from_cells(cells, rng), 50, 1);
    // Transposed-ish variants: flipped vertically and horizontally.
    cv::Mat fl;
    cv::flip(cells, fl, 0);
    check_frame(frame_from_cells(fl, rng), 50, 1);
    cv::flip(cells, fl, 1);
    check_frame(frame_from_cells(fl, rng), 50, 1);
  }
}

TEST_CASE("one region spanning the frame: its border cells") {
  for (auto [w, h] : {std::pair{16, 4}, std::pair{64, 48}, std::pair{512, 512}}) {
    cv::Mat cells(h / 4, w / 4, CV_8UC1, cv::Scalar(0));
    cv::rectangle(cells, cv::Rect(0, 0, cells.cols, cells.rows), cv::Scalar(1), 1);
    std::mt19937 rng(4);
    const cv::Mat f = frame_from_cells(cells, rng);
    const Record r = run_fast(f, 50, 1);
    REQUIRE(r.regions.size() == 1);
    REQUIRE(r.regions[0].cell_x0 == 0);
    REQUIRE(r.regions[0].cell_y0 == 0);
    REQUIRE(r.regions[0].cell_x1 == w / 4 - 1);
    REQUIRE(r.regions[0].cell_y1 == h / 4 - 1);
    check_frame(f, 50, 1);
  }
}

TEST_CASE("negative stride (bottom-up buffer) reads the rows in the order given") {
  std::mt19937 rng(9);
  const cv::Mat f = random_frame(100, 60, rng);
  cv::Mat flipped;
  cv::flip(f, flipped, 0);
  const Record a = fast::extract_frame(flipped.ptr(59), 100, 60,
                                       -static_cast<std::ptrdiff_t>(flipped.step[0]), 50, 1, 0);
  REQUIRE(serialize_words(a) == serialize_words(test::oracle_record(f, 50, 1, 0)));
}

TEST_CASE("theta_L counts the set pixels of a cell: 16 needs a full cell") {
  cv::Mat f(8, 16, CV_8UC1, cv::Scalar(0));
  f(cv::Rect(0, 0, 4, 4)).setTo(100);
  f(cv::Rect(4, 0, 4, 4)).setTo(100);
  f.at<std::uint8_t>(3, 7) = 0;  // cell 1 has 15 pixels
  REQUIRE(run_fast(f, 50, 16).regions.size() == 1);
  REQUIRE(run_fast(f, 50, 16).regions[0].m00 == 16);
  REQUIRE(run_fast(f, 50, 15).regions[0].m00 == 31);
  for (int tl = 1; tl <= kMaxThetaL; ++tl) check_frame(f, 50, tl);
}

TEST_CASE("the Extractor reuses its memory across frames of different sizes") {
  fast::Extractor ex;
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    const int w = (k % 2) ? 512 : 16 + 4 * k;
    const int h = (k % 3) ? 64 : 4 + 8 * k;
    const cv::Mat f = random_frame(w, h, rng);
    const Record got = ex.extract(f.data, w, h, w, 50, 1, 3);
    REQUIRE(serialize_words(got) == serialize_words(test::oracle_record(f, 50, 1, 3)));
  }
}

TEST_CASE("crc32_update_words (slicing / carry-less multiply) equals crc32_update_word") {
  std::mt19937 rng(6);
  std::vector<std::size_t> sizes;
  for (std::size_t n = 0; n < 200; ++n) sizes.push_back(n);
  for (std::size_t n : {255u, 256u, 257u, 1000u, 4033u, 40968u}) sizes.push_back(n);
  for (std::size_t n : sizes) {
    std::vector<std::uint32_t> w(n);
    for (auto& v : w) v = rng();
    std::uint32_t ref = kCrcInit;
    for (auto v : w) ref = crc32_update_word(ref, v);
    INFO(n << " words");
    REQUIRE(fast::crc32_update_words(kCrcInit, w.data(), w.size()) == ref);
    REQUIRE(fast::crc32_update_words(0x12345678u, w.data(), w.size()) == [&] {
      std::uint32_t c = 0x12345678u;
      for (auto v : w) c = crc32_update_word(c, v);
      return c;
    }());
  }
}

TEST_CASE("fast engine: frame_index counts frames from 0, across reconfiguration") {
  auto e = make_fast_engine();
  REQUIRE(e->name() == "fast");
  REQUIRE(e->max_width() == kLargestMaxWidth);
  REQUIRE(e->max_height() == kLargestMaxHeight);
  e->configure(EngineConfig{64, 32, 40, 2});
  std::mt19937 rng(8);
  std::vector<std::uint32_t> out;
  std::vector<std::uint32_t> want;
  for (std::uint32_t k = 0; k < 5; ++k) {
    if (k == 3) e->configure(EngineConfig{32, 16, 60, 1});
    const int w = k < 3 ? 64 : 32, h = k < 3 ? 32 : 16;
    const cv::Mat f = random_frame(w, h, rng);
    e->process_frame(f.data, out);
    const auto words = serialize_words(test::oracle_record(f, k < 3 ? 40 : 60, k < 3 ? 2 : 1, k));
    want.insert(want.end(), words.begin(), words.end());
  }
  REQUIRE(out == want);
}

TEST_CASE("fast engine rejects bad configurations, naming the value") {
  auto e = make_fast_engine();
  auto msg = [&](EngineConfig c) {
    try {
      e->configure(c);
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(msg({18, 16, 50, 1}), Catch::Contains("width 18"));
  CHECK_THAT(msg({12, 16, 50, 1}), Catch::Contains("width 12"));
  CHECK_THAT(msg({2052, 16, 50, 1}), Catch::Contains("width 2052"));
  CHECK_THAT(msg({0, 16, 50, 1}), Catch::Contains("width 0"));
  CHECK_THAT(msg({16, 0, 50, 1}), Catch::Contains("height 0"));
  CHECK_THAT(msg({16, 6, 50, 1}), Catch::Contains("height 6"));
  CHECK_THAT(msg({16, 2052, 50, 1}), Catch::Contains("height 2052"));
  CHECK_THAT(msg({16, 16, -1, 1}), Catch::Contains("theta_b -1"));
  CHECK_THAT(msg({16, 16, 256, 1}), Catch::Contains("theta_b 256"));
  CHECK_THAT(msg({16, 16, 50, 0}), Catch::Contains("theta_l 0"));
  CHECK_THAT(msg({16, 16, 50, 17}), Catch::Contains("theta_l 17"));
  CHECK(msg({2048, 2048, 255, 16}) == "accepted");
  CHECK(msg({16, 4, 0, 1}) == "accepted");
}

TEST_CASE("extract_frame rejects bad arguments, naming the value") {
  std::vector<std::uint8_t> px(64 * 64, 0);
  REQUIRE_THROWS_WITH(fast::extract_frame(px.data(), 20, 16, 16, 50, 1, 0),
                      Catch::Contains("stride 16"));
  REQUIRE_THROWS_WITH(fast::extract_frame(px.data(), 62, 16, 64, 50, 1, 0),
                      Catch::Contains("width 62"));
  REQUIRE_THROWS_WITH(fast::extract_frame(px.data(), 16, 2, 64, 50, 1, 0),
                      Catch::Contains("height 2"));
  REQUIRE_THROWS_WITH(fast::extract_frame(px.data(), 16, 16, 64, 300, 1, 0),
                      Catch::Contains("theta_b 300"));
  REQUIRE_THROWS_WITH(fast::extract_frame(px.data(), 16, 16, 64, 50, 20, 0),
                      Catch::Contains("theta_l 20"));
  std::vector<std::uint32_t> out;
  REQUIRE_THROWS_AS(fast::extract_frame_words(px.data(), 16, 16, 64, 50, 0, 0, out),
                    std::invalid_argument);
  REQUIRE(out.empty());
}
