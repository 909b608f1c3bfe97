// Round trips: generated patterns -> synthetic spot lists with known IDs, motion along the
// columns and faults -> decoded IDs and 3D points; identification and wrong-ID rates asserted.
#include <catch2/catch.hpp>
#include <cstdio>

#include "synthetic.hpp"

using namespace synth;

namespace {

void print(const char* name, Score& s) {
  std::printf(
      "%-40s identified %.4f wrong %.5f (of %zu spots, %zu IDs; wrong: %zu strays, %zu split "
      "halves) median error %.3f mm\n",
      name, s.identification_rate(), s.wrong_rate(), s.true_spots, s.identified, s.wrong_stray,
      s.wrong_split, s.median_error());
}

// A surface sweeping along the columns, for the tests that compare two trackers frame by frame.
Motion sweep() {
  Motion m;
  m.amplitude = 15.0;
  m.period = 150.0;
  return m;
}

// Faults that vary the region count, the sizes and the identified share from frame to frame
// (missing spots, split halves, strays, jitter), so that the compared paths meet frames of every
// length and records with and without points and IDs.
Faults varied_faults() {
  Faults f;
  f.missing = 0.05;
  f.split = 0.02;
  f.strays = 3.0;
  f.size_jitter = 4.0;
  f.xy_jitter = 0.3;
  return f;
}

// Two trackers' results for the same frames, record for record and field for field; counts
// the frames and the records with a point.
void require_same_results(const std::vector<FrameResult>& a, const std::vector<FrameResult>& b,
                          std::size_t& frames, std::size_t& points) {
  REQUIRE(a.size() == b.size());
  for (std::size_t j = 0; j < a.size(); ++j) {
    const FrameResult& x = a[j];
    const FrameResult& y = b[j];
    INFO("frame " << x.frame_index);
    REQUIRE(x.frame_index == y.frame_index);
    REQUIRE(x.tau == y.tau);
    REQUIRE(x.complete == y.complete);
    REQUIRE(x.spots.size() == y.spots.size());
    for (std::size_t i = 0; i < x.spots.size(); ++i) {
      const SpotResult& p = x.spots[i];
      const SpotResult& q = y.spots[i];
      REQUIRE(p.region == q.region);
      REQUIRE(p.x_c == q.x_c);
      REQUIRE(p.y_c == q.y_c);
      REQUIRE(p.size == q.size);
      REQUIRE(p.xi == q.xi);
      REQUIRE(p.eta == q.eta);
      REQUIRE(p.has_point == q.has_point);
      REQUIRE(p.point == q.point);
      REQUIRE(p.residual == q.residual);
      points += p.has_point ? 1 : 0;
    }
    ++frames;
  }
}

}  // namespace

TEST_CASE("clean static scene: every spot identified, no wrong ID, points exact") {
  const Rig rig = make_rig();
  HostConfig cfg = config_for(rig);
  cfg.tracking.undistort_grid = 0;  // iterate to convergence: exact
  Score s = run(rig, cfg, Motion{}, Faults{}, 200, 60, false);
  print("clean static, exact undistortion", s);
  REQUIRE(s.identification_rate() == 1.0);
  REQUIRE(s.wrong == 0);
  REQUIRE(s.median_error() < 1e-6);
  // The default undistortion table costs less than a micrometre.
  Score t = run(rig, config_for(rig), Motion{}, Faults{}, 200, 60, false);
  print("clean static, undistortion table", t);
  REQUIRE(t.identification_rate() == 1.0);
  REQUIRE(t.median_error() < 1e-3);
}

TEST_CASE("surface moving along the columns, through records: all identified, no wrong ID") {
  const Rig rig = make_rig();
  Motion m;
  m.amplitude = 15.0;  // mm: the spots travel about +-11 px along their columns
  m.period = 120.0;
  Score s = run(rig, config_for(rig), m, Faults{}, 600, 60, true);
  print("moving, records", s);
  REQUIRE(s.identification_rate() > 0.999);
  REQUIRE(s.wrong == 0);
  REQUIRE(s.median_error() < 0.01);
}

