// Tracking and ID decoding (seed section 4.2.1 (3), Eq. 4.13-4.23) on small hand-computed
// cases: first the per-equation functions, then the same behaviour through Reconstructor.
#include <catch2/catch.hpp>

#include "blinkspot/host/decode.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "synthetic.hpp"

using namespace blinkspot::host;
using bsp::kUnknown;

TEST_CASE("Eq. 4.13: a region joins the nearest column within theta_D, else none") {
  const std::vector<double> cols = {100, 140, 180};
  REQUIRE(bsp::assign_column(100, cols, 15) == 0);
  REQUIRE(bsp::assign_column(114.9, cols, 15) == 0);
  REQUIRE(bsp::assign_column(115.1, cols, 15) == kUnknown);
  REQUIRE(bsp::assign_column(126, cols, 15) == 1);
  REQUIRE(bsp::assign_column(84.9, cols, 15) == kUnknown);
  REQUIRE(bsp::assign_column(190, cols, 15) == 2);
}

TEST_CASE("Eq. 4.15-4.16: the nearest region along the column, unless farther than theta_G") {
  const std::vector<double> ys = {10, 36, 62};
  REQUIRE(bsp::nearest_within(30, ys, 15) == 1);
  REQUIRE(bsp::nearest_within(48, ys, 15) == 1);
  REQUIRE(bsp::nearest_within(49.5, ys, 15) == 2);
  REQUIRE(bsp::nearest_within(80, ys, 15) == kUnknown);
  REQUIRE(bsp::nearest_within(5, {}, 15) == kUnknown);
}

TEST_CASE("Eq. 4.17: tau restarts when the total area falls below theta_S of the last frame") {
  // End bit (all large, area 256 * 90) -> start bit (all small, 256 * 28): ratio 0.31.
  REQUIRE(bsp::frame_order(5, 256 * 28, 256 * 90, 0.7) == 0);
  REQUIRE(bsp::frame_order(0, 256 * 60, 256 * 28, 0.7) == 1);
  REQUIRE(bsp::frame_order(2, 100, 140, 0.7) == 3);  // ratio 0.714: not a start
  REQUIRE(bsp::frame_order(2, 97, 140, 0.7) == 0);   // ratio 0.693
  REQUIRE(bsp::frame_order(kUnknown, 100, 100, 0.7) == kUnknown);
}

TEST_CASE("Eq. 4.18: small, large or unknown against the start- and end-bit sizes") {
  REQUIRE(bsp::blink_state(30, 28, 90, 12) == 0);
  REQUIRE(bsp::blink_state(39.9, 28, 90, 12) == 0);
  REQUIRE(bsp::blink_state(40.1, 28, 90, 12) == kUnknown);
  REQUIRE(bsp::blink_state(85, 28, 90, 12) == 1);
  REQUIRE(bsp::blink_state(60, 28, 90, 12) == kUnknown);
  // References closer than 2 theta_I: the nearer wins.
  REQUIRE(bsp::blink_state(33, 28, 40, 12) == 0);
  REQUIRE(bsp::blink_state(36, 28, 40, 12) == 1);
  // No blink seen (a saturated or occluded spot): unknown.
  REQUIRE(bsp::blink_state(50, 50, 50, 12) == kUnknown);
}

TEST_CASE("Eq. 4.19-4.20: the blink states of one cycle decode to the row") {
  // 16 rows: row 3 = gray 0010, odd: inverted 1101.
  REQUIRE(bsp::decode_states({1, 1, 0, 1}, 16) == 3);
  REQUIRE(bsp::decode_states({0, 0, 0, 0}, 16) == 0);
  REQUIRE(bsp::decode_states({1, 1, 1, 0}, 16) == 1);
  REQUIRE(bsp::decode_states({0, 1, 1, 1}, 16) == 15);
  REQUIRE(bsp::decode_states({1, kUnknown, 0, 1}, 16) == kUnknown);
  // 12 rows: words of rows 12..15 are no row.
  REQUIRE(bsp::decode_states({0, 1, 1, 1}, 12) == kUnknown);
  for (int eta = 0; eta < 16; ++eta) {
    std::vector<int> s;
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<int>((blink_word(eta, 4) >> i) & 1u));
    REQUIRE(bsp::decode_states(s, 16) == eta);
  }
}

