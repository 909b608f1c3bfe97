// The host configuration file (docs/interfaces.md 4.5) and the output files (point CSV of
// section 4.3, PLY).
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output.hpp"

using namespace blinkspot::host;

namespace {

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("config: defaults are the thesis's parameters (seed section 4.3.1)") {
  const HostConfig c;
  REQUIRE(c.theta_l == 1);
  REQUIRE(c.pattern.w_large == 4);
  REQUIRE(c.pattern.w_small == 2);
  REQUIRE(c.pattern.interval_x == 7);
  REQUIRE(c.pattern.interval_y == 26);
  REQUIRE(c.tracking.theta_s == 0.7);
  REQUIRE(c.tracking.theta_d == 15);
  REQUIRE(c.tracking.theta_g == 15);
  REQUIRE(c.theta_b == 50);
  REQUIRE(c.tracking.theta_i == 12);
  REQUIRE(c.tracking.k_f == 18);
  REQUIRE(c.tracking.k_p == 18);
  REQUIRE(c.pattern.projector_width == 608);
  REQUIRE(c.pattern.projector_height == 684);
  REQUIRE_NOTHROW(validate(c));
}

TEST_CASE("config: YAML and JSON files set the keys they name and keep the other defaults") {
  write_text("cfg_tmp.yaml",
             "%YAML:1.0\n---\npattern:\n  spots_x: 32\n  first_x: 20\ntracking:\n  k_f: 0\n"
             "  theta_i: 9.5\n  predict_motion: false\noutput:\n  ply: per-frame\n"
             "pipeline:\n  theta_b: 60\n");
  const HostConfig y = load_config("cfg_tmp.yaml");
  REQUIRE(y.pattern.spots_x == 32);
  REQUIRE(y.pattern.first_x == 20);
  REQUIRE_FALSE(y.pattern.first_y.has_value());
  REQUIRE(y.tracking.k_f == 0);
  REQUIRE(y.tracking.k_p == 18);
  REQUIRE(y.tracking.theta_i == 9.5);
  REQUIRE_FALSE(y.tracking.predict_motion);
  REQUIRE(y.output.ply == "per-frame");
  REQUIRE(y.theta_b == 60);
  write_text("cfg_tmp.json",
             R"({"tracking": {"k_p": 5, "column_pitch": 23.9}, "output": {"overlay": 1}})");
  const HostConfig j = load_config("cfg_tmp.json");
  REQUIRE(j.tracking.k_p == 5);
  REQUIRE(j.tracking.column_pitch == 23.9);
  REQUIRE(j.output.overlay);
  std::remove("cfg_tmp.yaml");
  std::remove("cfg_tmp.json");
}

TEST_CASE("config: save then load gives the same configuration") {
  HostConfig c;
  c.pattern.spots_y = 12;
  c.pattern.first_y = 30;
  c.tracking.row_order = -1;
  c.tracking.k_f = 3;
  c.tracking.max_cell_rows = 6;
  c.tracking.interpolate_from_modes = false;
  c.tracking.max_id_residual = 0.8;
  c.output.csv = false;
  save_config("cfg_rt.yaml", c);
  const HostConfig r = load_config("cfg_rt.yaml");
  REQUIRE(r.pattern.spots_y == 12);
  REQUIRE(r.pattern.first_y == 30);
  REQUIRE(r.tracking.row_order == -1);
  REQUIRE(r.tracking.k_f == 3);
  REQUIRE(r.tracking.max_cell_rows == 6);
  REQUIRE_FALSE(r.tracking.interpolate_from_modes);
  REQUIRE(r.tracking.max_id_residual == 0.8);
  REQUIRE_FALSE(r.output.csv);
  std::remove("cfg_rt.yaml");
}

TEST_CASE("config: unknown keys, wrong types and out-of-range values are named") {
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  theta_q: 3\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"),
                      Catch::Contains("tracking.theta_q is not a known key"));
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  k_f: fast\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"),
                      Catch::Contains("tracking.k_f must be a number"));
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  theta_s: 1.5\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("theta_s"));
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  max_cell_rows: -1\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("max_cell_rows"));
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  max_id_residual: -1\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("max_id_residual"));
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\npattern:\n  interval_x: 0\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("overlap"));
  // a boolean is 0/1 or true/false: 2 is a typo, not a "yes"
  write_text("cfg_bad.yaml", "%YAML:1.0\n---\ntracking:\n  predict_motion: 2\n");
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("tracking.predict_motion"));
  // the file names itself once, then the key: "FILE: section.key"
  REQUIRE_THROWS_WITH(load_config("cfg_bad.yaml"), Catch::Contains("cfg_bad.yaml: tracking."));
  std::remove("cfg_bad.yaml");
  REQUIRE_THROWS_WITH(load_config("/nonexistent/cfg.yaml"), Catch::Contains("cannot open"));
}

