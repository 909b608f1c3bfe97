// The renderer against closed-form geometry, scene files and determinism.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/renderer.hpp"

using namespace blinkspot::scene;

namespace {

// Where the projector ray through (u, v) meets the plane z = h, by hand from K_p, R_p, t_p.
Vec3 ray_plane(const Pinhole& p, double u, double v, double h) {
  const Vec3 c = -p.R.transpose() * p.t;
  const Vec3 d = p.R.transpose() * p.K.inverse() * Vec3(u, v, 1);
  return c + d * ((h - c.z()) / d.z());
}

Vec2 project(const Pinhole& p, const Vec3& x) {
  const Vec3 q = p.K * (p.R * x + p.t);
  return Vec2(q.x() / q.z(), q.y() / q.z());
}

// Grey-level centroid (intensity above the dark level) of the bright blob (I > 50, the
// pipeline's theta_B) nearest to `near`: partial pixels make it sub-pixel exact, unlike the
// binary centroid, whose edges move in whole pixels.
Vec2 blob_near(const cv::Mat& img, const Vec2& near, double dark) {
  cv::Mat bin = img > 50, labels, stats, cents;
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, cents, 4);
  int best = -1;
  double best_d = 1e9;
  for (int i = 1; i < n; ++i) {
    const double d =
        std::hypot(cents.at<double>(i, 0) - near.x(), cents.at<double>(i, 1) - near.y());
    if (d < best_d) best_d = d, best = i;
  }
  if (best < 0) return Vec2(1e9, 1e9);
  // Weighted over the blob's box grown by one pixel, so the partial edge pixels count.
  const int x0 = std::max(0, stats.at<int>(best, 0) - 1),
            y0 = std::max(0, stats.at<int>(best, 1) - 1);
  const int x1 = std::min(img.cols, stats.at<int>(best, 0) + stats.at<int>(best, 2) + 1);
  const int y1 = std::min(img.rows, stats.at<int>(best, 1) + stats.at<int>(best, 3) + 1);
  double sw = 0, sx = 0, sy = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double w = std::max(0.0, img.at<std::uint8_t>(y, x) - dark);
      sw += w, sx += w * x, sy += w * y;
    }
  return Vec2(sx / sw, sy / sw);
}

Scene empty_static() {
  Scene s;
  s.frames = 1;
  s.render.noise_sigma_dn = 0;
  return s;
}

}  // namespace

TEST_CASE("spot on the level plane lands where the projection matrices say") {
  Scene s = empty_static();
  Renderer r(s);
  const auto defs = spot_defs(s);
  const auto truth = r.spot_truth(0, defs);
  cv::Mat img;
  r.render(0, msp_pattern(s), img);
  const double dark = s.render.ambient_dn * s.plane_albedo;
  int checked = 0;
  for (const auto& t : truth) {
    if (!t.visible) continue;
    const Vec3 p = ray_plane(r.module().projector, t.spot.u, t.spot.v, 0);
    const Vec2 expect = project(r.module().camera, p);
    REQUIRE((t.image - expect).norm() < 1e-6);
    REQUIRE(std::abs(t.point.z()) < 1e-9);
    // The rendered spot's grey-level centroid: the projected centre, to a twentieth of a pixel
    // (the spot is a perspective image of a rectangle, its edges partial pixels).
    REQUIRE((blob_near(img, expect, dark) - expect).norm() < 0.05);
    ++checked;
  }
  REQUIRE(checked == static_cast<int>(defs.size()));  // the pattern fits in the camera view
}