TEST_CASE("Eq. 4.21: IDs off the rising order along the column become unknown") {
  using V = std::vector<int>;
  REQUIRE(bsp::space_check(V{0, 1, 2, 3}, 1) == V{0, 1, 2, 3});
  // One wrong ID early does not wipe the column out (the literal running maximum would).
  REQUIRE(bsp::space_check(V{14, 1, 2, 3, 4}, 1) == V{kUnknown, 1, 2, 3, 4});
  REQUIRE(bsp::space_check(V{0, 1, 9, 3, 4}, 1) == V{0, 1, kUnknown, 3, 4});
  REQUIRE(bsp::space_check(V{0, kUnknown, 2, 2, 3}, 1)[1] == kUnknown);
  const V dup = bsp::space_check(V{0, 2, 2, 3}, 1);
  REQUIRE((dup[1] == kUnknown) != (dup[2] == kUnknown));  // equal IDs: only one survives
  // Falling order (camera upside down relative to the projector rows).
  REQUIRE(bsp::space_check(V{5, 4, 9, 2}, -1) == V{5, 4, kUnknown, 2});
}

TEST_CASE("Eq. 4.22: unknown IDs take the neighbour's + 1, or the next one's - 1") {
  using V = std::vector<int>;
  REQUIRE(bsp::interpolate(V{3, kUnknown, 5}, 1, 16) == V{3, 4, 5});
  REQUIRE(bsp::interpolate(V{kUnknown, 7, 8}, 1, 16) == V{6, 7, 8});
  REQUIRE(bsp::interpolate(V{3, kUnknown, kUnknown, 8}, 1, 16) == V{3, 4, 7, 8});
  // No room between the neighbours: stays unknown (a ghost between two rows).
  REQUIRE(bsp::interpolate(V{3, kUnknown, 4}, 1, 16) == V{3, kUnknown, 4});
  // Off the grid: stays unknown.
  REQUIRE(bsp::interpolate(V{15, kUnknown}, 1, 16) == V{15, kUnknown});
  REQUIRE(bsp::interpolate(V{kUnknown, 0}, 1, 16) == V{kUnknown, 0});
  REQUIRE(bsp::interpolate(V{kUnknown, kUnknown}, 1, 16) == V{kUnknown, kUnknown});
  REQUIRE(bsp::interpolate(V{4, kUnknown}, -1, 16) == V{4, 3});
}

TEST_CASE("Eq. 4.23: the mode of the known IDs, ties prefer the given value") {
  REQUIRE(bsp::mode({3, 3, 4, kUnknown, kUnknown, kUnknown}) == 3);
  REQUIRE(bsp::mode({kUnknown, kUnknown}) == kUnknown);
  REQUIRE(bsp::mode({5, 4}) == 4);
  REQUIRE(bsp::mode({5, 4}, 5) == 5);
}

namespace {

// One column of spots, IDs-only pipeline: X = 100 + 40 xi, rows 30 px apart from Y = 50.
HostConfig column_config(int rows, int k_p, int k_f) {
  HostConfig c;
  c.pattern.spots_x = 2;
  c.pattern.spots_y = rows;
  c.tracking.column_x0 = 100;
  c.tracking.column_pitch = 40;
  c.tracking.row_order = 1;
  c.tracking.k_p = k_p;
  c.tracking.k_f = k_f;
  return c;
}

std::vector<Spot> frame_spots(const HostConfig& c, int k, double dy = 0) {
  std::vector<Spot> s;
  const int q = pattern_count(c.pattern);
  for (int eta = 0; eta < c.pattern.spots_y; ++eta)
    for (int xi = 0; xi < c.pattern.spots_x; ++xi)
      s.push_back({100.0 + 40 * xi, 50.0 + 30 * eta + dy,
                   blink_state(c.pattern, k % q, eta) ? 90.0 : 28.0});
  return s;
}

}  // namespace

