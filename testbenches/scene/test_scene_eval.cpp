// End to end on short sequences: render -> fast pipeline -> host / baselines -> 3D points,
// scored against the renderer's ground truth, with the accuracy thresholds of the issue.
#include <catch2/catch.hpp>

#include "blinkspot/engine.hpp"
#include "blinkspot/scene/evaluate.hpp"

using namespace blinkspot::scene;

namespace {

EvalResult run(const std::string& scene, const std::string& method, int frames, double speed = 0) {
  EvalOptions opt;
  opt.frames = frames;
  opt.progress = false;
  return evaluate_one(
      builtin_scene(scene), method, speed, [] { return blinkspot::make_fast_engine(); }, opt);
}

}  // namespace

TEST_CASE("BSP on the static cuboid: every visible spot identified, sub-0.3 mm RMS") {
  const EvalResult r = run("cuboid", "bsp", 30);
  REQUIRE(r.points > 0);
  CHECK(r.inaccurate_pct == 0.0);
  CHECK(r.rms_mm <= 0.3);
  CHECK(r.identified_pct >= 99.0);
  CHECK(r.wrong_id_pct == 0.0);
  // The measured top of the cuboid: 15.6 mm to within the digitisation error (seed Fig. 4.9).
  CHECK(std::abs(r.mean_top_mm - 15.6) < 0.3);
}

TEST_CASE("MSP is exact when every spot is observable and fails on the oblique cuboid") {
  const EvalResult a = run("cuboid", "msp", 4);
  CHECK(a.inaccurate_pct == 0.0);
  CHECK(a.rms_mm <= 0.3);
  const EvalResult b = run("cuboid_oblique", "msp", 4);
  // Seed Fig. 4.10/4.14: misidentified spots around the edges, over 10 % of the points.
  CHECK(b.inaccurate_pct > 5.0);
  CHECK(b.wrong_id_pct > 5.0);
}

TEST_CASE("GS decodes the static cuboid and degrades once the module moves") {
  const EvalResult still = run("cuboid", "gs", 10);
  REQUIRE(still.points > 100000);
  CHECK(still.inaccurate_pct < 0.5);
  const EvalResult moving = run("cuboid_moving", "gs", 20, 1.0);
  CHECK(moving.inaccurate_pct > still.inaccurate_pct + 0.5);
}

TEST_CASE(
    "BSP on the static oblique cuboid: no inaccurate point, sub-0.3 mm RMS, >= 99 % "
    "identified (edge fragments and merged spots withdrawn, docs/host.md T14, T16, T18)") {
  const EvalResult r = run("cuboid_oblique", "bsp", 30);
  REQUIRE(r.points > 0);
  CHECK(r.inaccurate_pct == 0.0);
  CHECK(r.rms_mm <= 0.3);
  CHECK(r.identified_pct >= 99.0);
  CHECK(r.wrong_id_pct == 0.0);
}

TEST_CASE("BSP on the moving oblique cuboid stays mostly correct at 0.6 m/s") {
  const EvalResult r = run("cuboid_moving", "bsp", 60, 0.6);
  REQUIRE(r.points > 0);
  // Regression bounds on the current chain, about twice the measured 0.14 % inaccurate,
  // 99.2 % identified and 0.10 % wrong IDs (docs/results/accuracy.md discusses the gap to the
  // issue's 0 % targets; before docs/host.md T15-T19: 0.33 %, 96.1 % and 0.25 %).
  CHECK(r.inaccurate_pct < 0.3);
  CHECK(r.identified_pct > 98.5);
  CHECK(r.wrong_id_pct < 0.2);
}

TEST_CASE("the cycle model engine gives the fast path's results in the harness") {
  EvalOptions opt;
  opt.frames = 2;
  opt.progress = false;
  const Scene s = builtin_scene("cuboid_oblique");
  const EvalResult fast = evaluate_one(
      s, "msp", 0, [] { return blinkspot::make_fast_engine(); }, opt);
  const EvalResult model = evaluate_one(
      s, "msp", 0, [] { return blinkspot::make_model_engine(2048, 2048, 2048); }, opt);
  CHECK(model.engine == "model");
  CHECK(model.points == fast.points);
  CHECK(model.inaccurate_pct == fast.inaccurate_pct);
  CHECK(model.rms_mm == fast.rms_mm);
}

TEST_CASE("eval JSON carries the fields of the issue's contract") {
  EvalResult r;
  r.method = "bsp";
  r.speed_mps = 0.6;
  const std::string j = results_json({r, r});
  for (const char* key :
       {"\"method\": \"bsp\"", "\"speed_mps\": 0.6", "\"points\":", "\"inaccurate_pct\":",
        "\"rms_mm\":", "\"identified_pct\":", "\"wrong_id_pct\":"})
    CHECK(j.find(key) != std::string::npos);
  CHECK(j.front() == '[');
  CHECK(j.find("},\n") != std::string::npos);
}