TEST_CASE("a known step shifts a spot along Y_c by the predicted amount, columns stay put") {
  constexpr double kStep = 15.6;
  Scene s = empty_static();
  s.objects.push_back(make_box(Vec3(200, 200, kStep), Vec3::Zero(), Mat3::Identity(), 0.8));
  Renderer r(s);
  Renderer flat(empty_static());
  cv::Mat img, img0;
  r.render(0, msp_pattern(s), img);
  flat.render(0, msp_pattern(s), img0);
  const auto defs = spot_defs(s);
  const auto truth = r.spot_truth(0, defs);
  const auto truth0 = flat.spot_truth(0, defs);
  int checked = 0;
  for (size_t i = 0; i < defs.size(); ++i) {
    if (!truth[i].visible) continue;
    const Vec2 on_plane =
        project(r.module().camera, ray_plane(r.module().projector, defs[i].u, defs[i].v, 0));
    const Vec2 on_step =
        project(r.module().camera, ray_plane(r.module().projector, defs[i].u, defs[i].v, kStep));
    REQUIRE((truth[i].image - on_step).norm() < 1e-6);
    REQUIRE(truth[i].point.z() == Approx(kStep).margin(1e-9));
    const double dark = s.render.ambient_dn * s.plane_albedo;
    const Vec2 shift = blob_near(img, on_step, dark) - blob_near(img0, on_plane, dark);
    const Vec2 predicted = on_step - on_plane;
    REQUIRE(std::abs(predicted.y()) > 10);  // about 12 pixels for 15.6 mm
    REQUIRE(std::abs(shift.y() - predicted.y()) < 0.1);
    REQUIRE(std::abs(shift.x() - predicted.x()) < 0.1);
    REQUIRE(std::abs(predicted.x()) < 1.0);  // depth moves spots along Y_c
    ++checked;
  }
  REQUIRE(checked > 200);
}

TEST_CASE("a blocked projector ray gives no spot behind the object") {
  Scene s = empty_static();
  // A 60 mm wall across the view on the far side from the projector (the projector sits at
  // world y = -50): it shadows the plane behind it.
  s.objects.push_back(make_box(Vec3(150, 4, 60), Vec3(0, 10, 0), Mat3::Identity(), 0.8));
  Renderer r(s);
  const auto truth = r.spot_truth(0, spot_defs(s));
  cv::Mat img;
  r.render(0, msp_pattern(s), img);
  int blocked = 0;
  for (const auto& t : truth) {
    const Vec3 p = ray_plane(r.module().projector, t.spot.u, t.spot.v, 0);
    if (t.point.z() < 1e-6) {
      REQUIRE((t.point - p).norm() < 1e-6);  // nothing in the way: lands on the plane
      continue;
    }
    // The wall took the ray: where it would have met the plane (seen by the camera beyond the
    // wall), the image stays dark.
    if (p.y() < 16) continue;
    const Vec2 where = project(r.module().camera, p);
    const int x = static_cast<int>(std::lround(where.x())),
              y = static_cast<int>(std::lround(where.y()));
    if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
    REQUIRE(img.at<std::uint8_t>(y, x) < 50);
    ++blocked;
  }
  REQUIRE(blocked > 0);
}

TEST_CASE("a spot the camera cannot see is lit but not visible") {
  Scene s = empty_static();
  // A wall on the projector's side: the camera, right above the origin, cannot see the plane
  // just beyond it, which the projector still lights.
  s.objects.push_back(make_box(Vec3(150, 4, 60), Vec3(0, -30, 0), Mat3::Identity(), 0.8));
  Renderer r(s);
  int hidden = 0;
  for (const auto& t : r.spot_truth(0, spot_defs(s)))
    if (t.lit && !t.visible && t.point.z() < 1e-6) ++hidden;
  REQUIRE(hidden > 0);
}

TEST_CASE("same scene and seed give identical frames, another seed does not") {
  Scene s = builtin_scene("cuboid_moving");
  s.frames = 3;
  const auto seq = pattern_sequence(s, "bsp");
  Renderer a(s), b(s);
  Scene s2 = s;
  s2.render.seed = s.render.seed + 1;
  Renderer c(s2);
  for (int k = 0; k < 3; ++k) {
    cv::Mat ia, ib, ic;
    a.render(k, seq[k % seq.size()], ia);
    b.render(k, seq[k % seq.size()], ib);
    c.render(k, seq[k % seq.size()], ic);
    REQUIRE(cv::countNonZero(ia != ib) == 0);
    REQUIRE(cv::countNonZero(ia != ic) > 0);
  }
  // Threads split the work, never change it.
  Scene st = s;
  st.render.threads = 2;
  Renderer t(st);
  cv::Mat i1, i2;
  a.render(1, seq[1], i1);
  t.render(1, seq[1], i2);
  REQUIRE(cv::countNonZero(i1 != i2) == 0);
}