TEST_CASE("Reconstructor: tau found at the first end->start transition, IDs after one cycle") {
  const HostConfig c = column_config(8, 0, 0);  // Q = 5, causal
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 20; ++k)
    rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
  REQUIRE(out.size() == 20);
  // Frame 0 is a start bit but there is no previous frame; frame 5 is the first start seen.
  for (int k = 0; k < 5; ++k) REQUIRE(out[k].tau == -1);
  for (int k = 5; k < 20; ++k) REQUIRE(out[k].tau == k % 5);
  // The sizes at the start bit (5) and the end bit before it (4, picked up when τ is found)
  // classify frames 6-8; all three ID bits are known from frame 8 on.
  for (int k = 0; k < 8; ++k) REQUIRE(out[k].identified_count() == 0);
  for (int k = 8; k < 20; ++k) {
    INFO("frame " << k);
    REQUIRE(out[k].identified_count() == 16);
    for (const SpotResult& s : out[k].spots) {
      REQUIRE(s.eta == static_cast<int>((s.y_c - 50) / 30 + 0.5));
      REQUIRE(s.xi == static_cast<int>((s.x_c - 100) / 40 + 0.5));
    }
  }
}

TEST_CASE("Reconstructor: K_f future frames delay each frame by exactly K_f frames") {
  const HostConfig c = column_config(8, 4, 3);
  Reconstructor rec(c);
  REQUIRE(rec.latency_frames() == 3);
  std::vector<FrameResult> out;
  for (int k = 0; k < 10; ++k) {
    rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
    REQUIRE(out.size() == static_cast<std::size_t>(std::max(0, k - 2)));
  }
  rec.flush(out);
  REQUIRE(out.size() == 10);
  for (std::size_t i = 0; i < out.size(); ++i) REQUIRE(out[i].frame_index == i);
}

TEST_CASE("Reconstructor: spot lists in any order give the same IDs (Eq. 4.14 sorts)") {
  const HostConfig c = column_config(16, 3, 0);
  Reconstructor a(c), b(c);
  std::vector<FrameResult> oa, ob;
  for (int k = 0; k < 30; ++k) {
    auto s = frame_spots(c, k);
    a.push_spots(static_cast<std::uint32_t>(k), s, true, oa);
    std::reverse(s.begin(), s.end());
    b.push_spots(static_cast<std::uint32_t>(k), s, true, ob);
  }
  REQUIRE(oa.size() == ob.size());
  for (std::size_t f = 0; f < oa.size(); ++f) {
    const auto& sa = oa[f].spots;
    const auto& sb = ob[f].spots;
    for (std::size_t i = 0; i < sa.size(); ++i) REQUIRE(sa[i].eta == sb[sb.size() - 1 - i].eta);
  }
  REQUIRE(oa.back().identified_count() == 32);
}

TEST_CASE(
    "Reconstructor: a spot moving along its column keeps its ID, a jump beyond theta_G "
    "loses it for a cycle") {
  HostConfig c = column_config(4, 0, 0);  // Q = 4
  c.tracking.predict_motion = false;
  c.tracking.theta_g = 15;
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  double dy = 0;
  for (int k = 0; k < 24; ++k) {
    dy += 1.0;  // slow drift along Y
    rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k, dy), true, out);
  }
  REQUIRE(out.back().identified_count() == 8);
  dy += 15;  // a jump of theta_G, to the middle of two rows: no track matches, all restart
  rec.push_spots(24, frame_spots(c, 24, dy), true, out);
  REQUIRE(out.back().identified_count() == 0);
}

TEST_CASE("Reconstructor: a dropped frame keeps tau in step with the projector") {
  const HostConfig c = column_config(8, 2, 0);
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 40; ++k) {
    if (k == 17) continue;  // frame 17 never arrives
    rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
  }
  REQUIRE(rec.stats().dropped_frames == 1);
  for (const FrameResult& f : out)
    if (f.frame_index >= 5) REQUIRE(f.tau == static_cast<int>(f.frame_index % 5));
  REQUIRE(out.back().identified_count() == 16);
}

TEST_CASE("Reconstructor: two regions claiming one ID both lose it") {
  const HostConfig c = column_config(4, 0, 0);
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 16; ++k)
    rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
  REQUIRE(out.back().identified_count() == 8);
  // A ghost right under spot (0, 1), inside the gap: interpolation alone would give it row 2.
  auto s = frame_spots(c, 16);
  s.push_back({100, 50 + 30 + 14, 28});
  rec.push_spots(16, s, true, out);
  const FrameResult& f = out.back();
  REQUIRE(f.spots.back().eta == -1);
  REQUIRE(f.identified_count() >= 7);
}

