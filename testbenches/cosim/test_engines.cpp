// The model engine (C++ cycle model of blinkspot_top) and the rtl engine (Verilated MAX 2048 x
// 2048 build) give byte-identical records to the fast path; the twins of bs_crc32 and bs_fifo
// behave as their contracts say, and the bs_cell_accumulator twin's cells are the cell sums.
#include <array>
#include <catch2/catch.hpp>
#include <deque>
#include <random>
#include <utility>
#include <vector>

#include "blinkspot/cell_math.hpp"
#include "blinkspot/cosim/rtl_engine.hpp"
#include "blinkspot/engine.hpp"
#include "blinkspot/model/bs_cell_accumulator.hpp"
#include "blinkspot/model/bs_crc32.hpp"
#include "blinkspot/model/bs_fifo.hpp"
#include "cosim_helpers.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim::test;

TEST_CASE(
    "the bs_crc32 twin folds each word taken into crc one clock later, equal to record.hpp's "
    "crc32_update_word, with busy in that clock",
    "[model]") {
  model::bs_crc32 c;
  std::mt19937_64 rng(1);
  std::uint32_t ref = kCrcInit;  // the CRC of every word taken before the last step
  std::uint32_t pending = 0;     // the word taken in the last step, if pending_valid
  bool pending_valid = false;
  for (int i = 0; i < 3000; ++i) {
    // back-to-back words (as the record builder's words), restarts after an idle clock, gaps
    const bool en = rng() % 4 != 0;
    const bool init = en && !pending_valid && rng() % 8 == 0;
    const std::uint32_t w = static_cast<std::uint32_t>(rng());
    if (pending_valid) ref = crc32_update_word(ref, pending);
    if (init) ref = kCrcInit;
    c.step({init, en, w});
    pending = w;
    pending_valid = en;
    REQUIRE(c.outputs().busy == en);
    REQUIRE(c.outputs().crc == ref);
  }
  REQUIRE(c.restart_violations() == 0);
  // A restart in the clock of a pending fold would lose that word: counted.
  c.step({false, true, 1});
  c.step({true, true, 2});
  REQUIRE(c.restart_violations() == 1);
}

TEST_CASE(
    "the bs_fifo twin keeps order under random push and pop, and its count is the words in its RAM",
    "[model]") {
  constexpr int kDepth = 16;
  model::bs_fifo<std::uint64_t> f(kDepth);
  std::deque<std::uint64_t> ref;  // every word pushed and not yet popped
  std::mt19937_64 rng(2);
  std::uint64_t next = 0;
  auto check_counts = [&](const model::bs_fifo<std::uint64_t>::Outputs& o) {
    REQUIRE(o.count + o.free == kDepth);
    REQUIRE(o.room2 == (o.free >= 2));  // the registered room test is the direct one
    // count covers the RAM only: the other words held are the output register's and at most
    // one in the read stage between them
    const std::size_t outside_ram = o.out_valid ? 1u : 0u;
    REQUIRE(ref.size() >= o.count + outside_ram);
    REQUIRE(ref.size() <= o.count + outside_ram + 1u);
    REQUIRE(o.nonempty == !ref.empty());
  };
  std::size_t pops = 0, full_clocks = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto o = f.outputs();
    check_counts(o);
    if (o.free == 0) ++full_clocks;
    model::bs_fifo<std::uint64_t>::Inputs in;
    in.push = (rng() % 3 != 0) && o.free > 0;
    in.push_data = next;
    in.pop = rng() % 2 == 0;
    if (o.out_valid && in.pop) {
      REQUIRE(!ref.empty());
      REQUIRE(o.out_data == ref.front());
      ref.pop_front();
      ++pops;
    }
    if (in.push) ref.push_back(next++);
    f.step(in);
  }
  // drain: every word left comes out, in order, and the FIFO ends empty
  for (int i = 0; i < 4 * kDepth && !ref.empty(); ++i) {
    const auto o = f.outputs();
    check_counts(o);
    if (o.out_valid) {
      REQUIRE(o.out_data == ref.front());
      ref.pop_front();
    }
    f.step({false, 0, true});
  }
  REQUIRE(ref.empty());
  REQUIRE(!f.outputs().nonempty);
  REQUIRE(f.outputs().count == 0);
  // the random schedule did exercise the FIFO: many words through it, and it was full at times
  REQUIRE(pops > 5000);
  REQUIRE(full_clocks > 0);
}