TEST_CASE(
    "spot edges are rendered as partial pixels: hundreds lie between the dark and lit levels") {
  Scene s = empty_static();
  Renderer r(s);
  cv::Mat img;
  r.render(0, msp_pattern(s), img);
  // Some pixels lie strictly between the dark and the lit level.
  const double dark = s.render.ambient_dn * s.plane_albedo;
  int partial = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const int v = img.at<std::uint8_t>(y, x);
      if (v > dark + 20 && v < 150) ++partial;
    }
  REQUIRE(partial > 256);
}

TEST_CASE("scene files in YAML and JSON load objects, materials and motion") {
  ::mkdir(SCENE_TEST_DIR, 0755);
  const std::string yaml = std::string(SCENE_TEST_DIR) + "/s.yaml";
  std::ofstream(yaml) << "name: test\nframes: 7\nfps: 1000\n"
                         "materials:\n  dark: {albedo: 0.3}\n"
                         "motion: {type: linear, speed_mps: 0.5}\n"
                         "objects:\n"
                         "  - {type: box, size_mm: [10, 20, 5], position_mm: [1, 2], yaw_deg: "
                         "10, material: dark}\n"
                         "  - {type: cylinder_section, width_mm: 50, length_mm: 60, height_mm: "
                         "10}\n"
                         "  - {type: heightmap, shape: mountain, size_mm: [30, 30], height_mm: "
                         "12, position_mm: [40, 0]}\n";
  Scene s = load_scene(yaml);
  REQUIRE(s.name == "test");
  REQUIRE(s.frames == 7);
  REQUIRE(s.fps == 1000);
  REQUIRE(s.objects.size() == 3);
  REQUIRE(s.motion.type == Motion::Type::Linear);
  // Centred pass: over the origin mid-sequence, 0.5 mm per ms.
  REQUIRE(s.motion.offset(s.duration() / 2, s.duration()).norm() < 1e-9);
  REQUIRE(s.motion.offset(s.duration() / 2 + 0.002, s.duration()).x() == Approx(1.0));
  Renderer r(s);
  REQUIRE(r.height_at(0, 255.5, 255.5) >= 0);
  const std::string json = std::string(SCENE_TEST_DIR) + "/s.json";
  std::ofstream(json) << R"({"name": "j", "pattern": {"type": "gs"},
    "motion": {"type": "arc", "radius_mm": 340, "period_s": 2.4},
    "objects": [{"type": "box", "size_mm": [10, 10, 10]}]})";
  Scene j = load_scene(json);
  REQUIRE(j.pattern.type == "gs");
  REQUIRE(j.motion.type == Motion::Type::Arc);
  // Mid-swing the arc passes the world origin.
  REQUIRE(j.motion.offset(0, 1).norm() < 1e-9);
  std::ofstream(json) << R"({"objects": [{"type": "sphere"}]})";
  REQUIRE_THROWS_WITH(load_scene(json), Catch::Contains("unknown object type"));
}