TEST_CASE("Reconstructor: regions outside every column and empty regions are never identified") {
  const HostConfig c = column_config(4, 0, 0);
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 16; ++k) {
    auto s = frame_spots(c, k);
    s.push_back({300, 60, 50});  // far right of every column
    s.push_back({100, 60, 0});   // m00 = 0
    rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
  }
  const FrameResult& f = out.back();
  REQUIRE(f.spots[f.spots.size() - 2].xi == -1);
  REQUIRE(f.spots.back().xi == -1);
  REQUIRE(f.identified_count() == 8);
}

TEST_CASE("Reconstructor needs columns and row order from somewhere") {
  HostConfig c;
  REQUIRE_THROWS_WITH(Reconstructor(c), Catch::Contains("column_pitch"));
  c.tracking.column_pitch = 24;
  REQUIRE_THROWS_WITH(Reconstructor(c), Catch::Contains("row_order"));
}

TEST_CASE("Reconstructor: a region of two merged spots loses its ID (docs/host.md T16)") {
  for (const double ratio : {1.3, 0.0}) {
    HostConfig c = column_config(6, 0, 0);
    c.tracking.max_size_ratio = ratio;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    for (int k = 0; k < 20; ++k)
      rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
    REQUIRE(out.back().identified_count() == 12);
    // Rows 2 and 3 of column 0 in one region: their summed size, centroid in between.
    auto s = frame_spots(c, 20);
    const Spot a = s[4], b = s[6];
    s.erase(s.begin() + 6);
    s[4] = {a.x, (a.y + b.y) / 2, a.size + b.size};
    rec.push_spots(20, s, true, out);
    INFO("max_size_ratio " << ratio);
    // Off (0), the merged region takes a row from its neighbours (Eq. 4.22): the fault.
    REQUIRE(out.back().spots[4].identified() == (ratio == 0.0));
  }
}

TEST_CASE(
    "Reconstructor: fragments at the end and start bits are not taken as reference "
    "sizes (docs/host.md T18)") {
  // Rows 1-6 of column 0 are cut by an edge in one end-bit and the next start-bit frame. Taken
  // as their tracks' reference sizes, those fragments left the tracks without blink states for
  // a cycle, and the middle rows, with no known neighbour to interpolate from, lost their IDs.
  for (const bool guard : {true, false}) {
    HostConfig c = column_config(8, 0, 0);  // Q = 5, causal, K_p = 0: each frame on its own
    if (!guard) c.tracking.min_size_ratio = 0;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    for (int k = 0; k < 25; ++k) {
      auto s = frame_spots(c, k);
      // Frame 19: τ = Q - 1 (every spot large); frame 20: τ = 0 (every spot small).
      if (k == 19 || k == 20)
        for (int eta = 1; eta <= 6; ++eta)
          s[static_cast<std::size_t>(2 * eta)].size = k == 19 ? 30 : 8;
      rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
    }
    bool middle_identified = true;
    for (int k = 21; k < 25; ++k)
      middle_identified =
          middle_identified && out[static_cast<std::size_t>(k)].spots[6].identified();
    INFO("min_size_ratio " << c.tracking.min_size_ratio);
    REQUIRE(middle_identified == guard);
  }
}

TEST_CASE(
    "Reconstructor: a region off its track's prediction with a size of neither blink state "
    "loses its ID (docs/host.md T19)") {
  for (const double gate : {1.5, 0.0}) {
    HostConfig c = column_config(6, 0, 0);  // Q = 5
    c.tracking.shift_gate = gate;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    for (int k = 0; k < 22; ++k)
      rec.push_spots(static_cast<std::uint32_t>(k), frame_spots(c, k), true, out);
    // Frame 22 (τ = 2): row 2 of column 0 is large there. A passing edge hides part of it:
    // 3 px off (inside θ_J, so it continues its track) and m00 60, between 28 and 90 by more
    // than θ_I, yet neither a fragment (T14) nor a merged region (T16).
    auto s = frame_spots(c, 22);
    s[4].y += 3;
    s[4].size = 60;
    rec.push_spots(22, s, true, out);
    INFO("shift_gate " << gate);
    REQUIRE(out.back().spots[4].identified() == (gate == 0.0));
    REQUIRE(out.back().identified_count() == (gate == 0.0 ? 12u : 11u));
  }
}

