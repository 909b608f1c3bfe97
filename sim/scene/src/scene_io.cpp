// scene_io.cpp: scene defaults, module motion, scene files and the built-in scenes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/host/file_storage.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/params.hpp"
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

// Limits of scene files (docs/scene.md, section 3). The camera is bounded by the pipeline's
// largest frame (params.hpp, kLargestMaxWidth x kLargestMaxHeight): larger frames could not be
// processed anyway, and 100000 x 100000 would try to allocate tens of GB. Supersampling costs
// supersample^2 rays per pixel: 16 (256 rays) is already far past the renderer's converged
// 8 x 8 (docs/results/renderer.md); 100000 would never finish.
constexpr int kMaxCameraSide = 2048;
constexpr int kMaxSupersample = 16;
constexpr int kMaxThreads = 256;
constexpr double kMaxBlurSigmaPx = 50;  // a 301-pixel kernel: already blurs every spot away
constexpr int kMaxGrayBits = 16;        // 2^16 rows, far beyond the largest projector
constexpr int kMaxFrames = 1000000;

// One scene file. Every error names the file and the key ("s.yaml: render.supersample = 0 is
// outside 1..16"); unknown keys are errors, so that a typo is not silently lost.
struct Reader {
  std::string file;
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": " + what);
  }
  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string text(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  // `n` must be a map whose keys are all in `known`.
  void keys(const cv::FileNode& n, const std::string& where,
            const std::vector<std::string>& known) const {
    if (!n.isMap())
      fail((where.empty() ? std::string("the file") : "'" + where + "'") +
           " must be a map of key: value");
    for (const auto& e : n) {
      const std::string k = e.name();
      if (std::find(known.begin(), known.end(), k) != known.end()) continue;
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      fail(join(where, k) + " is not a known key (known: " + list + ")");
    }
  }
  double num(const cv::FileNode& n, const std::string& where, const char* key, double def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isReal() && !v.isInt()) fail(join(where, key) + " must be a number");
    const double x = v.real();
    if (!std::isfinite(x)) fail(join(where, key) + " must be a finite number");
    return x;
  }
  // A number with lo <= x <= hi (lo excluded when `above` is set).
  double num(const cv::FileNode& n, const std::string& where, const char* key, double def,
             double lo, double hi, bool above = false) const {
    const double x = num(n, where, key, def);
    if ((above ? !(x > lo) : !(x >= lo)) || !(x <= hi))
      fail(join(where, key) + " = " + text(x) + " must be " +
           (above ? "above " + text(lo) : "at least " + text(lo)) +
           (std::isinf(hi) ? std::string() : " and at most " + text(hi)));
    return x;
  }
  double positive(const cv::FileNode& n, const std::string& where, const char* key,
                  double def) const {
    return num(n, where, key, def, 0, HUGE_VAL, true);
  }
  int integer(const cv::FileNode& n, const std::string& where, const char* key, int def, int lo,
              int hi) const {
    const double x = num(n, where, key, def);
    if (x != std::floor(x) || x < lo || x > hi)
      fail(join(where, key) + " = " + text(x) + " must be an integer in " + std::to_string(lo) +
           ".." + std::to_string(hi));
    return static_cast<int>(x);
  }
  bool flag(const cv::FileNode& n, const std::string& where, const char* key, bool def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (v.isString()) {
      const std::string t = v.string();
      if (t == "true" || t == "yes" || t == "on") return true;
      if (t == "false" || t == "no" || t == "off") return false;
    } else if (v.isInt()) {
      return static_cast<int>(v) != 0;
    }
    fail(join(where, key) + " must be true/false (or 1/0)");
  }
  std::string str(const cv::FileNode& n, const std::string& where, const char* key,
                  const std::string& def) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isString()) fail(join(where, key) + " must be a string");
    return static_cast<std::string>(v);
  }
  std::vector<double> vec(const cv::FileNode& n, const std::string& where, const char* key,
                          std::vector<double> def, size_t min_len, size_t max_len) const {
    const cv::FileNode v = n[key];
    if (v.empty()) return def;
    if (!v.isSeq()) fail(join(where, key) + " must be a list");
    std::vector<double> out;
    for (const auto& e : v) {
      if (!e.isReal() && !e.isInt()) fail(join(where, key) + " must be a list of numbers");
      out.push_back(e.real());
      if (!std::isfinite(out.back())) fail(join(where, key) + " must hold finite numbers");
    }
    if (out.size() < min_len || out.size() > max_len)
      fail(join(where, key) + " has " + std::to_string(out.size()) + " numbers, needs " +
           (min_len == max_len ? std::to_string(min_len)
                               : std::to_string(min_len) + " to " + std::to_string(max_len)));
    return out;
  }
  double albedo(const cv::FileNode& n, const std::string& where, double def) const {
    return num(n, where, "albedo", def, 0, 1);
  }
};