namespace {

// Writes `text` to a scene file in the test folder and returns its path.
std::string scene_file(const std::string& name, const std::string& text) {
  ::mkdir(SCENE_TEST_DIR, 0755);
  const std::string path = std::string(SCENE_TEST_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("scene files: an unknown key is an error naming the file and the key") {
  const std::string f = scene_file("typo.yaml", "module: {camera_wdth: 512}\n");
  REQUIRE_THROWS_WITH(load_scene(f), Catch::Contains(f) && Catch::Contains("module.camera_wdth") &&
                                         Catch::Contains("not a known key"));
  const std::string top = scene_file("typo_top.yaml", "frmes: 10\n");
  REQUIRE_THROWS_WITH(load_scene(top), Catch::Contains(top) && Catch::Contains("frmes"));
  const std::string obj = scene_file(
      "typo_obj.json", R"({"objects": [{"type": "box", "size_mm": [1, 1, 1], "yaww_deg": 3}]})");
  REQUIRE_THROWS_WITH(load_scene(obj), Catch::Contains("objects[0].yaww_deg"));
  // A key of another motion type is unknown for this one.
  const std::string mo = scene_file("typo_motion.yaml", "motion: {type: static, speed_mps: 1}\n");
  REQUIRE_THROWS_WITH(load_scene(mo), Catch::Contains("motion.speed_mps"));
}

TEST_CASE("scene files: a key written twice is an error naming the file and the key") {
  const std::string f = scene_file("twice.yaml", "frames: 3\nframes: 4\n");
  REQUIRE_THROWS_WITH(load_scene(f),
                      Catch::Contains(f) && Catch::Contains("'frames' appears twice"));
  const std::string obj = scene_file(
      "twice_obj.json", R"({"objects": [{"type": "box", "size_mm": [1, 1, 1], "type": "box"}]})");
  REQUIRE_THROWS_WITH(load_scene(obj), Catch::Contains("'objects[0].type' appears twice"));
}

TEST_CASE("a directory given as a scene file is an error, not an empty scene") {
  const std::string f = scene_file("any.yaml", "frames: 3\n");
  const std::string dir = f.substr(0, f.find_last_of('/'));
  REQUIRE_THROWS_WITH(resolve_scene(dir), Catch::Contains(dir) && Catch::Contains("directory"));
}

TEST_CASE("scene files: non-finite and out-of-range values are errors naming the file and key") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render: {noise_sigma_dn: .nan}\n", "render.noise_sigma_dn"},
      {"module: {camera_focal_mm: 0}\n", "module.camera_focal_mm"},
      {"module: {height_mm: -5}\n", "module.height_mm"},
      {"plane: {albedo: -0.5}\n", "plane.albedo"},
      {"materials: {m: {albedo: 2}}\n", "materials.m.albedo"},
      {"fps: 0\n", "fps"},
      {"frames: 2.5\n", "frames"},
      {"pattern: {spots_x: 1000}\n", "pattern.spots_x"},
      {"pattern: {spots_x: 64}\n", "reaches outside"},
      {"pattern: {type: gs, gray_bits: 4}\n", "pattern.gray_bits"},
      {"objects: [{type: box, size_mm: [10, -1, 5]}]\n", "objects[0].size_mm"},
      {"objects: [{type: cylinder_section, width_mm: 10, length_mm: 5, height_mm: 9}]\n",
       "objects[0]"},
      {"motion: {type: arc, radius_mm: 0}\n", "motion.radius_mm"},
  };
  int k = 0;
  for (const auto& [text, key] : cases) {
    const std::string f = scene_file("bad" + std::to_string(k++) + ".yaml", text);
    INFO(text);
    REQUIRE_THROWS_WITH(load_scene(f), Catch::Contains(f) && Catch::Contains(key));
  }
}

TEST_CASE("scene files: camera at most 2048x2048 and supersampling at most 16, by key") {
  const std::string cam =
      scene_file("huge_cam.yaml", "module: {camera_width: 100000, camera_height: 100000}\n");
  REQUIRE_THROWS_WITH(load_scene(cam), Catch::Contains(cam) &&
                                           Catch::Contains("module.camera_width") &&
                                           Catch::Contains("2048"));
  const std::string ss = scene_file("huge_ss.yaml", "render: {supersample: 100000}\n");
  REQUIRE_THROWS_WITH(load_scene(ss),
                      Catch::Contains("render.supersample") && Catch::Contains("1..16"));
  const std::string ok =
      scene_file("limits_ok.yaml",
                 "module: {camera_width: 2048, camera_height: 2048}\nrender: {supersample: 16}\n");
  const Scene s = load_scene(ok);
  REQUIRE(s.module.camera_width == 2048);
  REQUIRE(s.render.supersample == 16);
}

TEST_CASE("scene files: the full example of docs/scene.md loads with every key") {
  const std::string f = scene_file("doc_example.yaml", R"(name: my_scene
description: one line
frames: 120
fps: 500
module: {height_mm: 340, baseline_mm: 50, axial_mm: 20, camera_width: 512, camera_height: 512,
         camera_focal_mm: 17.4, camera_pixel_mm: 0.01, projector_width: 608,
         projector_height: 684, projector_fx: 1099.57, projector_fy: 2193.96}
render: {supersample: 8, edge_supersample: 4, projector_gain_dn: 225, ambient_dn: 12,
         noise_sigma_dn: 1.5, blur_sigma_px: 0, depth_step_mm: 0.5, seed: 1, threads: 1}
pattern: {type: bsp, spots_x: 16, spots_y: 16, interval_x: 7, interval_y: 26, w_large: 4,
          w_small: 2, gray_bits: 10}
motion: {type: linear, speed_mps: 0.6, centred: 1}
materials: {matte: {albedo: 0.8}, dark: {albedo: 0.3}}
plane: {albedo: 0.8}
objects:
  - {type: box, size_mm: [40, 100, 15.6], position_mm: [0, 0], yaw_deg: 30, pitch_deg: 0,
     roll_deg: 0, material: matte}
  - {type: cylinder_section, width_mm: 105, length_mm: 150, height_mm: 24, position_mm: [0, 0],
     yaw_deg: 0}
  - {type: heightmap, shape: mountain, size_mm: [60, 60], height_mm: 24}
)");
  const Scene s = load_scene(f);
  REQUIRE(s.frames == 120);
  REQUIRE(s.objects.size() == 3);
  REQUIRE(s.motion.type == Motion::Type::Linear);
}

TEST_CASE("the calibration file holds the renderer's exact projection matrices") {
  Scene s = empty_static();
  Renderer r(s);
  const std::string path = std::string(SCENE_TEST_DIR) + "/calibration.yaml";
  ::mkdir(SCENE_TEST_DIR, 0755);
  write_calibration(r.module(), path);
  const blinkspot::host::Calibration c = blinkspot::host::read_calibration(path);
  const cv::Matx34d pc = c.camera_projection();
  for (const Vec3& x : {Vec3(0, 0, 0), Vec3(20, -30, 15.6), Vec3(-40, 10, 80)}) {
    const cv::Vec4d X(x.x(), x.y(), x.z(), 1);
    const cv::Vec3d q = pc * X;
    const Vec2 uv = project(r.module().camera, x);
    REQUIRE(q[0] / q[2] == Approx(uv.x()).margin(1e-9));
    REQUIRE(q[1] / q[2] == Approx(uv.y()).margin(1e-9));
  }
  REQUIRE(c.camera_size == cv::Size(512, 512));
  REQUIRE(c.projector_size == cv::Size(608, 684));
}

TEST_CASE("every built-in scene renders, with its objects in view at some frame") {
  for (const auto& [name, desc] : builtin_scenes()) {
    Scene s = builtin_scene(name);
    Renderer r(s);
    bool seen = false;
    for (int k = 0; k < s.frames && !seen; k += std::max(1, s.frames / 8))
      seen = r.height_at(k, 255.5, 255.5) > 1.0;
    INFO(name);
    REQUIRE(seen);
  }
}

TEST_CASE("a height map meets rays where the closed form says (bilinear surface, yawed)") {
  // z = a + b x + c y + e x y in the map's local frame is reproduced exactly by the bilinear
  // interpolant of its samples, so the hit solves a quadratic in t and the finite-difference
  // normal is the surface's own. Dyadic coefficients on an integer grid: the float samples are
  // exact, so only double rounding is left.
  constexpr double kW = 40, kL = 30, kCell = 1, kYawDeg = 30;
  constexpr double a = 10, b = 0.125, c = 0.0625, e = 1.0 / 256;
  const int cols = static_cast<int>(kW / kCell) + 1, rows = static_cast<int>(kL / kCell) + 1;
  std::vector<float> h(static_cast<size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < cols; ++k) {
      const double x = -kW / 2 + k * kCell, y = -kL / 2 + r * kCell;
      h[static_cast<size_t>(r) * cols + k] = static_cast<float>(a + b * x + c * y + e * x * y);
    }
  const Vec2 centre(7, -3);
  const auto map = make_heightmap(h, cols, rows, kW, kL, centre, kYawDeg, 0.8);
  const Mat3 rot = rotation_ypr(kYawDeg, 0, 0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> px(-kW / 2 + 1, kW / 2 - 1), py(-kL / 2 + 1, kL / 2 - 1),
      tilt(-0.3, 0.3);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    // A ray from high above towards a point of the footprint, tilted at random.
    const Vec3 target_local(px(rng), py(rng), 0);
    const Vec3 d_local = Vec3(tilt(rng), tilt(rng), -1).normalized();
    const Vec3 o_local = target_local - 300 * d_local;
    // Closed form in the local frame: z(t) = f(x(t), y(t)), a quadratic A t^2 + B t + C = 0.
    const double ox = o_local.x(), oy = o_local.y(), oz = o_local.z();
    const double dx = d_local.x(), dy = d_local.y(), dz = d_local.z();
    const double A = e * dx * dy;
    const double B = b * dx + c * dy + e * (ox * dy + oy * dx) - dz;
    const double C = a + b * ox + c * oy + e * ox * oy - oz;
    double t_true = std::numeric_limits<double>::infinity();
    if (std::abs(A) < 1e-15) {
      t_true = -C / B;
    } else {
      const double disc = B * B - 4 * A * C;
      REQUIRE(disc >= 0);
      for (const double t : {(-B - std::sqrt(disc)) / (2 * A), (-B + std::sqrt(disc)) / (2 * A)})
        if (t > 0 && t < t_true) t_true = t;
    }
    const Vec3 p_local = o_local + t_true * d_local;
    if (std::abs(p_local.x()) > kW / 2 - 1 || std::abs(p_local.y()) > kL / 2 - 1) continue;
    const Vec3 o = Vec3(centre.x(), centre.y(), 0) + rot * o_local, d = rot * d_local;
    Hit hit;
    REQUIRE(map->intersect(o, d, 1e9, hit));
    INFO("ray " << i);
    REQUIRE(hit.t == Approx(t_true).epsilon(0).margin(1e-9));
    const Vec3 n_local = Vec3(-(b + e * p_local.y()), -(c + e * p_local.x()), 1).normalized();
    REQUIRE((hit.normal - rot * n_local).norm() < 1e-9);
    // The same ray stopped short of the surface does not hit it.
    REQUIRE_FALSE(map->intersect(o, d, t_true - 1e-6, hit));
    ++hits;
  }
  REQUIRE(hits > 1000);
  // A ray beside the footprint misses.
  Hit hit;
  REQUIRE_FALSE(map->intersect(Vec3(centre.x() + 100, centre.y(), 300), Vec3(0, 0, -1), 1e9, hit));
}

namespace {

// A height map of zeros over a kW x kL footprint: geometrically the level plane.
std::shared_ptr<Object> flat_map(const Vec2& centre, double albedo) {
  constexpr double kW = 40, kL = 30, kCell = 0.5;
  const int cols = static_cast<int>(kW / kCell) + 1, rows = static_cast<int>(kL / kCell) + 1;
  return make_heightmap(std::vector<float>(static_cast<size_t>(cols) * rows, 0.0f), cols, rows, kW,
                        kL, centre, 0, albedo);
}

int max_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0;
  cv::minMaxLoc(d, nullptr, &mx);
  return static_cast<int>(mx);
}

}  // namespace