TEST_CASE("config: a key or section written twice is an error naming it, not a lost setting") {
  // OpenCV keeps both entries and its lookups return the first: the second would be ignored.
  write_text("cfg_dup.yaml", "%YAML:1.0\n---\npipeline:\n  theta_b: 60\n  theta_b: 70\n");
  REQUIRE_THROWS_WITH(load_config("cfg_dup.yaml"),
                      Catch::Contains("cfg_dup.yaml: key 'pipeline.theta_b' appears twice"));
  write_text("cfg_dup.yaml", "%YAML:1.0\n---\npipeline:\n  theta_b: 60\npipeline:\n  theta_l: 2\n");
  REQUIRE_THROWS_WITH(load_config("cfg_dup.yaml"), Catch::Contains("key 'pipeline' appears twice"));
  write_text("cfg_dup.json", R"({"tracking": {"k_f": 3, "k_f": 4}})");
  REQUIRE_THROWS_WITH(load_config("cfg_dup.json"),
                      Catch::Contains("key 'tracking.k_f' appears twice"));
  // the same key in two different sections is not a repeat
  write_text("cfg_dup.json", R"({"pipeline": {"theta_b": 60}, "tracking": {"k_f": 3}})");
  REQUIRE(load_config("cfg_dup.json").theta_b == 60);
  std::remove("cfg_dup.yaml");
  std::remove("cfg_dup.json");
}

namespace {

FrameResult sample_frame() {
  FrameResult f;
  f.frame_index = 42;
  SpotResult a;
  a.region = 0;
  a.x_c = 100.25;
  a.y_c = 60.5;
  a.size = 90;
  a.xi = 3;
  a.eta = 7;
  a.has_point = true;
  a.point = cv::Vec3d(1.5, -2.25, 340.125);
  a.residual = 0.0125;
  SpotResult b = a;  // not identified: never written
  b.eta = -1;
  f.spots = {a, b};
  return f;
}

}  // namespace

TEST_CASE("point CSV: the header of docs/interfaces.md 4.3 and one line per identified point") {
  {
    PointCsvWriter w("points_tmp.csv");
    w.write(sample_frame());
    w.close();
  }
  const std::string text = read_text("points_tmp.csv");
  REQUIRE(text ==
          "frame,xi,eta,x_c,y_c,size,x,y,z,residual\n"
          "42,3,7,100.2500,60.5000,90,1.5000,-2.2500,340.1250,0.01250\n");
  std::remove("points_tmp.csv");
}

TEST_CASE("PLY: binary little-endian header and 19-byte vertices with the extra properties") {
  std::vector<PlyPoint> pts;
  append_ply_points(sample_frame(), pts);
  append_ply_points(sample_frame(), pts);
  write_ply("points_tmp.ply", pts);
  const std::string text = read_text("points_tmp.ply");
  const std::string end = "end_header\n";
  const auto h = text.find(end);
  REQUIRE(h != std::string::npos);
  const std::string header = text.substr(0, h + end.size());
  REQUIRE(header.rfind("ply\nformat binary_little_endian 1.0\n", 0) == 0);
  REQUIRE(header.find("element vertex 2\n") != std::string::npos);
  REQUIRE(text.size() - header.size() == 2 * (3 * 4 + 4 + 1 + 1 + 4));
  float z = 0;
  std::memcpy(&z, text.data() + header.size() + 8, 4);
  REQUIRE(z == Approx(340.125f));
  std::remove("points_tmp.ply");
}
