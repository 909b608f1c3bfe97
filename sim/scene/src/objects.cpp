// objects.cpp: ray intersection for the scene's solids. Each works in its own local frame so
// that poses cost one rotation per ray.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "blinkspot/scene/defaults.hpp"
#include "blinkspot/scene/scene.hpp"

namespace blinkspot::scene {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegToRad = M_PI / 180.0;
// Hits closer than this (in t) are self-intersections of a ray leaving a surface.
constexpr double kMinT = 1e-9;

// Slab test against [lo, hi]; returns the entry/exit parameters.
bool slab(const Vec3& o, const Vec3& d, const Vec3& lo, const Vec3& hi, double& t0, double& t1,
          int& axis0, int& axis1) {
  t0 = -kInf;
  t1 = kInf;
  axis0 = axis1 = 0;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double n = (lo[a] - o[a]) / d[a], f = (hi[a] - o[a]) / d[a];
    if (n > f) std::swap(n, f);
    if (n > t0) t0 = n, axis0 = a;
    if (f < t1) t1 = f, axis1 = a;
  }
  return t0 <= t1 && t1 > kMinT;
}

void rotated_bounds(const Mat3& rot, const Vec3& origin, const Vec3& lo, const Vec3& hi, Vec3& wlo,
                    Vec3& whi) {
  wlo = Vec3::Constant(kInf);
  whi = Vec3::Constant(-kInf);
  for (int c = 0; c < 8; ++c) {
    const Vec3 p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    const Vec3 w = origin + rot * p;
    wlo = wlo.cwiseMin(w);
    whi = whi.cwiseMax(w);
  }
}

class Box final : public Object {
 public:
  Box(const Vec3& size, const Vec3& base, const Mat3& rot, double albedo)
      : half_(size / 2), base_(base), rot_(rot), inv_(rot.transpose()), albedo_(albedo) {
    if ((size.array() <= 0).any()) throw std::invalid_argument("box size must be positive");
  }
  bool intersect(const Vec3& o, const Vec3& d, double t_max, Hit& hit) const override {
    // Local frame: origin at the box centre.
    const Vec3 lo = inv_ * (o - base_) - Vec3(0, 0, half_.z());
    const Vec3 ld = inv_ * d;
    double t0, t1;
    int a0, a1;
    if (!slab(lo, ld, -half_, half_, t0, t1, a0, a1)) return false;
    // A ray starting inside (a shadow ray from a surface point) exits: no occluding hit.
    if (t0 <= kMinT || t0 >= t_max) return false;
    Vec3 n = Vec3::Zero();
    n[a0] = ld[a0] > 0 ? -1 : 1;
    hit.t = t0;
    hit.surface = surface_base + a0 * 2 + (n[a0] > 0);
    hit.normal = rot_ * n;
    hit.albedo = albedo_;
    return true;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    rotated_bounds(rot_, base_ + rot_ * Vec3(0, 0, half_.z()), -half_, half_, lo, hi);
  }
  std::vector<Vec3> hull_points() const override {
    std::vector<Vec3> out;
    const Vec3 c = base_ + rot_ * Vec3(0, 0, half_.z());
    for (int i = 0; i < 8; ++i)
      out.push_back(c + rot_ * Vec3((i & 1) ? half_.x() : -half_.x(),
                                    (i & 2) ? half_.y() : -half_.y(),
                                    (i & 4) ? half_.z() : -half_.z()));
    return out;
  }

 private:
  Vec3 half_, base_;
  Mat3 rot_, inv_;
  double albedo_;
};