TEST_CASE(
    "a height map is the level plane where its heights are 0: its footprint border is no edge") {
  // The map's top shares the plane's surface, so where it is flat at 0 with the plane's albedo
  // the image is the plane's: no ray-cast pixels along its border (whose 4 x 4 casts would
  // quantise the spot edges crossing it to 1/16 pixel).
  Scene plane = empty_static();
  Scene s = empty_static();
  s.objects.push_back(flat_map(Vec2(10, 5), s.plane_albedo));
  Renderer r(s), r0(plane);
  cv::Mat img, img0;
  r.render(0, msp_pattern(s), img);
  r0.render(0, msp_pattern(plane), img0);
  REQUIRE(r.last_cast() == 0);
  REQUIRE(max_abs_diff(img, img0) <= 1);
}

TEST_CASE("an albedo change at a height map's footprint border gives partial pixels") {
  // Under uniform white light the border between the plane (albedo 0.8) and a flat map of
  // albedo 0.4 is an albedo edge; placed a quarter pixel into pixel column kEdgeColumn, that
  // pixel reads a quarter of the map's value plus three quarters of the plane's.
  constexpr double kMapAlbedo = 0.4, kMapLength = 40, kEdgeFraction = 0.25;
  constexpr int kEdgeColumn = 300, kRow = 256;
  Scene s = empty_static();
  Renderer probe(s);
  const Pinhole& cam = probe.module().camera;
  const double f = cam.K(0, 0), cx = cam.K(0, 2), height = cam.centre().z();
  const double u_edge = kEdgeColumn + 0.5 - kEdgeFraction;
  const double x_edge = (u_edge - cx) * height / f;  // world x of the map's left border
  s.objects.push_back(flat_map(Vec2(x_edge + kMapLength / 2, 0), kMapAlbedo));
  Renderer r(s);
  cv::Mat white(s.module.projector_height, s.module.projector_width, CV_8UC1, cv::Scalar(255));
  cv::Mat img;
  r.render(0, white, img);
  const double plane_dn = img.at<std::uint8_t>(kRow, kEdgeColumn - 1);
  const double map_dn = img.at<std::uint8_t>(kRow, kEdgeColumn + 1);
  REQUIRE(plane_dn > map_dn + 50);
  const double expect = (1 - kEdgeFraction) * plane_dn + kEdgeFraction * map_dn;
  REQUIRE(std::abs(img.at<std::uint8_t>(kRow, kEdgeColumn) - expect) <= 1.5);
}