namespace {
void engines_agree(Engine& e, const EngineConfig& c, int frames, std::uint64_t seed) {
  auto fast = make_fast_engine();
  fast->configure(c);
  e.configure(c);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < frames; ++i) {
    const Frame f = i % 3 == 2 ? cell_checkerboard(c.width, c.height)
                               : random_spots(rng, c.width, c.height, c.width * c.height / 256);
    std::vector<std::uint32_t> a, b;
    e.process_frame(f.px.data(), a);
    fast->process_frame(f.px.data(), b);
    INFO("frame " << i << ": " << diff_words(a, b));
    REQUIRE(a == b);
  }
}
}  // namespace

namespace {
// Frames of W4 beats a line and ROWS cell rows into the bs_cell_accumulator twin (records mode,
// random masks; before each beat idle clocks for as long as a 1-in-GAP draw comes up, none with
// GAP 0), the first frame aborted after ABORT_AT beats (none if negative): the cells it emits,
// and the cell sums of the beats, {m00, sx, sy, eof} each.
using CellRow = std::array<std::uint32_t, 4>;
std::pair<std::vector<CellRow>, std::vector<CellRow>> accumulate_frames(
    model::bs_cell_accumulator& acc, std::uint32_t w4, std::uint32_t rows, int frames, unsigned gap,
    int abort_at, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<CellRow> got, want;
  auto clock = [&](const model::bs_cell_accumulator::Inputs& in) {
    acc.step(in);
    const auto o = acc.outputs();
    if (o.cell_valid) got.push_back({o.cell_m00, o.cell_sx, o.cell_sy, o.cell_eof ? 1u : 0u});
  };
  for (int f = 0; f < frames; ++f) {
    std::vector<cell_math::CellSums> row(w4);
    int beats = 0;
    bool aborted = false;
    for (std::uint32_t y = 0; y < rows * kCellSize && !aborted; ++y) {
      for (std::uint32_t x = 0; x < w4; ++x) {
        if (f == 0 && beats++ == abort_at) {  // (the aborting beat is not forwarded)
          model::bs_cell_accumulator::Inputs ab;
          ab.rec_abort = true;
          clock(ab);
          aborted = true;
          break;
        }
        while (gap != 0 && rng() % gap == 0) clock({});
        model::bs_cell_accumulator::Inputs in;
        in.beat.valid = true;
        in.beat.mask = static_cast<std::uint32_t>(rng() % 16);
        in.beat.line = y % kCellSize;
        in.beat.col = x;
        in.beat.last_col = x == w4 - 1;
        in.beat.eof = in.beat.last_col && y == rows * kCellSize - 1;
        in.beat.mode = static_cast<std::uint32_t>(kModeRecords);
        in.rec_sof = x == 0 && y == 0;
        if (y % kCellSize == 0) row[x] = {};
        cell_math::add_beat(row[x], in.beat.mask, in.beat.line);
        if (in.beat.line == kCellSize - 1)
          want.push_back({row[x].m00, row[x].sx, row[x].sy, in.beat.eof ? 1u : 0u});
        clock(in);
      }
    }
  }
  for (int i = 0; i < 4; ++i) clock({});
  return {got, want};
}
}  // namespace