TEST_CASE("all faults at once: identification above 95 %, wrong IDs below 0.5 %") {
  const Rig rig = make_rig();
  Motion m;
  m.amplitude = 15.0;
  m.period = 150.0;
  Faults f;
  f.missing = 0.02;
  f.split = 0.01;
  f.strays = 2.0;
  f.size_jitter = 4.0;
  f.xy_jitter = 0.3;
  f.occ_xi0 = 3;
  f.occ_xi1 = 6;
  f.occ_eta0 = 5;
  f.occ_eta1 = 9;
  f.occ_k0 = 200;
  f.occ_k1 = 260;
  f.dropped_frames = {123, 321, 322, 555};
  HostConfig cfg = config_for(rig);
  Score s = run(rig, cfg, m, f, 800, 60, true);
  print("all faults", s);
  cfg.tracking.undistort_grid = 0;
  Score e = run(rig, cfg, m, f, 800, 60, true);
  print("all faults, exact undistortion", e);
  CHECK(s.identification_rate() > 0.95);
  CHECK(s.wrong_rate() < 0.005);
  CHECK(s.median_error() < 0.5);
}

namespace {

// One column of 8 rows 26 px apart (Q = 5), as spot lists: the spot of row 3 crosses a depth
// edge at frame 40 and jumps 12.5 px along the column (about half the row pitch, toward row
// 4), the thesis-geometry case of a 15.6 mm step. Optionally row 4 is hidden behind the edge
// meanwhile (its track is free to be taken) and a fragment of row 3 stays behind for one frame
// (it takes row 3's track).
struct EdgeJump {
  bool hide_neighbour = false;
  bool fragment = false;
  bool old_tracker = false;  // θ_J, blink-state and size checks off: the tracker before T12-T14
};

// Returns the wrong IDs; with the current tracker, requires the jumped spot's ID throughout.
std::size_t edge_jump(const EdgeJump& e) {
  HostConfig c;
  c.pattern.spots_x = 1;
  c.pattern.spots_y = 8;
  c.tracking.column_x0 = 100;
  c.tracking.column_pitch = 40;
  c.tracking.row_order = 1;
  if (e.old_tracker) {
    c.tracking.theta_j = 0;
    c.tracking.check_blink_state = 0;
    c.tracking.min_size_ratio = 0;
  }
  const int q = pattern_count(c.pattern);
  constexpr int kJump = 40, kFrames = 120;
  constexpr double kPitch = 26, kStep = 12.5;
  Reconstructor rec(c);
  std::vector<FrameResult> out;
  std::vector<std::vector<int>> truth;  // row of each spot, per frame
  for (int k = 0; k < kFrames; ++k) {
    std::vector<Spot> s;
    std::vector<int> rows;
    for (int eta = 0; eta < c.pattern.spots_y; ++eta) {
      const double size = blink_state(c.pattern, k % q, eta) ? 90.0 : 28.0;
      double y = 50 + kPitch * eta;
      if (eta == 3 && k >= kJump) y += kStep;
      if (eta == 4 && e.hide_neighbour && k >= kJump && k < kJump + 20) continue;
      if (eta == 3 && e.fragment && k == kJump) {
        s.push_back({100.0, 50 + kPitch * eta - 1.0, 10.0});
        rows.push_back(3);
      }
      s.push_back({100.0, y, size});
      rows.push_back(eta);
    }
    rec.push_spots(static_cast<std::uint32_t>(k), s, true, out);
    truth.push_back(rows);
  }
  rec.flush(out);
  REQUIRE(out.size() == static_cast<std::size_t>(kFrames));
  std::size_t wrong = 0;
  for (int k = 0; k < kFrames; ++k) {
    const FrameResult& f = out[static_cast<std::size_t>(k)];
    for (std::size_t i = 0; i < f.spots.size(); ++i) {
      const SpotResult& r = f.spots[i];
      const int row = truth[static_cast<std::size_t>(k)][i];
      if (r.identified() && r.eta != row) ++wrong;
      // The jumped spot keeps its ID in every frame once its row was known.
      if (!e.old_tracker && row == 3 && k >= 2 * q && r.size > 20) {
        INFO("frame " << k << " y " << r.y_c);
        REQUIRE(r.eta == 3);
      }
    }
  }
  return wrong;
}

}  // namespace

