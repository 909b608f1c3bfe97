// scene.hpp: what the simulator renders. Objects on the level plane, their materials, the
// module's motion, the projector pattern and the sequence; loaded from JSON/YAML scene files
// (docs/scene.md) or taken from the built-ins that reproduce the seed's section 4.3.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "blinkspot/scene/geometry.hpp"

namespace blinkspot::scene {

// The surface id of the level plane. A height map's top surface shares it: the map is the
// level plane raised in place (0 outside its footprint and wherever its heights are 0), so the
// border of its footprint, where nothing changes, is no surface boundary to resolve.
inline constexpr int kLevelPlaneSurface = 0;

// A ray hit: parameter t along the (unnormalised) direction, a surface id unique per object face
// (the renderer interpolates only inside one surface of one albedo), the unit normal and the
// albedo.
struct Hit {
  double t = 0;
  int surface = -1;
  Vec3 normal = Vec3::UnitZ();
  double albedo = 0;
};

// An object standing on the level plane, in world coordinates (mm). Implementations: box,
// cylinder section, height map (objects.cpp).
class Object {
 public:
  virtual ~Object() = default;
  // Nearest hit with 0 < t < t_max of the ray o + t d; false if none.
  virtual bool intersect(const Vec3& o, const Vec3& d, double t_max, Hit& hit) const = 0;
  // Axis-aligned world bounds, used to cull rays in image space.
  virtual void bounds(Vec3& lo, Vec3& hi) const = 0;
  // Points whose convex hull contains the object (default: the corners of its bounds); the
  // renderer culls rays against their projected hull.
  virtual std::vector<Vec3> hull_points() const;
  int surface_base = 0;  // set by the scene: this object's first surface id
};

// Rotation about z by yaw, then about the rotated y by pitch, then x by roll (degrees).
Mat3 rotation_ypr(double yaw_deg, double pitch_deg, double roll_deg);

// A box of size (sx, sy, sz) whose bottom face centre is at `base`, rotated about that point.
std::shared_ptr<Object> make_box(const Vec3& size, const Vec3& base, const Mat3& rot,
                                 double albedo);
// A circular-cylinder section: chord `width` across x (local), `length` along local y,
// `height` at the crest, standing on z = 0 at `centre`, rotated by yaw about z.
std::shared_ptr<Object> make_cylinder_section(double width, double length, double height,
                                              const Vec2& centre, double yaw_deg, double albedo);
// A height field over a width x length footprint (local x, y), heights in mm sampled on a
// row-major grid (rows along local y), bilinear in between; 0 outside the footprint.
std::shared_ptr<Object> make_heightmap(std::vector<float> heights, int cols, int rows, double width,
                                       double length, const Vec2& centre, double yaw_deg,
                                       double albedo);
// Procedural height grids for the arc-orbit scene (seed 4.3.4, Fig. 4.15): a mountain-shaped
// mould and a computer-mouse-like shape, `height` tall over width x length.
std::vector<float> mountain_heights(double width, double length, double height, double cell,
                                    int& cols, int& rows);
std::vector<float> mouse_heights(double width, double length, double height, double cell, int& cols,
                                 int& rows);

struct RenderParams {
  int supersample;
  int edge_supersample;
  double projector_gain_dn;
  double ambient_dn;
  double noise_sigma_dn;
  double blur_sigma_px;
  double depth_step_mm;
  unsigned seed;
  int threads = 1;
  RenderParams();
};

struct Motion {
  enum class Type { Static, Linear, Arc } type = Type::Static;
  Vec2 start_mm = Vec2::Zero();      // static / linear: module offset at t = 0
  Vec2 velocity_mps = Vec2::Zero();  // linear
  bool centred = true;  // linear: start so that the module is above the origin mid-sequence
  Vec2 centre_mm = Vec2::Zero();  // arc: centre of the circle
  double radius_mm = 0;           // arc
  double period_s = 0;            // arc: one left-right-left swing
  double mid_angle_deg = 0;       // arc: angle of the swing's middle (module at centre + r e)
  double half_angle_deg = 0;      // arc: swing amplitude
  // Module offset (world position of the module frame's origin) at time t of a sequence of
  // `duration` seconds.
  Vec3 offset(double t, double duration) const;
};

struct PatternSpec {
  std::string type = "bsp";                                        // bsp, msp or gs
  int spots_x, spots_y, interval_x, interval_y, w_large, w_small;  // as host::PatternParams
  int gray_bits;
  PatternSpec();
};

struct Scene {
  std::string name;
  std::string description;
  ModuleParams module;
  RenderParams render;
  Motion motion;
  PatternSpec pattern;
  int frames;
  double fps;
  double plane_albedo;
  std::vector<std::shared_ptr<Object>> objects;
  // For the accuracy figures: the heights a correct point can have (seed 4.3.3 counts a point
  // inaccurate by its distance to the true surface; we use the surface along its camera ray).
  Scene();
  double duration() const { return frames / fps; }
  // Sets the linear speed (m/s) along the camera's X_c axis (seed 4.3.3), keeping it centred.
  void set_speed(double mps);
};

// Parses a scene file (JSON, or YAML with or without the %YAML header). Throws
// std::runtime_error naming the file and the bad key.
Scene load_scene(const std::string& path);
// The built-in scenes: name and one-line description.
std::vector<std::pair<std::string, std::string>> builtin_scenes();
// Throws std::invalid_argument for an unknown name.
Scene builtin_scene(const std::string& name);
// A built-in name or a file path.
Scene resolve_scene(const std::string& file_or_name);

}  // namespace blinkspot::scene