TEST_CASE(
    "the bs_cell_accumulator twin emits each cell's sums, and its registered line-buffer write "
    "is never missed from the smallest width (4 beats a line) on, with or without idle clocks and "
    "after an abort, and at 3 beats a line the stale-read check counts",
    "[model]") {
  for (const unsigned gap : {0u, 2u, 5u}) {
    for (const int abort_at : {-1, 3, 9, 21}) {
      model::bs_cell_accumulator acc(7);
      const auto [got, want] = accumulate_frames(acc, 4, 3, 3, gap, abort_at, 7 + gap);
      CHECK(got == want);
      CHECK(acc.stale_reads() == 0);
    }
  }
  model::bs_cell_accumulator wide(7);
  const auto [got, want] = accumulate_frames(wide, 128, 2, 2, 3, 200, 11);
  CHECK(got == want);
  CHECK(wide.stale_reads() == 0);
  // below the smallest width a line-1 beat's read is issued while its column's write is pending
  model::bs_cell_accumulator narrow(7);
  accumulate_frames(narrow, 3, 1, 1, 0, -1, 13);
  CHECK(narrow.stale_reads() > 0);
}

TEST_CASE("the model engine gives byte-identical records to the fast path", "[model]") {
  auto m = make_model_engine(kLargestMaxWidth, kLargestMaxHeight, kDefaultMaxLabels);
  REQUIRE(m->name() == "model");
  EngineConfig c;
  c.width = 320;
  c.height = 96;
  c.theta_b = 80;
  c.theta_l = 2;
  engines_agree(*m, c, 6, 1);
  REQUIRE_THROWS_AS(m->configure(EngineConfig{18, 16, 50, 1}), std::invalid_argument);
}

TEST_CASE("the rtl engine gives byte-identical records to the fast path up to 2048x2048",
          "[cosim]") {
  auto r = cosim::make_rtl_engine();
  REQUIRE(r->name() == "rtl");
  REQUIRE(r->max_width() == kLargestMaxWidth);
  engines_agree(*r, EngineConfig{64, 32, 50, 1}, 6, 2);
  auto r2 = cosim::make_rtl_engine();
  engines_agree(*r2, EngineConfig{kLargestMaxWidth, kLargestMaxHeight, 50, 1}, 2, 3);
}

// At a frame's end the labeler's last two complete phases run back to back: up to one REGION
// per cell of a row at one per clock, while the record builder takes one per 6 clocks. The item
// FIFO of the 2048-wide builds (derived from MAX_WIDTH: 512) must hold that burst, so that a
// frame with no output backpressure never loses a region (a 256-deep FIFO dropped 169 of the
// 2048 x 8 checkerboard's last row). 1552 pixels: a width whose cells per row are not a power of
// two.
TEST_CASE("the model and rtl engines keep every region of the widest checkerboards", "[cosim]") {
  auto fast = make_fast_engine();
  auto model_engine = make_model_engine(kLargestMaxWidth, kLargestMaxHeight, kDefaultMaxLabels);
  auto rtl_engine = cosim::make_rtl_engine();
  const std::vector<std::pair<int, int>> sizes{
      {kLargestMaxWidth, 8}, {1552, 16}, {kLargestMaxWidth, kLargestMaxHeight}};
  for (const auto& [w, h] : sizes) {
    const EngineConfig c{w, h, 50, 1};
    const Frame f = cell_checkerboard(w, h);
    std::vector<std::uint32_t> expected;
    fast->configure(c);
    fast->process_frame(f.px.data(), expected);
    Record r;
    REQUIRE(parse_record(expected, r).empty());
    const std::size_t cells = static_cast<std::size_t>(w / kCellSize) * (h / kCellSize);
    REQUIRE(r.regions.size() == (cells + 1) / 2);
    for (Engine* e : {model_engine.get(), rtl_engine.get()}) {
      INFO(e->name() << " " << w << "x" << h);
      e->configure(c);
      std::vector<std::uint32_t> got;
      e->process_frame(f.px.data(), got);
      Record g;
      REQUIRE(parse_record(got, g).empty());
      CHECK(g.flags == 0);
      CHECK(g.regions.size() == r.regions.size());
      CHECK(got == expected);
    }
  }
}