TEST_CASE(
    "Reconstructor: a neighbour's spot on a track at a start-bit frame loses the track's ID "
    "(docs/host.md T17)") {
  // From frame 20 (τ = 0) on, row 2's spot of column 0 is hidden and what sits on row 3's track
  // blinks like row 2 (the neighbour's spot continued the track). At τ = 0 every spot is small,
  // so the region's own size cannot tell; the mode filter still says row 3. The next frames of
  // the cycle contradict row 3 in all three ID bits.
  for (const bool check : {true, false}) {
    HostConfig c = column_config(8, 18, 4);  // Q = 5; K_f = 4 = Q - 1: the cycle is seen
    c.tracking.check_cycle = check;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    const int q = pattern_count(c.pattern);
    for (int k = 0; k < 30; ++k) {
      auto s = frame_spots(c, k);
      if (k >= 20) {
        s[4].size = 0;  // row 2, column 0: hidden
        s[6].size = blink_state(c.pattern, k % q, 2) ? 90.0 : 28.0;
      }
      rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
    }
    const SpotResult& r = out[20].spots[6];
    INFO("check_cycle " << check);
    REQUIRE(out[20].tau == 0);
    if (check)
      REQUIRE_FALSE(r.identified());
    else
      REQUIRE(r.eta == 3);  // the fault: row 2's spot reported as row 3
  }
}

TEST_CASE(
    "Reconstructor: candidate tracks are matched in the order of their predicted Y, not their "
    "last Y (docs/host.md T15)") {
  // Row 2 of column 0 moves 6 px per frame for two frames (velocity 6 px/frame) and is then
  // hidden; its track, still a candidate (max_track_gap 14), predicts 206 px after 14 frames:
  // past rows 3 (140), 4 (170) and 5 (200), although its last Y (122) is above them. Walked in
  // the order of the last Y, the search stopped at it and row 3's spot, farther than θ_G from
  // every other candidate it looked at, started a new track and took row 2 from its upper
  // neighbour by Eq. 4.22.
  HostConfig c = column_config(6, 0, 0);  // Q = 5, causal
  c.tracking.velocity_gain = 1.0;
  c.tracking.max_track_gap = 14;
  c.tracking.interpolate_from_modes = false;  // Eq. 4.22 from this frame's IDs only
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 36; ++k) {
    auto s = frame_spots(c, k);
    if (k == 20 || k == 21) s[4].y += 6.0 * (k - 19);
    if (k >= 22) s[4].size = 0;  // hidden from frame 22 on
    rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
  }
  REQUIRE(out[19].spots[6].eta == 3);
  // Frame 35: row 2's track predicts 122 + 14 · 6 = 206.
  for (int k = 22; k < 36; ++k) {
    INFO("frame " << k);
    REQUIRE(out[static_cast<std::size_t>(k)].spots[6].eta == 3);
  }
}

namespace {

// Column 0 shows row 2's spot only (frames 0-23); at frame 20 `intruder` takes its place. With
// the rule under test on (`rule_on`) the intruder loses the ID and continues no track, so the
// spot keeps its track and its ID in frames 21-23; with it off the intruder drags the track away
// and the spot, a new track, has no ID for a cycle.
void require_track_kept_from(const HostConfig& c, const Spot& intruder, bool rule_on) {
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  for (int k = 0; k < 24; ++k) {
    auto s = frame_spots(c, k);
    for (Spot& p : s) p.cell_rows = p.size > 50 ? 3 : 2;  // a whole spot: 2-3 cell rows
    for (int eta = 0; eta < 6; ++eta)
      if (eta != 2) s[static_cast<std::size_t>(2 * eta)].size = 0;
    if (k == 20) s[4] = intruder;
    rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
  }
  REQUIRE(out[19].spots[4].eta == 2);
  if (rule_on) REQUIRE_FALSE(out[20].spots[4].identified());
  for (int k = 21; k < 24; ++k) {
    INFO("frame " << k);
    REQUIRE(out[static_cast<std::size_t>(k)].spots[4].identified() == rule_on);
  }
}

}  // namespace

