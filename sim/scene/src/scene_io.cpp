// scene_io.cpp: scene defaults, module motion, scene files and the built-in scenes.
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/scene/defaults.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/scene.hpp"

namespace blinkspot::scene {

namespace d = defaults;

RenderParams::RenderParams()
    : supersample(d::kSupersample),
      edge_supersample(d::kEdgeSupersample),
      projector_gain_dn(d::kProjectorGainDn),
      ambient_dn(d::kAmbientDn),
      noise_sigma_dn(d::kNoiseSigmaDn),
      blur_sigma_px(d::kBlurSigmaPx),
      depth_step_mm(d::kDepthStepMm),
      seed(d::kSeed) {}

PatternSpec::PatternSpec()
    : spots_x(d::kSpotsX),
      spots_y(d::kSpotsY),
      interval_x(d::kSpotIntervalX),
      interval_y(d::kSpotIntervalY),
      w_large(d::kSpotLarge),
      w_small(d::kSpotSmall),
      gray_bits(d::kGrayBits) {}

Scene::Scene() : frames(d::kFrameCount), fps(d::kFrameRate), plane_albedo(d::kPlaneAlbedo) {}

void Scene::set_speed(double mps) {
  motion.type = mps == 0 ? Motion::Type::Static : Motion::Type::Linear;
  motion.velocity_mps = Vec2(mps, 0);
  motion.centred = true;
}

Vec3 Motion::offset(double t, double duration) const {
  constexpr double kMmPerM = 1000.0;
  switch (type) {
    case Type::Static:
      return Vec3(start_mm.x(), start_mm.y(), 0);
    case Type::Linear: {
      const double t0 = centred ? duration / 2 : 0;
      const Vec2 p = start_mm + velocity_mps * kMmPerM * (t - t0);
      return Vec3(p.x(), p.y(), 0);
    }
    case Type::Arc: {
      const double a =
          (mid_angle_deg + half_angle_deg * std::sin(2 * M_PI * t / period_s)) * M_PI / 180;
      return Vec3(centre_mm.x() + radius_mm * std::cos(a), centre_mm.y() + radius_mm * std::sin(a),
                  0);
    }
  }
  return Vec3::Zero();
}

namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": " + what);
  }
  double num(const cv::FileNode& n, const char* key, double def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isReal() && !v.isInt()) fail(std::string("'") + key + "' must be a number");
    return static_cast<double>(v);
  }
  bool flag(const cv::FileNode& n, const char* key, bool def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (v.isString()) return static_cast<std::string>(v) == "true";
    return static_cast<int>(v) != 0;
  }
  std::string str(const cv::FileNode& n, const char* key, const std::string& def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isString()) fail(std::string("'") + key + "' must be a string");
    return static_cast<std::string>(v);
  }
  std::vector<double> vec(const cv::FileNode& n, const char* key, std::vector<double> def,
                          size_t min_len, size_t max_len) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isSeq()) fail(std::string("'") + key + "' must be a list");
    std::vector<double> out;
    for (const auto& e : v) out.push_back(static_cast<double>(e));
    if (out.size() < min_len || out.size() > max_len)
      fail(std::string("'") + key + "' has the wrong length");
    return out;
  }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read scene file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string dir_of(const std::string& path) {
  const auto p = path.find_last_of('/');
  return p == std::string::npos ? std::string(".") : path.substr(0, p);
}

}  // namespace