class CylinderSection final : public Object {
 public:
  CylinderSection(double width, double length, double height, const Vec2& centre, double yaw,
                  double albedo)
      : half_w_(width / 2), half_l_(length / 2), height_(height), albedo_(albedo) {
    if (width <= 0 || length <= 0 || height <= 0 || height > width / 2)
      throw std::invalid_argument("cylinder section needs 0 < height <= width / 2");
    // Circle through (+-w/2, 0) and (0, h).
    radius_ = (half_w_ * half_w_ + height * height) / (2 * height);
    zc_ = height - radius_;
    rot_ = rotation_ypr(yaw, 0, 0);
    inv_ = rot_.transpose();
    centre_ = Vec3(centre.x(), centre.y(), 0);
  }
  bool intersect(const Vec3& o, const Vec3& d, double t_max, Hit& hit) const override {
    const Vec3 lo = inv_ * (o - centre_);
    const Vec3 ld = inv_ * d;
    double best = t_max;
    int surf = -1;
    Vec3 n;
    // Curved surface: (x)^2 + (z - zc)^2 = R^2, z >= 0, |y| <= L/2.
    const double a = ld.x() * ld.x() + ld.z() * ld.z();
    const double b = 2 * (lo.x() * ld.x() + (lo.z() - zc_) * ld.z());
    const double c = lo.x() * lo.x() + (lo.z() - zc_) * (lo.z() - zc_) - radius_ * radius_;
    const double disc = b * b - 4 * a * c;
    if (a > 0 && disc >= 0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / (2 * a), (-b + s) / (2 * a)}) {
        if (t <= kMinT || t >= best) continue;
        const Vec3 p = lo + t * ld;
        if (p.z() < 0 || std::abs(p.y()) > half_l_) continue;
        best = t;
        surf = 0;
        n = Vec3(p.x(), 0, p.z() - zc_) / radius_;
        break;
      }
    }
    // End caps y = +-L/2 inside the circular segment.
    if (ld.y() != 0) {
      for (int side : {-1, 1}) {
        const double t = (side * half_l_ - lo.y()) / ld.y();
        if (t <= kMinT || t >= best) continue;
        const Vec3 p = lo + t * ld;
        if (p.z() < 0 || p.x() * p.x() + (p.z() - zc_) * (p.z() - zc_) > radius_ * radius_)
          continue;
        best = t;
        surf = side > 0 ? 2 : 1;
        n = Vec3(0, side, 0);
      }
    }
    if (surf < 0) return false;
    hit.t = best;
    hit.surface = surface_base + surf;
    hit.normal = rot_ * n;
    hit.albedo = albedo_;
    return true;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    rotated_bounds(rot_, centre_, Vec3(-half_w_, -half_l_, 0), Vec3(half_w_, half_l_, height_), lo,
                   hi);
  }

 private:
  double half_w_, half_l_, height_, albedo_, radius_, zc_;
  Mat3 rot_, inv_;
  Vec3 centre_;
};

class Heightmap final : public Object {
 public:
  Heightmap(std::vector<float> h, int cols, int rows, double width, double length,
            const Vec2& centre, double yaw, double albedo)
      : h_(std::move(h)), cols_(cols), rows_(rows), albedo_(albedo) {
    if (cols < 2 || rows < 2 || static_cast<int>(h_.size()) != cols * rows || width <= 0 ||
        length <= 0)
      throw std::invalid_argument("height map needs a grid of at least 2 x 2 and a footprint");
    half_ = Vec2(width / 2, length / 2);
    cell_ = Vec2(width / (cols - 1), length / (rows - 1));
    inv_cell_ = cell_.cwiseInverse();
    hmax_ = std::max(1e-6, static_cast<double>(*std::max_element(h_.begin(), h_.end())));
    rot_ = rotation_ypr(yaw, 0, 0);
    inv_ = rot_.transpose();
    centre_ = Vec3(centre.x(), centre.y(), 0);
  }
  double height(double x, double y) const {
    const double gx = (x + half_.x()) * inv_cell_.x(), gy = (y + half_.y()) * inv_cell_.y();
    if (gx < 0 || gy < 0 || gx > cols_ - 1 || gy > rows_ - 1) return 0;
    const int ix = std::min(static_cast<int>(gx), cols_ - 2);
    const int iy = std::min(static_cast<int>(gy), rows_ - 2);
    const double fx = gx - ix, fy = gy - iy;
    const float* r0 = &h_[static_cast<size_t>(iy) * cols_ + ix];
    const float* r1 = r0 + cols_;
    return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
  }
  bool intersect(const Vec3& o, const Vec3& d, double t_max, Hit& hit) const override {
    const Vec3 lo = inv_ * (o - centre_);
    const Vec3 ld = inv_ * d;
    double t0, t1;
    int a0, a1;
    if (!slab(lo, ld, Vec3(-half_.x(), -half_.y(), 0), Vec3(half_.x(), half_.y(), hmax_), t0, t1,
              a0, a1))
      return false;
    t0 = std::max(t0, kMinT);
    t1 = std::min(t1, t_max);
    if (t0 >= t1) return false;
    auto f = [&](double t) {
      const Vec3 p = lo + t * ld;
      return p.z() - height(p.x(), p.y());
    };
    // Step so that neither the footprint nor the height moves more than a fraction of a cell.
    const double step_len = std::min(cell_.x(), cell_.y()) / defaults::kHeightmapStepsPerCell;
    // A height field only changes with x, y: a near-vertical ray crosses few cells however
    // tall the object is, so the step is bounded by the horizontal travel alone.
    const double dt = step_len / std::max(std::hypot(ld.x(), ld.y()), 1e-12);
    double ta = t0, fa = f(ta);
    if (fa <= 0) {
      // Entered through a side wall of a footprint whose border is not at zero height.
      if (t0 <= kMinT) return false;
      Vec3 n = Vec3::Zero();
      n[a0] = ld[a0] > 0 ? -1 : 1;
      return finish(t0, n, 1, hit);
    }
    while (ta < t1) {
      double tb = std::min(ta + dt, t1);
      const double fb = f(tb);
      if (fb <= 0) {
        for (int i = 0; i < defaults::kHeightmapBisections; ++i) {
          const double tm = (ta + tb) / 2;
          (f(tm) > 0 ? ta : tb) = tm;
        }
        const Vec3 p = lo + tb * ld;
        const double e = std::min(cell_.x(), cell_.y()) / 2;
        const double gx = (height(p.x() + e, p.y()) - height(p.x() - e, p.y())) / (2 * e);
        const double gy = (height(p.x(), p.y() + e) - height(p.x(), p.y() - e)) / (2 * e);
        return finish(tb, Vec3(-gx, -gy, 1).normalized(), 0, hit);
      }
      ta = tb;
    }
    return false;
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    rotated_bounds(rot_, centre_, Vec3(-half_.x(), -half_.y(), 0),
                   Vec3(half_.x(), half_.y(), hmax_), lo, hi);
  }