TEST_CASE("a spot jumping half a row pitch at a depth edge keeps its ID (docs/host.md T12)") {
  SECTION("neighbour visible") { REQUIRE(edge_jump({false, false}) == 0); }
  SECTION("neighbour hidden behind the edge") { REQUIRE(edge_jump({true, false}) == 0); }
  SECTION("neighbour hidden, fragment left behind") { REQUIRE(edge_jump({true, true}) == 0); }
  SECTION("the case reproduces the fault of the tracker before T12-T14") {
    const std::size_t wrong = edge_jump({true, true, true});
    std::printf("edge jump, old tracker: %zu wrong IDs\n", wrong);
    REQUIRE(wrong > 0);
  }
}

TEST_CASE(
    "recycle: results handed back and reused give every frame the same records as fresh "
    "ones, with no stale point, ID or region left from an earlier frame") {
  const Rig rig = make_rig();
  // Faults that vary the region count and the identified share from frame to frame, so that a
  // reused array is longer or shorter than the frame and its old records had points and IDs
  // where the new ones have none; an occluded block empties a stretch of records.
  Faults f = varied_faults();
  f.occ_xi0 = 2;
  f.occ_xi1 = 9;
  f.occ_eta0 = 0;
  f.occ_eta1 = 12;
  f.occ_k0 = 100;
  f.occ_k1 = 140;
  Generator gen(rig, sweep(), f, 3);
  const HostConfig cfg = config_for(rig);
  Reconstructor fresh(cfg, rig.calib), reused(cfg, rig.calib);
  std::vector<FrameResult> a, b;
  std::size_t frames = 0, points = 0;
  auto same = [&]() {
    require_same_results(a, b, frames, points);
    a.clear();
    reused.recycle(b);
    REQUIRE(b.empty());
  };
  for (int k = 0; k < 400; ++k) {
    const blinkspot::Record r = Generator::to_record(gen.frame(k), rig.calib.camera_size.width);
    fresh.push(r, a);
    reused.push(r, b);
    same();
  }
  fresh.flush(a);
  reused.flush(b);
  same();
  REQUIRE(frames == 400);
  REQUIRE(points > 50000);
}

TEST_CASE(
    "a record and its regions as a spot list give every frame the same results: the median "
    "sizes of T14 on the records' integer sizes and on the spot lists' doubles agree") {
  const Rig rig = make_rig();
  // Faults that spread the sizes (split halves, strays, jitter) and empty some frames' columns.
  Generator gen(rig, sweep(), varied_faults(), 8);
  const HostConfig cfg = config_for(rig);
  Reconstructor from_records(cfg, rig.calib), from_spots(cfg, rig.calib);
  std::vector<FrameResult> a, b;
  std::size_t frames = 0, points = 0;
  auto same = [&]() {
    require_same_results(a, b, frames, points);
    a.clear();
    b.clear();
  };
  for (int k = 0; k < 300; ++k) {
    const blinkspot::Record r = Generator::to_record(gen.frame(k), rig.calib.camera_size.width);
    std::vector<Spot> spots;
    for (const blinkspot::Region& region : r.regions) spots.push_back(spot_from_region(region));
    from_records.push(r, a);
    from_spots.push_spots(r.frame_index, spots, r.complete(), b);
    same();
  }
  from_records.flush(a);
  from_spots.flush(b);
  same();
  REQUIRE(frames == 300);
  REQUIRE(from_records.stats().inconsistent_ids == from_spots.stats().inconsistent_ids);
  REQUIRE(from_records.stats().identified == from_spots.stats().identified);
  REQUIRE(from_records.stats().identified > 30000);
  REQUIRE(points > 30000);
}