TEST_CASE(
    "Reconstructor: a merged region continues no track, so it cannot pull the track off its "
    "spot (docs/host.md T16)") {
  // Column 0 shows row 2's spot only (no neighbour to interpolate from: its ID is its track's).
  // Frame 20: it is joined to a cut neighbour, one region (size 130 > 1.3 × 90) 6 px below it
  // (inside θ_J). Continuing the track, that region moved it to 116 with a velocity of 3 px per
  // frame; at frame 21 the spot, back at 110, was 9 px off the prediction, beyond θ_J: it
  // started a new track and had no ID for a cycle. Kept off the track, the merged region leaves
  // it to the spot.
  for (const double ratio : {1.3, 0.0}) {
    HostConfig c = column_config(6, 18, 0);  // Q = 5, causal, K_p = 18
    c.tracking.max_size_ratio = ratio;
    INFO("max_size_ratio " << ratio);
    require_track_kept_from(c, {100, 116, 130}, ratio > 0);
  }
}

TEST_CASE(
    "Reconstructor: a region taller than max_cell_rows cell rows loses its ID "
    "(docs/host.md T20)") {
  for (const int rows : {4, 0}) {
    HostConfig c = column_config(6, 0, 0);
    c.tracking.max_cell_rows = rows;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    for (int k = 0; k < 20; ++k) {
      auto s = frame_spots(c, k);
      for (Spot& p : s) p.cell_rows = p.size > 50 ? 3 : 2;  // one spot: 2-3 cell rows
      rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
    }
    REQUIRE(out.back().identified_count() == 12);
    // Row 2 of column 0 cut by a depth edge, its two parts joined: 5 cell rows, one spot's size,
    // centroid 2 px off (inside θ_J and shift_gate), so no size or shift test sees it.
    auto s = frame_spots(c, 20);
    for (Spot& p : s) p.cell_rows = p.size > 50 ? 3 : 2;
    s[4].cell_rows = 5;
    s[4].y += 1.0;
    rec.push_spots(20, s, true, out);
    INFO("max_cell_rows " << rows);
    REQUIRE(out.back().spots[4].identified() == (rows == 0));
    REQUIRE(out.back().identified_count() == (rows == 0 ? 12u : 11u));
  }
}

TEST_CASE(
    "Reconstructor: T20's limit grows with the spots: where whole spots span 5-6 cell rows a "
    "6-row region keeps its ID and a 9-row one loses it, and nothing is tall before the first "
    "end-bit frame (docs/host.md T20)") {
  HostConfig c = column_config(6, 0, 0);  // max_cell_rows 4 (the default)
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  auto big = [](std::vector<Spot>& s) {
    for (Spot& p : s) p.cell_rows = p.size > 50 ? 6 : 5;  // larger spots: 5-6 cell rows
  };
  for (int k = 0; k < 20; ++k) {
    auto s = frame_spots(c, k);
    big(s);
    rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
  }
  // With the fixed limit of 4 every region would have lost its ID and no track would have
  // formed; with the spots' own height (median large 6 rows: limit 7) all are identified.
  REQUIRE(out.back().identified_count() == 12);
  for (const int rows : {6, 9}) {
    auto s = frame_spots(c, 20 + (rows == 9 ? 1 : 0));
    big(s);
    s[4].cell_rows = rows;
    rec.push_spots(static_cast<std::uint32_t>(20 + (rows == 9 ? 1 : 0)), s, true, out);
    INFO("region of " << rows << " cell rows");
    REQUIRE(out.back().spots[4].identified() == (rows == 6));
  }
}

TEST_CASE(
    "Reconstructor: a region taller than max_cell_rows continues no track, so it cannot pull "
    "the track off its spot (docs/host.md T20)") {
  // As the T16 case, with a region of one spot's size that is 5 cell rows tall.
  for (const int rows : {4, 0}) {
    HostConfig c = column_config(6, 18, 0);
    c.tracking.max_cell_rows = rows;
    INFO("max_cell_rows " << rows);
    const double size = frame_spots(c, 20)[4].size;
    require_track_kept_from(c, {100, 116, size, 5}, rows > 0);
  }
}