 private:
  bool finish(double t, const Vec3& n, int surf, Hit& hit) const {
    hit.t = t;
    hit.surface = surface_base + surf;
    hit.normal = rot_ * n;
    hit.albedo = albedo_;
    return true;
  }
  std::vector<float> h_;
  int cols_, rows_;
  double albedo_, hmax_;
  Vec2 half_, cell_, inv_cell_;
  Mat3 rot_, inv_;
  Vec3 centre_;
};

std::vector<float> sample(double width, double length, double cell, int& cols, int& rows,
                          const std::function<double(double, double)>& fn) {
  cols = std::max(2, static_cast<int>(std::ceil(width / cell)) + 1);
  rows = std::max(2, static_cast<int>(std::ceil(length / cell)) + 1);
  std::vector<float> h(static_cast<size_t>(cols) * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double u = 2.0 * c / (cols - 1) - 1, v = 2.0 * r / (rows - 1) - 1;  // -1..1
      h[static_cast<size_t>(r) * cols + c] = static_cast<float>(std::max(0.0, fn(u, v)));
    }
  return h;
}

}  // namespace

std::vector<Vec3> Object::hull_points() const {
  Vec3 lo, hi;
  bounds(lo, hi);
  std::vector<Vec3> out;
  for (int i = 0; i < 8; ++i)
    out.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                     (i & 4) ? hi.z() : lo.z());
  return out;
}

Mat3 rotation_ypr(double yaw_deg, double pitch_deg, double roll_deg) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(yaw_deg * kDegToRad, Vec3::UnitZ()) *
          AngleAxisd(pitch_deg * kDegToRad, Vec3::UnitY()) *
          AngleAxisd(roll_deg * kDegToRad, Vec3::UnitX()))
      .toRotationMatrix();
}

std::shared_ptr<Object> make_box(const Vec3& size, const Vec3& base, const Mat3& rot,
                                 double albedo) {
  return std::make_shared<Box>(size, base, rot, albedo);
}

std::shared_ptr<Object> make_cylinder_section(double width, double length, double height,
                                              const Vec2& centre, double yaw_deg, double albedo) {
  return std::make_shared<CylinderSection>(width, length, height, centre, yaw_deg, albedo);
}

std::shared_ptr<Object> make_heightmap(std::vector<float> heights, int cols, int rows, double width,
                                       double length, const Vec2& centre, double yaw_deg,
                                       double albedo) {
  return std::make_shared<Heightmap>(std::move(heights), cols, rows, width, length, centre, yaw_deg,
                                     albedo);
}

std::vector<float> mountain_heights(double width, double length, double height, double cell,
                                    int& cols, int& rows) {
  // A raised-cosine mountain: smooth, zero at the border.
  return sample(width, length, cell, cols, rows, [height](double u, double v) {
    const double r = std::min(1.0, std::hypot(u, v));
    return height * 0.5 * (1 + std::cos(M_PI * r));
  });
}

std::vector<float> mouse_heights(double width, double length, double height, double cell, int& cols,
                                 int& rows) {
  // Half an ellipsoid, its crest moved towards the back (v > 0) like a mouse's palm rest.
  return sample(width, length, cell, cols, rows, [height](double u, double v) {
    const double back = 0.25;
    const double vv = v < back ? (v - back) / (1 + back) : (v - back) / (1 - back);
    const double q = 1 - u * u - vv * vv;
    return q > 0 ? height * std::sqrt(q) : 0.0;
  });
}

}  // namespace blinkspot::scene