TEST_CASE("a steep smooth height map is interpolated exactly enough, a step on it is still found") {
  // A ramp rising 1.5 mm per mm across local x (bilinear-exact, so every patch is one tilted
  // plane): its blocks span more than a depth step in height without containing one, so they
  // are interpolated; the spots on it must still land where the projection says. The same ramp
  // with a 2 mm cliff across it must still be ray cast along the cliff (its silhouette, walls
  // and shadows are ray cast in both).
  constexpr double kW = 30, kL = 60, kCell = 0.5, kSlope = 1.5, kCliffMm = 2;
  // A spot on a 56 degree slope is strongly foreshortened: the grey-level centroid of its
  // perspective image sits up to 0.065 px from the projection of its centre, the same with
  // every block of the ramp traced corner by corner (measured when the interpolation of steep
  // blocks was introduced), so the bound is looser than on the level plane.
  constexpr double kSlopeCentroidPx = 0.08;
  const int cols = static_cast<int>(kW / kCell) + 1, rows = static_cast<int>(kL / kCell) + 1;
  auto ramp = [&](bool cliff) {
    std::vector<float> h(static_cast<size_t>(cols) * rows);
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < cols; ++k)
        h[static_cast<size_t>(r) * cols + k] =
            static_cast<float>(kSlope * k * kCell + (cliff && r >= rows / 2 ? kCliffMm : 0));
    Scene s = empty_static();
    s.objects.push_back(make_heightmap(h, cols, rows, kW, kL, Vec2::Zero(), 0, 0.8));
    return s;
  };
  const Scene smooth = ramp(false);
  Renderer r(smooth);
  cv::Mat img;
  r.render(0, msp_pattern(smooth), img);
  const double dark = smooth.render.ambient_dn * smooth.plane_albedo;
  int checked = 0;
  for (const auto& t : r.spot_truth(0, spot_defs(smooth))) {
    // Spots well inside the ramp (its footprint is |x| < 15, |y| < 30 mm).
    if (!t.visible || std::abs(t.point.x()) > 10 || std::abs(t.point.y()) > 25) continue;
    INFO("spot " << t.spot.xi << ", " << t.spot.eta);
    REQUIRE((blob_near(img, t.image, dark) - t.image).norm() < kSlopeCentroidPx);
    ++checked;
  }
  REQUIRE(checked > 10);
  const Scene stepped = ramp(true);
  Renderer rs(stepped);
  rs.render(0, msp_pattern(stepped), img);
  // The cliff crosses the 30 mm wide ramp: about 150 pixels of its image, each ray cast.
  REQUIRE(rs.last_cast() > r.last_cast() + 100);
}

