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
    const double inv = 1 / d[a];  // one division per axis, not two
    double n = (lo[a] - o[a]) * inv, f = (hi[a] - o[a]) * inv;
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
    // The bilinear patch of a cell never rises above its highest corner: a ray that stays
    // above that over the cell cannot hit it.
    cell_max_.resize(static_cast<size_t>(cols_ - 1) * (rows_ - 1));
    for (int iy = 0; iy + 1 < rows_; ++iy)
      for (int ix = 0; ix + 1 < cols_; ++ix) {
        const float* r0 = &h_[static_cast<size_t>(iy) * cols_ + ix];
        const float* r1 = r0 + cols_;
        cell_max_[static_cast<size_t>(iy) * (cols_ - 1) + ix] =
            std::max({r0[0], r0[1], r1[0], r1[1]});
      }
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
  // The surface is the bilinear interpolant of the grid. The ray is walked cell by cell over
  // the footprint (a 2D DDA); a cell whose highest corner is below the ray there is skipped,
  // otherwise the ray meets the cell's patch where a quadratic in t vanishes: exact, with no
  // step size to miss a thin ridge and no bisection.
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
    {
      const Vec3 p = lo + t0 * ld;
      if (p.z() - height(p.x(), p.y()) <= 0) {
        // Entered through a side wall of a footprint whose border is not at zero height.
        if (t0 <= kMinT) return false;
        Vec3 n = Vec3::Zero();
        n[a0] = ld[a0] > 0 ? -1 : 1;
        return finish(t0, n, surface_base + kSideWallSurface, hit);
      }
    }
    // Grid coordinates along the ray: g(t) = g0 + t * gd (cells), z(t) = lo.z + t * ld.z.
    const double g0x = (lo.x() + half_.x()) * inv_cell_.x();
    const double g0y = (lo.y() + half_.y()) * inv_cell_.y();
    const double gdx = ld.x() * inv_cell_.x(), gdy = ld.y() * inv_cell_.y();
    const int last_x = cols_ - 2, last_y = rows_ - 2;
    auto cell_of = [](double g, int last) {
      return std::clamp(static_cast<int>(std::floor(g)), 0, last);
    };
    int ix = cell_of(g0x + t0 * gdx, last_x), iy = cell_of(g0y + t0 * gdy, last_y);
    const int sx = gdx > 0 ? 1 : -1, sy = gdy > 0 ? 1 : -1;
    // t at which the ray crosses the next grid line in x and in y, and between grid lines.
    const double rgx = gdx == 0 ? kInf : 1 / gdx, rgy = gdy == 0 ? kInf : 1 / gdy;
    double tx = gdx == 0 ? kInf : (ix + (sx > 0 ? 1 : 0) - g0x) * rgx;
    double ty = gdy == 0 ? kInf : (iy + (sy > 0 ? 1 : 0) - g0y) * rgy;
    const double dtx = std::abs(rgx), dty = std::abs(rgy);
    double ta = t0;
    while (true) {
      const double tb = std::min({tx, ty, t1});
      const double za = lo.z() + ta * ld.z(), zb = lo.z() + tb * ld.z();
      if (std::min(za, zb) <= cell_max_[static_cast<size_t>(iy) * (cols_ - 1) + ix]) {
        double t;
        if (cell_hit(ix, iy, g0x, g0y, gdx, gdy, lo.z(), ld.z(), ta, tb, t)) {
          const Vec3 p = lo + t * ld;
          const double e = std::min(cell_.x(), cell_.y()) / 2;
          const double gx = (height(p.x() + e, p.y()) - height(p.x() - e, p.y())) / (2 * e);
          const double gy = (height(p.x(), p.y() + e) - height(p.x(), p.y() - e)) / (2 * e);
          return finish(t, Vec3(-gx, -gy, 1).normalized(), kLevelPlaneSurface, hit);
        }
      }
      if (tb >= t1) return false;
      if (tx < ty) {
        ix += sx;
        tx += dtx;
        if (ix < 0 || ix > last_x) return false;
      } else {
        iy += sy;
        ty += dty;
        if (iy < 0 || iy > last_y) return false;
      }
      ta = tb;
    }
  }
  void bounds(Vec3& lo, Vec3& hi) const override {
    rotated_bounds(rot_, centre_, Vec3(-half_.x(), -half_.y(), 0),
                   Vec3(half_.x(), half_.y(), hmax_), lo, hi);
  }

 private:
  // The first t in [ta, tb] where the ray (grid coordinates g0 + t gd, height z0 + t dz) meets
  // the bilinear patch of cell (ix, iy), the ray being above the patch at ta. On the ray the
  // patch height is a quadratic in t (fx and fy are linear in it), so ray minus patch is
  // A s^2 + B s + C with s = t - ta.
  bool cell_hit(int ix, int iy, double g0x, double g0y, double gdx, double gdy, double z0,
                double dz, double ta, double tb, double& t) const {
    const float* r0 = &h_[static_cast<size_t>(iy) * cols_ + ix];
    const float* r1 = r0 + cols_;
    const double h00 = r0[0], ex = r0[1] - h00, ey = r1[0] - h00;
    const double exy = h00 - r0[1] - r1[0] + r1[1];
    const double px = g0x + ta * gdx - ix, py = g0y + ta * gdy - iy;  // fx, fy at ta
    const double h0 = h00 + ex * px + ey * py + exy * px * py;
    const double h1 = ex * gdx + ey * gdy + exy * (px * gdy + py * gdx);
    const double h2 = exy * gdx * gdy;
    const double a = -h2, b = dz - h1, c = (z0 + ta * dz) - h0;
    const double len = tb - ta;
    if (c <= 0) {  // at the cell's border already: the crossing was right on it
      t = ta;
      return t > kMinT;
    }
    // Roots a hair outside the cell still belong to it (the neighbour may round the other way).
    const double slack = kRootSlack * std::max(1.0, len);
    double s = kInf;
    if (std::abs(a) <= kLinear * (std::abs(b) + std::abs(c))) {
      if (b < 0) s = -c / b;
    } else {
      const double disc = b * b - 4 * a * c;
      if (disc < 0) return false;
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      for (const double r : {q / a, q != 0 ? c / q : kInf})
        if (r >= -slack && r < s) s = r;
    }
    if (!(s >= -slack && s <= len + slack)) return false;
    t = ta + std::clamp(s, 0.0, len);
    return t > kMinT;
  }
  // `surface` is the absolute surface id.
  bool finish(double t, const Vec3& n, int surface, Hit& hit) const {
    hit.t = t;
    hit.surface = surface;
    hit.normal = rot_ * n;
    hit.albedo = albedo_;
    return true;
  }
  // The side walls of a footprint whose border is not at zero height (the top is the level
  // plane's surface, kLevelPlaneSurface).
  static constexpr int kSideWallSurface = 1;
  // A quadratic whose s^2 term is this small against the others is solved as linear.
  static constexpr double kLinear = 1e-12;
  // Relative tolerance of a root at a cell's border.
  static constexpr double kRootSlack = 1e-12;
  std::vector<float> h_;
  std::vector<float> cell_max_;  // per cell: its highest corner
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
