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