namespace {

// |render() - render_reference()| per pixel of `roi` in frame k of `s`, sorted.
std::vector<float> reference_differences(const Scene& s, int k, const cv::Rect& roi, int samples,
                                         int* binary_flips) {
  Renderer r(s);
  const cv::Mat pattern = pattern_sequence(s, s.pattern.type)[0];
  cv::Mat img;
  r.render(k, pattern, img);
  const cv::Mat fast = r.last_radiance()(roi);
  const cv::Mat ref = r.render_reference(k, pattern, roi, samples);
  std::vector<float> d;
  *binary_flips = 0;
  constexpr double kThetaB = 50;  // the pipeline's default theta_B
  for (int y = 0; y < roi.height; ++y)
    for (int x = 0; x < roi.width; ++x) {
      const float f = fast.at<float>(y, x), g = ref.at<float>(y, x);
      d.push_back(std::abs(f - g));
      if ((std::lround(f) > kThetaB) != (std::lround(g) > kThetaB)) ++*binary_flips;
    }
  std::sort(d.begin(), d.end());
  return d;
}

}  // namespace

TEST_CASE("render's shortcuts give its reference image at the same 8 x 8 samples") {
  // Interpolated corners, uniform blocks and pixels settled at once must not change the image:
  // against every pixel ray cast at the same sub-sample positions only sample points that lie
  // on a projector pixel edge may flip (a row of 8 flips = 1/8 of the edge contrast).
  const Scene s = resolve_scene("cuboid_oblique");
  int flips = 0;
  const cv::Rect roi(192, 192, 128, 128);  // spots on the cuboid's top and edge, and the plane
  const std::vector<float> d = reference_differences(s, 0, roi, s.render.supersample, &flips);
  const std::size_t n = d.size();
  REQUIRE(d[n * 999 / 1000] < 0.5f);
  double mean = 0;
  for (float v : d) mean += v;
  REQUIRE(mean / n < 0.05);
  REQUIRE(flips <= 2);
}