TEST_CASE(
    "Reconstructor: Eq. 4.22 takes the neighbours' mode-filtered IDs as anchors where their "
    "own frame decoded none (docs/host.md T21)") {
  // Frame 20: rows 1-5 of column 0 jump 12 px (beyond θ_J: a depth edge) and start new tracks
  // without blink words. Row 1 takes its ID from row 0 (Eq. 4.22); with T21 row 2 takes it from
  // row 1's mode one frame later, row 3 the frame after, and so on, a row per frame. Without
  // it rows 2-5 have no anchor until their own blink words are complete (a cycle or two).
  for (const bool modes : {true, false}) {
    HostConfig c = column_config(6, 18, 0);  // Q = 5, causal, K_p = 18
    c.tracking.interpolate_from_modes = modes;
    Reconstructor rec(c);
    std::vector<FrameResult> out;
    for (int k = 0; k < 24; ++k) {
      auto s = frame_spots(c, k);
      if (k >= 20)
        for (int eta = 1; eta < 6; ++eta) s[static_cast<std::size_t>(2 * eta)].y += 12;
      rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
    }
    INFO("interpolate_from_modes " << modes);
    REQUIRE(out[20].spots[2].eta == 1);
    for (int k = 21; k < 24; ++k) {
      const FrameResult& f = out[static_cast<std::size_t>(k)];
      INFO("frame " << k);
      for (int eta = 0; eta < 6; ++eta) {
        const SpotResult& r = f.spots[static_cast<std::size_t>(2 * eta)];
        // Never a wrong row.
        REQUIRE((r.eta == eta || r.eta == -1));
        if (modes && eta <= 1 + (k - 20)) REQUIRE(r.eta == eta);
      }
      if (!modes) REQUIRE(f.spots[6].eta == -1);  // row 3: no anchor yet
    }
  }
}

TEST_CASE(
    "Reconstructor: a region off the epipolar line of the spot its ID names loses its ID "
    "(docs/host.md T22)") {
  // The synthetic rig (thesis geometry, lens distortion): every spot exactly on its epipolar
  // line. In frame 24 one spot's centroid is 6 px off along X (inside θ_D; tracking uses Y only),
  // its size and Y unchanged, so every tracker test passes it and only the residual tells.
  for (const double limit : {1.2, 0.0}) {
    const synth::Rig rig = synth::make_rig();
    HostConfig c = synth::config_for(rig);
    c.tracking.k_f = 0;
    c.tracking.max_id_residual = limit;
    Reconstructor rec(c, rig.calib);
    synth::Generator gen(rig, synth::Motion{}, synth::Faults{});
    std::vector<FrameResult> out;
    std::size_t moved = 0;
    for (int k = 0; k <= 24; ++k) {
      synth::Frame f = gen.frame(k);
      if (k == 24) {
        for (moved = 0; moved < f.truth.size(); ++moved)
          if (f.truth[moved].xi == 7 && f.truth[moved].eta == 7) break;
        REQUIRE(moved < f.spots.size());
        f.spots[moved].x += 6.0;
      }
      rec.push_spots(f.index, f.spots, true, out);
    }
    INFO("max_id_residual " << limit);
    const FrameResult& f = out.back();
    REQUIRE(f.spots.size() == 256);
    for (std::size_t i = 0; i < f.spots.size(); ++i) {
      if (i == moved) continue;
      REQUIRE(f.spots[i].has_point);
      REQUIRE(f.spots[i].residual < 0.1);  // whole spots: on their epipolar lines
    }
    const SpotResult& r = f.spots[moved];
    INFO("residual " << r.residual);
    if (limit > 0) {
      REQUIRE_FALSE(r.identified());
      REQUIRE_FALSE(r.has_point);
      REQUIRE(f.identified_count() == 255);
    } else {
      // Without T22 it keeps its ID, with a residual above the limit.
      REQUIRE(r.eta == 7);
      REQUIRE(r.has_point);
      REQUIRE(r.residual > 1.2);
    }
  }
}

TEST_CASE("spot_from_region: centroid, size and the cell rows its bounding box spans (T20)") {
  blinkspot::Region g;
  g.m00 = 4;
  g.m10 = 4 * 101;
  g.m01 = 4 * 57;
  g.cell_x0 = 24;
  g.cell_x1 = 26;
  g.cell_y0 = 13;
  g.cell_y1 = 17;
  const Spot s = spot_from_region(g);
  REQUIRE(s.x == 101.0);
  REQUIRE(s.y == 57.0);
  REQUIRE(s.size == 4.0);
  REQUIRE(s.cell_rows == 5);
}