std::string slurp(const std::string& path) {
  // (a directory opens as a stream that reads nothing: it would pass for an empty scene file)
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::runtime_error(path + ": is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read scene file " + path);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read scene file " + path);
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
  host::check_unique_keys(root, path);
  Scene s;
  if (root.empty() || root.isNone()) return s;
  r.keys(root, "",
         {"name", "description", "frames", "fps", "module", "render", "pattern", "motion",
          "materials", "plane", "objects"});
  s.name = r.str(root, "", "name", path);
  s.description = r.str(root, "", "description", "");
  s.frames = r.integer(root, "", "frames", s.frames, 1, kMaxFrames);
  s.fps = r.positive(root, "", "fps", s.fps);

  const cv::FileNode m = root["module"];
  if (!m.empty()) {
    const std::string w = "module";
    r.keys(
        m, w,
        {"height_mm", "baseline_mm", "axial_mm", "camera_width", "camera_height", "camera_focal_mm",
         "camera_pixel_mm", "projector_width", "projector_height", "projector_fx", "projector_fy"});
    ModuleParams& p = s.module;
    p.height_mm = r.positive(m, w, "height_mm", p.height_mm);
    p.baseline_mm = r.num(m, w, "baseline_mm", p.baseline_mm);
    p.axial_mm = r.num(m, w, "axial_mm", p.axial_mm);
    p.camera_width = r.integer(m, w, "camera_width", p.camera_width, kMinWidth, kMaxCameraSide);
    p.camera_height = r.integer(m, w, "camera_height", p.camera_height, kMinHeight, kMaxCameraSide);
    p.camera_focal_mm = r.positive(m, w, "camera_focal_mm", p.camera_focal_mm);
    p.camera_pixel_mm = r.positive(m, w, "camera_pixel_mm", p.camera_pixel_mm);
    p.projector_width =
        r.integer(m, w, "projector_width", p.projector_width, 1, host::kMaxProjectorSide);
    p.projector_height =
        r.integer(m, w, "projector_height", p.projector_height, 1, host::kMaxProjectorSide);
    p.projector_fx = r.positive(m, w, "projector_fx", p.projector_fx);
    p.projector_fy = r.positive(m, w, "projector_fy", p.projector_fy);
    if (p.camera_width % kPixelsPerBeat || p.camera_height % kCellSize)
      r.fail("module.camera_width x camera_height = " + std::to_string(p.camera_width) + "x" +
             std::to_string(p.camera_height) +
             ": camera size must be multiples of 4 (the pipeline's beats and cells)");
  }
  const cv::FileNode rn = root["render"];
  if (!rn.empty()) {
    const std::string w = "render";
    r.keys(rn, w,
           {"supersample", "edge_supersample", "projector_gain_dn", "ambient_dn", "noise_sigma_dn",
            "blur_sigma_px", "depth_step_mm", "seed", "threads"});
    RenderParams& p = s.render;
    p.supersample = r.integer(rn, w, "supersample", p.supersample, 1, kMaxSupersample);
    p.edge_supersample =
        r.integer(rn, w, "edge_supersample", p.edge_supersample, 1, kMaxSupersample);
    p.projector_gain_dn = r.positive(rn, w, "projector_gain_dn", p.projector_gain_dn);
    p.ambient_dn = r.num(rn, w, "ambient_dn", p.ambient_dn, 0, HUGE_VAL);
    p.noise_sigma_dn = r.num(rn, w, "noise_sigma_dn", p.noise_sigma_dn, 0, HUGE_VAL);
    p.blur_sigma_px = r.num(rn, w, "blur_sigma_px", p.blur_sigma_px, 0, kMaxBlurSigmaPx);
    p.depth_step_mm = r.num(rn, w, "depth_step_mm", p.depth_step_mm, 0, HUGE_VAL);
    const double seed = r.num(rn, w, "seed", p.seed, 0, 4294967295.0);
    if (seed != std::floor(seed)) r.fail("render.seed must be an integer");
    p.seed = static_cast<unsigned>(seed);
    p.threads = r.integer(rn, w, "threads", p.threads, 0, kMaxThreads);
  }
  const cv::FileNode pn = root["pattern"];
  if (!pn.empty()) {
    const std::string w = "pattern";
    r.keys(pn, w,
           {"type", "spots_x", "spots_y", "interval_x", "interval_y", "w_large", "w_small",
            "gray_bits"});
    PatternSpec& p = s.pattern;
    p.type = r.str(pn, w, "type", p.type);
    if (p.type != "bsp" && p.type != "msp" && p.type != "gs")
      r.fail("pattern.type must be bsp, msp or gs (is '" + p.type + "')");
    constexpr int kBig = 1000000;
    p.spots_x = r.integer(pn, w, "spots_x", p.spots_x, 1, host::kMaxSpotsPerAxis);
    p.spots_y = r.integer(pn, w, "spots_y", p.spots_y, 1, host::kMaxSpotsPerAxis);
    p.interval_x = r.integer(pn, w, "interval_x", p.interval_x, 0, kBig);
    p.interval_y = r.integer(pn, w, "interval_y", p.interval_y, 0, kBig);
    p.w_large = r.integer(pn, w, "w_large", p.w_large, 0, kBig);
    p.w_small = r.integer(pn, w, "w_small", p.w_small, 0, kBig);
    p.gray_bits = r.integer(pn, w, "gray_bits", p.gray_bits, 1, kMaxGrayBits);
  }
  // The pattern against the projector (after both sections): spots inside the image, not
  // touching; the Gray code long enough for every projector row.
  if (s.pattern.type == "gs") {
    if ((1 << s.pattern.gray_bits) < s.module.projector_height)
      r.fail("pattern.gray_bits = " + std::to_string(s.pattern.gray_bits) +
             " is too small to code every one of the " + std::to_string(s.module.projector_height) +
             " projector rows");
  } else {
    try {
      (void)host_pattern_params(s);  // validates the spot layout against the projector
    } catch (const std::invalid_argument& e) {
      r.fail(std::string("pattern: ") + e.what());
    }
  }
  const cv::FileNode mo = root["motion"];
  if (!mo.empty()) {
    const std::string w = "motion";
    Motion& p = s.motion;
    if (!mo.isMap()) r.fail("'motion' must be a map of key: value");
    const std::string type = r.str(mo, w, "type", "static");
    auto st = r.vec(mo, w, "start_mm", {0, 0}, 2, 2);
    p.start_mm = Vec2(st[0], st[1]);
    if (type == "static") {
      r.keys(mo, w, {"type", "start_mm"});
      p.type = Motion::Type::Static;
    } else if (type == "linear") {
      r.keys(mo, w, {"type", "start_mm", "speed_mps", "velocity_mps", "centred"});
      p.type = Motion::Type::Linear;
      if (!mo["speed_mps"].empty()) {
        if (!mo["velocity_mps"].empty()) r.fail("motion: give speed_mps or velocity_mps, not both");
        p.velocity_mps = Vec2(r.num(mo, w, "speed_mps", 0), 0);
      } else {
        auto v = r.vec(mo, w, "velocity_mps", {0, 0}, 2, 2);
        p.velocity_mps = Vec2(v[0], v[1]);
      }
      p.centred = r.flag(mo, w, "centred", true);
    } else if (type == "arc") {
      r.keys(mo, w,
             {"type", "start_mm", "centre_mm", "radius_mm", "period_s", "mid_angle_deg",
              "half_angle_deg"});
      p.type = Motion::Type::Arc;
      auto c = r.vec(mo, w, "centre_mm", {0, d::kArcRadiusMm}, 2, 2);
      p.centre_mm = Vec2(c[0], c[1]);
      p.radius_mm = r.positive(mo, w, "radius_mm", d::kArcRadiusMm);
      p.period_s = r.positive(mo, w, "period_s", d::kArcPeriodS);
      p.mid_angle_deg = r.num(mo, w, "mid_angle_deg", -90);
      p.half_angle_deg = r.num(mo, w, "half_angle_deg", d::kArcHalfAngleDeg);
    } else {
      r.fail("motion.type must be static, linear or arc (is '" + type + "')");
    }
  }
  // Materials: named albedos that objects refer to.
  std::map<std::string, double> materials;
  const cv::FileNode mats = root["materials"];
  if (!mats.empty()) {
    if (!mats.isMap()) r.fail("'materials' must be a map of name -> {albedo}");
    for (const auto& e : mats) {
      const std::string w = "materials." + e.name();
      r.keys(e, w, {"albedo"});
      materials[e.name()] = r.albedo(e, w, d::kObjectAlbedo);
    }
  }
  auto albedo_of = [&](const cv::FileNode& n, const std::string& w, double def) {
    const std::string mat = r.str(n, w, "material", "");
    if (!mat.empty()) {
      if (!n["albedo"].empty()) r.fail(w + ": give material or albedo, not both");
      auto it = materials.find(mat);
      if (it == materials.end()) r.fail(w + ".material: unknown material '" + mat + "'");
      return it->second;
    }
    return r.albedo(n, w, def);
  };
  const cv::FileNode plane = root["plane"];
  if (!plane.empty()) {
    r.keys(plane, "plane", {"albedo", "material"});
    s.plane_albedo = albedo_of(plane, "plane", s.plane_albedo);
  }
  const cv::FileNode objs = root["objects"];
  if (!objs.empty()) {
    if (!objs.isSeq()) r.fail("'objects' must be a list");
    int index = 0;
    for (const auto& o : objs) {
      const std::string w = "objects[" + std::to_string(index++) + "]";
      if (!o.isMap()) r.fail(w + " must be a map of key: value");
      const std::string type = r.str(o, w, "type", "");
      const std::vector<std::string> common = {"type", "material", "albedo", "position_mm",
                                               "yaw_deg"};
      auto with = [&](std::vector<std::string> more) {
        more.insert(more.end(), common.begin(), common.end());
        return more;
      };
      if (type == "box") {
        r.keys(o, w, with({"size_mm", "pitch_deg", "roll_deg"}));
      } else if (type == "cylinder_section") {
        r.keys(o, w, with({"width_mm", "length_mm", "height_mm"}));
      } else if (type == "heightmap") {
        r.keys(o, w, with({"size_mm", "height_mm", "png", "shape"}));
      } else {
        r.fail(w + ": unknown object type '" + type + "' (box, cylinder_section, heightmap)");
      }
      const double alb = albedo_of(o, w, d::kObjectAlbedo);
      auto pos = r.vec(o, w, "position_mm", {0, 0, 0}, 2, 3);
      pos.resize(3, 0.0);
      const double yaw = r.num(o, w, "yaw_deg", 0);
      // The object constructors' own checks, with the file and the object named.
      try {
        if (type == "box") {
          auto sz = r.vec(o, w, "size_mm", {}, 3, 3);
          if (sz.empty()) r.fail(w + ": box needs size_mm");
          for (double v : sz)
            if (!(v > 0)) r.fail(w + ".size_mm: every size must be positive");
          s.objects.push_back(make_box(
              Vec3(sz[0], sz[1], sz[2]), Vec3(pos[0], pos[1], pos[2]),
              rotation_ypr(yaw, r.num(o, w, "pitch_deg", 0), r.num(o, w, "roll_deg", 0)), alb));
        } else if (type == "cylinder_section") {
          const double width = r.positive(o, w, "width_mm", 0);
          const double length = r.positive(o, w, "length_mm", 0);
          const double height = r.positive(o, w, "height_mm", 0);
          if (height > width / 2) r.fail(w + ": cylinder section needs height_mm <= width_mm / 2");
          s.objects.push_back(
              make_cylinder_section(width, length, height, Vec2(pos[0], pos[1]), yaw, alb));
        } else {
          auto sz = r.vec(o, w, "size_mm", {}, 2, 2);
          if (sz.empty()) r.fail(w + ": heightmap needs size_mm");
          for (double v : sz)
            if (!(v > 0)) r.fail(w + ".size_mm: every size must be positive");
          const double h = r.num(o, w, "height_mm", 0, 0, HUGE_VAL);
          const std::string png = r.str(o, w, "png", "");
          const std::string shape = r.str(o, w, "shape", "");
          if (!png.empty() && !shape.empty()) r.fail(w + ": give png or shape, not both");
          std::vector<float> grid;
          int cols = 0, rows = 0;
          if (!png.empty()) {
            const std::string file = png[0] == '/' ? png : dir_of(path) + "/" + png;
            cv::Mat img = cv::imread(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
            if (img.empty()) r.fail(w + ".png: cannot read height map " + file);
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
            r.fail(w + ": heightmap needs png or shape (mountain, mouse)");
          }
          s.objects.push_back(make_heightmap(std::move(grid), cols, rows, sz[0], sz[1],
                                             Vec2(pos[0], pos[1]), yaw, alb));
        }
      } catch (const std::invalid_argument& e) {
        r.fail(w + ": " + e.what());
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