TEST_CASE("8 x 8 area samples stay within their sampling error of the 32 x 32 area integral") {
  // A pixel crossed by a spot edge is 64 point samples: coverage in steps of 1/64, but an edge
  // parallel to the sample rows moves in steps of 1/8, so up to 1/8 of the contrast (~23 DN).
  const Scene s = resolve_scene("cuboid_oblique");
  int flips = 0;
  const cv::Rect roi(224, 224, 48, 48);
  const std::vector<float> d = reference_differences(s, 0, roi, 32, &flips);
  const std::size_t n = d.size();
  const double contrast = s.render.projector_gain_dn * s.plane_albedo;
  REQUIRE(d.back() < contrast / 8 + 2.0);
  REQUIRE(d[n * 99 / 100] < contrast / 16);
  REQUIRE(flips < static_cast<int>(n / 200));  // under 0.5 % of the pixels change sides
}

TEST_CASE("the reference renderer rejects a bad region or sample count") {
  const Scene s = empty_static();
  Renderer r(s);
  const cv::Mat pattern = msp_pattern(s);
  REQUIRE_THROWS_AS(r.render_reference(0, pattern, cv::Rect(500, 0, 20, 10), 4),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(r.render_reference(0, pattern, cv::Rect(0, 0, 0, 10), 4),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(r.render_reference(0, pattern, cv::Rect(0, 0, 8, 8), 0), std::invalid_argument);
  REQUIRE(r.render_reference(0, pattern, cv::Rect(0, 0, 8, 8), 2).size() == cv::Size(8, 8));
}