Scene load_scene(const std::string& path) {
  std::string text = slurp(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  const bool json = first != std::string::npos && text[first] == '{';
  // OpenCV's YAML reader insists on its directive line; scene files need not carry it.
  if (!json && text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n---\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY |
                      (json ? cv::FileStorage::FORMAT_JSON : cv::FileStorage::FORMAT_YAML));
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not valid JSON/YAML: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": not valid JSON/YAML");
  const Reader r{path};
  const cv::FileNode root = fs.root();
  Scene s;
  s.name = r.str(root, "name", path);
  s.description = r.str(root, "description", "");
  s.frames = static_cast<int>(r.num(root, "frames", s.frames));
  s.fps = r.num(root, "fps", s.fps);
  if (s.frames < 1 || s.fps <= 0) r.fail("frames and fps must be positive");

  const cv::FileNode m = root["module"];
  if (!m.empty()) {
    ModuleParams& p = s.module;
    p.height_mm = r.num(m, "height_mm", p.height_mm);
    p.baseline_mm = r.num(m, "baseline_mm", p.baseline_mm);
    p.axial_mm = r.num(m, "axial_mm", p.axial_mm);
    p.camera_width = static_cast<int>(r.num(m, "camera_width", p.camera_width));
    p.camera_height = static_cast<int>(r.num(m, "camera_height", p.camera_height));
    p.camera_focal_mm = r.num(m, "camera_focal_mm", p.camera_focal_mm);
    p.camera_pixel_mm = r.num(m, "camera_pixel_mm", p.camera_pixel_mm);
    p.projector_width = static_cast<int>(r.num(m, "projector_width", p.projector_width));
    p.projector_height = static_cast<int>(r.num(m, "projector_height", p.projector_height));
    p.projector_fx = r.num(m, "projector_fx", p.projector_fx);
    p.projector_fy = r.num(m, "projector_fy", p.projector_fy);
    if (p.camera_width % 4 || p.camera_height % 4 || p.camera_width < 16 || p.camera_height < 4)
      r.fail("camera size must be multiples of 4 (the pipeline's beats and cells)");
  }
  const cv::FileNode rn = root["render"];
  if (!rn.empty()) {
    RenderParams& p = s.render;
    p.supersample = static_cast<int>(r.num(rn, "supersample", p.supersample));
    p.edge_supersample = static_cast<int>(r.num(rn, "edge_supersample", p.edge_supersample));
    p.projector_gain_dn = r.num(rn, "projector_gain_dn", p.projector_gain_dn);
    p.ambient_dn = r.num(rn, "ambient_dn", p.ambient_dn);
    p.noise_sigma_dn = r.num(rn, "noise_sigma_dn", p.noise_sigma_dn);
    p.blur_sigma_px = r.num(rn, "blur_sigma_px", p.blur_sigma_px);
    p.depth_step_mm = r.num(rn, "depth_step_mm", p.depth_step_mm);
    p.seed = static_cast<unsigned>(r.num(rn, "seed", p.seed));
    p.threads = static_cast<int>(r.num(rn, "threads", p.threads));
    if (p.supersample < 1 || p.edge_supersample < 1) r.fail("render.supersample must be >= 1");
  }
  const cv::FileNode pn = root["pattern"];
  if (!pn.empty()) {
    PatternSpec& p = s.pattern;
    p.type = r.str(pn, "type", p.type);
    if (p.type != "bsp" && p.type != "msp" && p.type != "gs")
      r.fail("pattern.type must be bsp, msp or gs");
    p.spots_x = static_cast<int>(r.num(pn, "spots_x", p.spots_x));
    p.spots_y = static_cast<int>(r.num(pn, "spots_y", p.spots_y));
    p.interval_x = static_cast<int>(r.num(pn, "interval_x", p.interval_x));
    p.interval_y = static_cast<int>(r.num(pn, "interval_y", p.interval_y));
    p.w_large = static_cast<int>(r.num(pn, "w_large", p.w_large));
    p.w_small = static_cast<int>(r.num(pn, "w_small", p.w_small));
    p.gray_bits = static_cast<int>(r.num(pn, "gray_bits", p.gray_bits));
  }
  const cv::FileNode mo = root["motion"];
  if (!mo.empty()) {
    Motion& p = s.motion;
    const std::string type = r.str(mo, "type", "static");
    auto st = r.vec(mo, "start_mm", {0, 0}, 2, 2);
    p.start_mm = Vec2(st[0], st[1]);
    if (type == "static") {
      p.type = Motion::Type::Static;
    } else if (type == "linear") {
      p.type = Motion::Type::Linear;
      if (!mo["speed_mps"].empty()) {
        p.velocity_mps = Vec2(r.num(mo, "speed_mps", 0), 0);
      } else {
        auto v = r.vec(mo, "velocity_mps", {0, 0}, 2, 2);
        p.velocity_mps = Vec2(v[0], v[1]);
      }
      p.centred = r.flag(mo, "centred", true);
    } else if (type == "arc") {
      p.type = Motion::Type::Arc;
      auto c = r.vec(mo, "centre_mm", {0, d::kArcRadiusMm}, 2, 2);
      p.centre_mm = Vec2(c[0], c[1]);
      p.radius_mm = r.num(mo, "radius_mm", d::kArcRadiusMm);
      p.period_s = r.num(mo, "period_s", d::kArcPeriodS);
      p.mid_angle_deg = r.num(mo, "mid_angle_deg", -90);
      p.half_angle_deg = r.num(mo, "half_angle_deg", d::kArcHalfAngleDeg);
      if (p.period_s <= 0 || p.radius_mm <= 0) r.fail("arc motion needs radius and period");
    } else {
      r.fail("motion.type must be static, linear or arc");
    }
  }
  // Materials: named albedos that objects refer to.
  std::map<std::string, double> materials;
  const cv::FileNode mats = root["materials"];
  if (!mats.empty()) {
    if (!mats.isMap()) r.fail("'materials' must be a map of name -> {albedo}");
    for (const auto& e : mats) materials[e.name()] = r.num(e, "albedo", d::kObjectAlbedo);
  }
  auto albedo_of = [&](const cv::FileNode& n, double def) {
    const std::string mat = r.str(n, "material", "");
    if (!mat.empty()) {
      auto it = materials.find(mat);
      if (it == materials.end()) r.fail("unknown material '" + mat + "'");
      return it->second;
    }
    return r.num(n, "albedo", def);
  };
  if (!root["plane"].empty()) s.plane_albedo = albedo_of(root["plane"], s.plane_albedo);
  const cv::FileNode objs = root["objects"];
  if (!objs.empty()) {
    if (!objs.isSeq()) r.fail("'objects' must be a list");
    for (const auto& o : objs) {
      const std::string type = r.str(o, "type", "");
      const double alb = albedo_of(o, d::kObjectAlbedo);
      auto pos = r.vec(o, "position_mm", {0, 0, 0}, 2, 3);
      pos.resize(3, 0.0);
      const double yaw = r.num(o, "yaw_deg", 0);
      if (type == "box") {
        auto sz = r.vec(o, "size_mm", {}, 3, 3);
        if (sz.empty()) r.fail("box needs size_mm");
        s.objects.push_back(
            make_box(Vec3(sz[0], sz[1], sz[2]), Vec3(pos[0], pos[1], pos[2]),
                     rotation_ypr(yaw, r.num(o, "pitch_deg", 0), r.num(o, "roll_deg", 0)), alb));
      } else if (type == "cylinder_section") {
        s.objects.push_back(make_cylinder_section(r.num(o, "width_mm", 0), r.num(o, "length_mm", 0),
                                                  r.num(o, "height_mm", 0), Vec2(pos[0], pos[1]),
                                                  yaw, alb));
      } else if (type == "heightmap") {
        auto sz = r.vec(o, "size_mm", {}, 2, 2);
        if (sz.empty()) r.fail("heightmap needs size_mm");
        const double h = r.num(o, "height_mm", 0);
        const std::string png = r.str(o, "png", "");
        const std::string shape = r.str(o, "shape", "");
        std::vector<float> grid;
        int cols = 0, rows = 0;
        if (!png.empty()) {
          const std::string file = png[0] == '/' ? png : dir_of(path) + "/" + png;
          cv::Mat img = cv::imread(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
          if (img.empty()) r.fail("cannot read height map " + file);
          const double full = img.depth() == CV_16U ? 65535.0 : 255.0;
          cols = img.cols;
          rows = img.rows;
          grid.resize(static_cast<size_t>(cols) * rows);
          cv::Mat f;
          img.convertTo(f, CV_32F, h / full);
          // Image row 0 is the far (+y) edge, as the camera sees the scene from above.
          for (int y = 0; y < rows; ++y)
            for (int x = 0; x < cols; ++x)
              grid[static_cast<size_t>(rows - 1 - y) * cols + x] = f.at<float>(y, x);
        } else if (shape == "mountain") {
          grid = mountain_heights(sz[0], sz[1], h, d::kHeightmapCellMm, cols, rows);
        } else if (shape == "mouse") {
          grid = mouse_heights(sz[0], sz[1], h, d::kHeightmapCellMm, cols, rows);
        } else {
          r.fail("heightmap needs png or shape (mountain, mouse)");
        }
        s.objects.push_back(make_heightmap(std::move(grid), cols, rows, sz[0], sz[1],
                                           Vec2(pos[0], pos[1]), yaw, alb));
      } else {
        r.fail("unknown object type '" + type + "'");
      }
    }
  }
  return s;
}

std::vector<std::pair<std::string, std::string>> builtin_scenes() {
  return {
      {"cuboid", "(a) 40x100x15.6 mm cuboid, edges along the axes, static module (Fig. 4.9)"},
      {"cuboid_oblique", "(b) the cuboid placed obliquely, some spots occluded (Fig. 4.10)"},
      {"curved", "(c) 105x150x24 mm curved-surface object, static module (Fig. 4.11)"},
      {"cuboid_moving",
       "(d) scene (b), module passing over it at 0.6 m/s (eval --speeds sweeps 0.0-1.0; "
       "Fig. 4.12-4.14)"},
      {"arc_orbit",
       "(e) arc orbit r = 34 cm, 2.4 s cycle, over 16 and 11 mm cuboids, a 24 mm mould and a "
       "35 mm mouse (Fig. 4.15-4.17)"},
  };
}

Scene builtin_scene(const std::string& name) {
  Scene s;
  s.name = name;
  for (const auto& [n, desc] : builtin_scenes())
    if (n == name) s.description = desc;
  if (s.description.empty()) throw std::invalid_argument("unknown built-in scene '" + name + "'");
  const Vec3 cuboid(d::kCuboidWidthMm, d::kCuboidLengthMm, d::kCuboidHeightMm);
  if (name == "cuboid") {
    // "All of the spots observable" (seed 4.3.2, Fig. 4.9): centred on a spot column, the
    // 40 mm cuboid's long edges fall in the gaps between columns (about 1.4 mm from the nearest
    // column centre, wider than a large spot's half width), so no spot straddles them.
    const Module m(s.module);
    const host::PatternParams pp = host_pattern_params(s);
    const cv::Point2d c = host::spot_center(pp, pp.spots_x / 2, pp.spots_y / 2);
    const Vec3 pc = m.projector.centre();
    const Vec3 dir = m.projector.R.transpose() * m.projector.K.inverse() * Vec3(c.x, c.y, 1);
    const double x = (pc + dir * (-pc.z() / dir.z())).x();
    s.objects.push_back(make_box(cuboid, Vec3(x, 0, 0), Mat3::Identity(), d::kObjectAlbedo));
  } else if (name == "cuboid_oblique" || name == "cuboid_moving") {
    s.objects.push_back(make_box(cuboid, Vec3::Zero(), rotation_ypr(d::kCuboidObliqueYawDeg, 0, 0),
                                 d::kObjectAlbedo));
    constexpr double kDemoSpeedMps = 0.6;  // scripts/demo.sh's default run
    constexpr int kMovingFrames = 120;     // 2 full ID windows plus the mode filter's span
    if (name == "cuboid_moving") {
      s.set_speed(kDemoSpeedMps);
      s.frames = kMovingFrames;
    }
  } else if (name == "curved") {
    s.objects.push_back(make_cylinder_section(d::kCurvedWidthMm, d::kCurvedLengthMm,
                                              d::kCurvedHeightMm, Vec2::Zero(), 0,
                                              d::kObjectAlbedo));
  } else if (name == "arc_orbit") {
    Motion& m = s.motion;
    m.type = Motion::Type::Arc;
    m.radius_mm = d::kArcRadiusMm;
    m.period_s = d::kArcPeriodS;
    m.mid_angle_deg = -90;  // mid-swing the module is at the world origin
    m.half_angle_deg = d::kArcHalfAngleDeg;
    m.centre_mm = Vec2(0, d::kArcRadiusMm);
    s.frames = static_cast<int>(std::lround(d::kArcPeriodS * s.fps));
    // The objects sit under the arc, in the order the (7, 7)-th spot meets them in Fig. 4.17
    // (35, 16, 24, 11 mm); footprints are our choice.
    const double angles[] = {-0.9, -0.3, 0.3, 0.9};  // fractions of the swing amplitude
    auto at = [&](double frac) {
      const double a = (m.mid_angle_deg + frac * m.half_angle_deg) * M_PI / 180;
      return Vec2(m.centre_mm.x() + m.radius_mm * std::cos(a),
                  m.centre_mm.y() + m.radius_mm * std::sin(a));
    };
    const double cell = d::kHeightmapCellMm;
    constexpr double kMouseW = 60, kMouseL = 100, kMouldW = 60, kMouldL = 60;
    constexpr double kBoxW = 30, kBoxL = 40;
    int c = 0, r = 0;
    auto mouse = mouse_heights(kMouseW, kMouseL, d::kArcMouseMm, cell, c, r);
    s.objects.push_back(
        make_heightmap(mouse, c, r, kMouseW, kMouseL, at(angles[0]), 0, d::kObjectAlbedo));
    const Vec2 b1 = at(angles[1]);
    s.objects.push_back(make_box(Vec3(kBoxW, kBoxL, d::kArcCuboidTallMm), Vec3(b1.x(), b1.y(), 0),
                                 Mat3::Identity(), d::kObjectAlbedo));
    auto mould = mountain_heights(kMouldW, kMouldL, d::kArcMouldMm, cell, c, r);
    s.objects.push_back(
        make_heightmap(mould, c, r, kMouldW, kMouldL, at(angles[2]), 0, d::kObjectAlbedo));
    const Vec2 b2 = at(angles[3]);
    s.objects.push_back(make_box(Vec3(kBoxW, kBoxL, d::kArcCuboidLowMm), Vec3(b2.x(), b2.y(), 0),
                                 Mat3::Identity(), d::kObjectAlbedo));
  }
  return s;
}

Scene resolve_scene(const std::string& file_or_name) {
  for (const auto& [n, desc] : builtin_scenes())
    if (n == file_or_name) return builtin_scene(n);
  if (!std::ifstream(file_or_name))
    throw std::runtime_error(
        "'" + file_or_name +
        "' is neither a built-in scene (blinkspot scenes) nor a readable file");
  return load_scene(file_or_name);
}

}  // namespace blinkspot::scene
