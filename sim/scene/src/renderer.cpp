#include "blinkspot/scene/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "blinkspot/scene/defaults.hpp"

namespace blinkspot::scene {
namespace {

constexpr int kNoiseTableBits = 16;
constexpr double kMaxDn = 255.0;

// Runs fn(begin, end, worker) over [0, n) split into `threads` contiguous chunks.
template <typename Fn>
void parallel_rows(int n, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    fn(0, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([=, &fn] { fn(n * w / threads, n * (w + 1) / threads, w); });
  for (auto& t : pool) t.join();
}

// splitmix64: a counter-based generator, so frame k's noise depends on (seed, k) only.
inline std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Whether the 3 x 3 samples at g[j * stride + i * spacing] (i, j = 0..2) hold no depth step:
// every edge midpoint and the centre within `tolerance` of the mean of the two samples either
// side of it.
template <typename Sample>
bool free_of_steps(const Sample* g, size_t stride, size_t spacing, float tolerance) {
  auto h = [&](size_t i, size_t j) { return g[j * stride + i * spacing].height; };
  auto on_line = [tolerance](float mid, float a, float b) {
    return std::abs(mid - (a + b) / 2) <= tolerance;
  };
  return on_line(h(1, 0), h(0, 0), h(2, 0)) && on_line(h(1, 2), h(0, 2), h(2, 2)) &&
         on_line(h(0, 1), h(0, 0), h(0, 2)) && on_line(h(2, 1), h(2, 0), h(2, 2)) &&
         on_line(h(1, 1), h(0, 1), h(2, 1)) && on_line(h(1, 1), h(1, 0), h(1, 2));
}

// Whether two corner rays see one surface of one albedo, lit alike, without a crease between
// them: the condition for interpolating between them (besides the absence of a depth step).
template <typename Sample>
bool alike(const Sample& a, const Sample& b) {
  return a.surface == b.surface && a.lit == b.lit && a.albedo == b.albedo &&
         std::abs(a.shade - b.shade) <= static_cast<float>(defaults::kCreaseShade);
}

}  // namespace

Renderer::Renderer(const Scene& scene) : scene_(scene), module_(scene.module) {
  int base = kLevelPlaneSurface + 1;
  constexpr int kSurfacesPerObject = 8;
  for (auto& o : scene_.objects) {
    o->surface_base = base;
    base += kSurfacesPerObject;
  }
  cam_inv_ = (module_.camera.K * module_.camera.R).inverse();
  cam_centre_ = module_.camera.centre();
  proj_centre_ = module_.projector.centre();
  d0_ = proj_centre_.z();
  // A fixed table of standard normals (Box-Muller on a fixed-seed Mersenne twister, whose
  // output the C++ standard pins down), indexed by per-frame counter-based random bits.
  std::mt19937 gen(scene_.render.seed);
  noise_table_.resize(1u << kNoiseTableBits);
  for (size_t i = 0; i < noise_table_.size(); i += 2) {
    const double u1 = (gen() + 1.0) / 4294967296.0, u2 = gen() / 4294967296.0;
    const double r = std::sqrt(-2 * std::log(u1));
    noise_table_[i] = static_cast<float>(r * std::cos(2 * M_PI * u2));
    noise_table_[i + 1] = static_cast<float>(r * std::sin(2 * M_PI * u2));
  }
}

Vec3 Renderer::offset(int k) const {
  return scene_.motion.offset(k / scene_.fps, scene_.duration());
}

void Renderer::prepare(int k, Culling& c) const {
  const Vec3 off = offset(k);
  c.cam.clear();
  c.proj.clear();
  const double m = defaults::kCullMarginPx;
  for (const auto& o : scene_.objects) {
    const std::vector<Vec3> pts = o->hull_points();
    for (const Pinhole* dev : {&module_.camera, &module_.projector}) {
      Hull h;
      std::vector<cv::Point2f> img;
      for (const Vec3& p : pts) {
        Vec2 uv;
        if (!dev->project(p - off, uv)) {
          h.everywhere = true;
          break;
        }
        img.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
      }
      if (!h.everywhere) {
        std::vector<cv::Point2f> hull;
        cv::convexHull(img, hull, /*clockwise=*/false);
        h.u0 = h.v0 = std::numeric_limits<double>::infinity();
        h.u1 = h.v1 = -h.u0;
        for (const auto& p : hull) {
          h.u0 = std::min(h.u0, p.x - m);
          h.u1 = std::max(h.u1, p.x + m);
          h.v0 = std::min(h.v0, p.y - m);
          h.v1 = std::max(h.v1, p.y + m);
        }
        // Outward edge normals; the orientation is found from the polygon's signed area so
        // that OpenCV's notion of "clockwise" in y-down images does not matter.
        double area = 0;
        for (size_t i = 0; i < hull.size(); ++i) {
          const auto& a = hull[i];
          const auto& b = hull[(i + 1) % hull.size()];
          area += a.x * b.y - b.x * a.y;
        }
        const double sign = area > 0 ? 1 : -1;
        for (size_t i = 0; hull.size() >= 3 && i < hull.size(); ++i) {
          const auto& a = hull[i];
          const auto& b = hull[(i + 1) % hull.size()];
          double nx = sign * (b.y - a.y), ny = -sign * (b.x - a.x);
          const double len = std::hypot(nx, ny);
          if (len == 0) continue;
          nx /= len;
          ny /= len;
          h.nx.push_back(nx);
          h.ny.push_back(ny);
          h.c.push_back(nx * a.x + ny * a.y + m);
        }
      }
      (dev == &module_.camera ? c.cam : c.proj).push_back(h);
    }
  }
}

bool Renderer::cast(const Vec3& o, const Vec3& d, const std::vector<Hull>& hulls, double u,
                    double v, Hit& hit) const {
  bool any = false;
  hit.t = std::numeric_limits<double>::infinity();
  if (d.z() < 0 && o.z() > 0) {
    hit.t = -o.z() / d.z();
    hit.surface = kLevelPlaneSurface;
    hit.normal = Vec3::UnitZ();
    hit.albedo = scene_.plane_albedo;
    any = true;
  }
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    if (!hulls[i].contains(u, v)) continue;
    Hit h;
    if (scene_.objects[i]->intersect(o, d, hit.t, h)) {
      hit = h;
      any = true;
    }
  }
  return any;
}

bool Renderer::occluded(const Vec3& from, const Vec3& to, const Culling& c, double up,
                        double vp) const {
  const Vec3 d = to - from;
  const double t_max = 1.0 - defaults::kShadowEpsMm / d.norm();
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    if (!c.proj[i].contains(up, vp)) continue;
    Hit h;
    if (scene_.objects[i]->intersect(from, d, t_max, h)) return true;
  }
  return false;
}

Renderer::Sample Renderer::trace(const Vec3& off, const Culling& c, double u, double v) const {
  Sample s;
  const Vec3 o = cam_centre_ + off;
  const Vec3 d = cam_inv_ * Vec3(u, v, 1.0);
  Hit hit;
  if (!cast(o, d, c.cam, u, v, hit)) return s;
  const Vec3 p = o + hit.t * d;
  s.surface = hit.surface;
  s.height = static_cast<float>(p.z());
  s.albedo = static_cast<float>(hit.albedo);
  const Pinhole& pr = module_.projector;
  const Vec3 q = pr.K * (pr.R * (p - off) + pr.t);
  if (q.z() <= 0) return s;
  s.up = static_cast<float>(q.x() / q.z());
  s.vp = static_cast<float>(q.y() / q.z());
  const Vec3 pc = proj_centre_ + off;
  const Vec3 to_proj = pc - p;
  const double dist = to_proj.norm();
  const double cosi = hit.normal.dot(to_proj) / dist;
  if (cosi <= 0 || occluded(pc, p, c, s.up, s.vp)) return s;
  s.lit = true;
  s.shade = static_cast<float>(hit.albedo * cosi * (d0_ / dist) * (d0_ / dist));
  return s;
}

namespace {
inline int pattern_at(const cv::Mat& p, double u, double v) {
  const int x = static_cast<int>(std::floor(u + 0.5)), y = static_cast<int>(std::floor(v + 0.5));
  if (x < 0 || y < 0 || x >= p.cols || y >= p.rows) return 0;
  return p.ptr<std::uint8_t>(y)[x];
}
}  // namespace

double Renderer::shade_pixel_cast(const Vec3& off, const Culling& c, int x, int y,
                                  const cv::Mat& pattern, int samples) const {
  const int n = samples;
  const double amb = scene_.render.ambient_dn, gain = scene_.render.projector_gain_dn / kMaxDn;
  double acc = 0;
  for (int sy = 0; sy < n; ++sy)
    for (int sx = 0; sx < n; ++sx) {
      const Sample s = trace(off, c, x - 0.5 + (sx + 0.5) / n, y - 0.5 + (sy + 0.5) / n);
      acc += s.albedo * amb;
      if (s.lit) acc += gain * pattern_at(pattern, s.up, s.vp) * s.shade;
    }
  return acc / (n * n);
}

void Renderer::trace_corners(const Vec3& off, const Culling& c) {
  // Rays through every pixel corner, found hierarchically: corners of B x B blocks first; a
  // block whose four corners see one surface, lit alike and without a depth step, gets its
  // inner corners by bilinear interpolation (camera -> projector is a homography on a plane, so
  // the error is second order in the block size: far below 1e-3 projector pixels); the others
  // are split into B/2 x B/2 quarters, whose corners are traced and which are then treated the
  // same way (interpolated if they pass the test, traced corner by corner if not). Features
  // smaller than a block that fall between its corners are missed: documented in
  // docs/scene.md.
  const Pinhole& cam = module_.camera;
  const int W = cam.width, H = cam.height, CW = W + 1;
  const int B = kBlock, Q = kBlock / 2;
  const int bw = (W + B - 1) / B, bh = (H + B - 1) / B;
  corners_.resize(static_cast<size_t>(CW) * (H + 1));
  std::vector<Sample>& coarse = coarse_;
  coarse.resize(static_cast<size_t>(bw + 1) * (bh + 1));
  parallel_rows(bh + 1, scene_.render.threads, [&](int j0, int j1, int) {
    for (int j = j0; j < j1; ++j)
      for (int i = 0; i <= bw; ++i)
        coarse[static_cast<size_t>(j) * (bw + 1) + i] =
            trace(off, c, std::min(i * B, W) - 0.5, std::min(j * B, H) - 0.5);
  });
  const double step = scene_.render.depth_step_mm;
  // Four corners (top left, top right, bottom left, bottom right) may be interpolated between
  // when they see one surface of one albedo (a height map shares the level plane's surface),
  // lit alike, without a depth step. With `slope_ok` (the surface around them is known to be
  // free of steps) the height span does not matter.
  auto smooth = [step](const Sample* const* q, bool slope_ok = false) {
    bool same = q[0]->surface >= 0;
    float hmin = q[0]->height, hmax = q[0]->height;
    for (int k = 0; k < 4; ++k) {
      same = same && alike(*q[k], *q[0]);
      hmin = std::min(hmin, q[k]->height);
      hmax = std::max(hmax, q[k]->height);
    }
    return same && (slope_ok || hmax - hmin <= step);
  };
  // The corners of the size x size square at (x0, y0) with corners q, by bilinear
  // interpolation; with `keep_traced`, corners traced in this frame are left alone.
  auto interpolate = [&](const Sample* const* q, int x0, int y0, int size, bool keep_traced) {
    for (int y = y0; y <= y0 + size; ++y) {
      const float fy = static_cast<float>(y - y0) / size;
      for (int x = x0; x <= x0 + size; ++x) {
        const size_t at = static_cast<size_t>(y) * CW + x;
        if (keep_traced && corner_stamp_[at] == stamp_) continue;
        const float fx = static_cast<float>(x - x0) / size;
        const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                    w11 = fx * fy;
        Sample& s = corners_[at];
        auto mix = [&](float Sample::*f) {
          return w00 * (q[0]->*f) + w10 * (q[1]->*f) + w01 * (q[2]->*f) + w11 * (q[3]->*f);
        };
        s.surface = q[0]->surface;
        s.lit = q[0]->lit;
        s.height = mix(&Sample::height);
        s.up = mix(&Sample::up);
        s.vp = mix(&Sample::vp);
        s.shade = mix(&Sample::shade);
        s.albedo = q[0]->albedo;  // one albedo (smooth), kept exact for the next test
      }
    }
  };
  // A block on a steep but smooth surface (the flanks of a height map) spans more than a depth
  // step in height without containing one. Three by three corners tell: a step of height s
  // between two of them moves the sample between them off their mean by s / 2 whatever the
  // slope, a smooth surface only by its curvature (which also bounds the error of
  // interpolating inside). So when every edge midpoint and the centre lie within
  // kSlopeDeviationMm of the mean of their neighbours, the block is interpolated as if level.
  const float deviation = static_cast<float>(std::min(defaults::kSlopeDeviationMm, step / 2));
  // Whether block (bx, by) lies in a 2 x 2-block window of the coarse grid whose 3 x 3 corners
  // see one surface, lit alike, free of steps.
  const size_t cs = static_cast<size_t>(bw) + 1;  // coarse row stride
  auto coarse_slope_ok = [&](int bx, int by) {
    for (int wy = std::max(by - 1, 0); wy <= by; ++wy)
      for (int wx = std::max(bx - 1, 0); wx <= bx; ++wx) {
        if ((wx + 2) * B > W || (wy + 2) * B > H) continue;
        const Sample* g = &coarse[static_cast<size_t>(wy) * cs + wx];
        bool one_surface = g->surface >= 0;
        for (int j = 0; j < 3 && one_surface; ++j)
          for (int i = 0; i < 3 && one_surface; ++i)
            one_surface = alike(g[static_cast<size_t>(j) * cs + i], *g);
        if (one_surface && free_of_steps(g, cs, 1, deviation)) return true;
      }
    return false;
  };
  std::vector<std::uint8_t>& exact = block_exact_;
  exact.assign(static_cast<size_t>(bw) * bh, 0);
  parallel_rows(bh, scene_.render.threads, [&](int j0, int j1, int) {
    for (int by = j0; by < j1; ++by)
      for (int bx = 0; bx < bw; ++bx) {
        const Sample* q00 = &coarse[static_cast<size_t>(by) * cs + bx];
        const Sample* q[4] = {q00, q00 + 1, q00 + cs, q00 + cs + 1};
        const int x0 = bx * B, y0 = by * B;
        if (!(smooth(q) || coarse_slope_ok(bx, by)) || x0 + B > W || y0 + B > H) {
          exact[static_cast<size_t>(by) * bw + bx] = 1;
          continue;
        }
        interpolate(q, x0, y0, B, false);
      }
  });
  // Exact blocks last, so that their corners overwrite interpolated neighbours'. Every corner
  // is traced once: a corner shared by neighbouring blocks is the same ray, and one on the
  // block grid is a coarse ray already. A corner is queued for this frame when its stamp is
  // the frame's (no per-frame clearing of a corner-sized array).
  if (corner_stamp_.size() != corners_.size() || ++stamp_ == 0) {
    corner_stamp_.assign(corners_.size(), 0);
    stamp_ = 1;
  }
  std::vector<int> blocks;  // the exact blocks
  for (int b = 0; b < bw * bh; ++b)
    if (exact[static_cast<size_t>(b)]) blocks.push_back(b);
  std::vector<int> todo;  // corners to trace, in the order queued
  // Queues the corners x0..x1, y0..y1 every `spacing` pixels.
  auto want = [&](int x0, int y0, int x1, int y1, int spacing) {
    for (int y = y0; y <= y1; y += spacing)
      for (int x = x0; x <= x1; x += spacing) {
        const int at = y * CW + x;
        if (corner_stamp_[static_cast<size_t>(at)] == stamp_) continue;
        corner_stamp_[static_cast<size_t>(at)] = stamp_;
        todo.push_back(at);
      }
  };
  auto grid_index = [B](int x, int size, int blocks_across) {  // on the block grid, or -1
    return x == size ? blocks_across : x % B == 0 ? x / B : -1;
  };
  auto trace_todo = [&] {
    parallel_rows(static_cast<int>(todo.size()), scene_.render.threads, [&](int k0, int k1, int) {
      for (int k = k0; k < k1; ++k) {
        const int at = todo[static_cast<size_t>(k)], x = at % CW, y = at / CW;
        const int i = grid_index(x, W, bw), j = grid_index(y, H, bh);
        corners_[static_cast<size_t>(at)] = (i >= 0 && j >= 0)
                                                ? coarse[static_cast<size_t>(j) * (bw + 1) + i]
                                                : trace(off, c, x - 0.5, y - 0.5);
      }
    });
    todo.clear();
  };
  // Pass 1: the quarters' corners of full exact blocks; every corner of border blocks.
  for (const int b : blocks) {
    const int x0 = (b % bw) * B, y0 = (b / bw) * B;
    const int x1 = std::min(x0 + B, W), y1 = std::min(y0 + B, H);
    const bool full = x1 - x0 == B && y1 - y0 == B;
    want(x0, y0, x1, y1, full ? Q : 1);
  }
  trace_todo();
  // An exact block whose 3 x 3 quarter corners are free of steps (see coarse_slope_ok).
  auto steps_free = [&](int x0, int y0) {
    return free_of_steps(&corners_[static_cast<size_t>(y0) * CW + x0], static_cast<size_t>(CW),
                         static_cast<size_t>(Q), deviation);
  };
  // Pass 2: every corner of the quarters that fail the test.
  std::vector<std::uint8_t> quarter_ok(blocks.size(), 0);  // per exact block, bit per quarter
  for (size_t n = 0; n < blocks.size(); ++n) {
    const int bx = blocks[n] % bw, by = blocks[n] / bw;
    if (bx * B + B > W || by * B + B > H) continue;
    const bool slope_ok = steps_free(bx * B, by * B);
    for (int k = 0; k < 4; ++k) {
      const int x0 = bx * B + (k & 1) * Q, y0 = by * B + (k >> 1) * Q;
      const Sample* s00 = &corners_[static_cast<size_t>(y0) * CW + x0];
      const Sample* q[4] = {s00, s00 + Q, s00 + static_cast<size_t>(Q) * CW,
                            s00 + static_cast<size_t>(Q) * CW + Q};
      if (smooth(q, slope_ok))
        quarter_ok[n] |= 1u << k;
      else
        want(x0, y0, x0 + Q, y0 + Q, 1);
    }
  }
  trace_todo();
  // Pass 3: the other corners of the quarters that pass, by interpolation.
  for (size_t n = 0; n < blocks.size(); ++n) {
    const int bx = blocks[n] % bw, by = blocks[n] / bw;
    for (int k = 0; k < 4; ++k) {
      if (!(quarter_ok[n] & (1u << k))) continue;
      const int x0 = bx * B + (k & 1) * Q, y0 = by * B + (k >> 1) * Q;
      const Sample* s00 = &corners_[static_cast<size_t>(y0) * CW + x0];
      const Sample q00 = s00[0], q10 = s00[Q], q01 = s00[static_cast<size_t>(Q) * CW],
                   q11 = s00[static_cast<size_t>(Q) * CW + Q];
      const Sample* q[4] = {&q00, &q10, &q01, &q11};
      interpolate(q, x0, y0, Q, true);
    }
  }
}

void Renderer::render(int k, const cv::Mat& pattern, cv::Mat& out) {
  const Pinhole& cam = module_.camera;
  if (pattern.type() != CV_8UC1 || pattern.cols != module_.projector.width ||
      pattern.rows != module_.projector.height)
    throw std::invalid_argument("projector image must be 8-bit, projector-sized");
  const int W = cam.width, H = cam.height, CW = W + 1;
  const RenderParams& rp = scene_.render;
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  // Per-frame buffers are members so that their memory is reused, not faulted in every frame.
  cv::Mat &sum = pattern_sum_, &sq = pattern_sq_, &pmax = pattern_max_, &pmin = pattern_min_;
  cv::integral(pattern, sum, sq, CV_32S, CV_64F);
  // Max and min of the pattern over each pixel's (2R+1)^2 neighbourhood: a camera pixel whose
  // projector footprint fits in that window of its first corner is uniform when they agree,
  // which settles most pixels with two lookups instead of a summed-area query.
  constexpr int R = kUniformRadius;
  const cv::Mat kernel = cv::Mat::ones(2 * R + 1, 2 * R + 1, CV_8U);
  cv::dilate(pattern, pmax, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::erode(pattern, pmin, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));

  // The corner rays depend on the module pose only (the scene is rigid): a module that has not
  // moved since the last frame (static scenes, the turning points of an arc) reuses them.
  if (!corners_valid_ || off != corners_offset_) {
    trace_corners(off, c);
    corners_valid_ = true;
    corners_offset_ = off;
  }

  // Interpolated blocks whose whole projector footprint is uniform (most of the dark
  // background, the inside of large spots): every pixel in them would pass the per-pixel
  // uniform test with the same value, so settle them per block.
  const int B = kBlock, bw = (W + B - 1) / B, bh = (H + B - 1) / B;
  std::vector<float>& block_p = block_p_;
  block_p.assign(static_cast<size_t>(bw) * bh, -1.0f);
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      if (block_exact_[static_cast<size_t>(by) * bw + bx]) continue;
      const Sample* q00 = &coarse_[static_cast<size_t>(by) * (bw + 1) + bx];
      const Sample* q[4] = {q00, q00 + 1, q00 + bw + 1, q00 + bw + 2};
      if (!q00->lit) {
        block_p[static_cast<size_t>(by) * bw + bx] = 0;
        continue;
      }
      float umin = q00->up, umax = q00->up, vmin = q00->vp, vmax = q00->vp;
      for (const Sample* t : q) {
        umin = std::min(umin, t->up), umax = std::max(umax, t->up);
        vmin = std::min(vmin, t->vp), vmax = std::max(vmax, t->vp);
      }
      const int x0 = static_cast<int>(std::floor(umin + 0.5f));
      const int x1 = static_cast<int>(std::floor(umax + 0.5f));
      const int y0 = static_cast<int>(std::floor(vmin + 0.5f));
      const int y1 = static_cast<int>(std::floor(vmax + 0.5f));
      const int cx0 = std::max(x0, 0), cx1 = std::min(x1, pattern.cols - 1);
      const int cy0 = std::max(y0, 0), cy1 = std::min(y1, pattern.rows - 1);
      if (cx0 > cx1 || cy0 > cy1) {
        block_p[static_cast<size_t>(by) * bw + bx] = 0;  // outside the pattern
        continue;
      }
      const std::int64_t area = static_cast<std::int64_t>(cx1 - cx0 + 1) * (cy1 - cy0 + 1);
      const std::int64_t total = sum.at<int>(cy1 + 1, cx1 + 1) - sum.at<int>(cy0, cx1 + 1) -
                                 sum.at<int>(cy1 + 1, cx0) + sum.at<int>(cy0, cx0);
      const auto total_sq =
          static_cast<std::int64_t>(sq.at<double>(cy1 + 1, cx1 + 1) - sq.at<double>(cy0, cx1 + 1) -
                                    sq.at<double>(cy1 + 1, cx0) + sq.at<double>(cy0, cx0));
      const bool full = cx0 == x0 && cx1 == x1 && cy0 == y0 && cy1 == y1;
      if (total == 0)
        block_p[static_cast<size_t>(by) * bw + bx] = 0;
      else if (full && total_sq * area == total * total)
        block_p[static_cast<size_t>(by) * bw + bx] = static_cast<float>(total) / area;
    }

  cv::Mat& img = image_;
  img.create(H, W, CV_32F);
  const double amb = rp.ambient_dn, gain = rp.projector_gain_dn / kMaxDn;
  const int n = rp.supersample;
  std::vector<int> n_interp(std::max(1, rp.threads), 0), n_cast(n_interp.size(), 0);
  parallel_rows(H, rp.threads, [&](int y0, int y1, int w) {
    for (int y = y0; y < y1; ++y) {
      float* row = img.ptr<float>(y);
      for (int x = 0; x < W; ++x) {
        const Sample* s00 = &corners_[static_cast<size_t>(y) * CW + x];
        const Sample* s10 = s00 + 1;
        const Sample* s01 = s00 + CW;
        const Sample* s11 = s01 + 1;
        const float bp = block_p[static_cast<size_t>(y / B) * bw + x / B];
        if (bp >= 0) {
          const double alb = (s00->albedo + s10->albedo + s01->albedo + s11->albedo) / 4;
          double value = alb * amb;
          if (s00->lit && bp > 0)
            value += gain * bp * ((s00->shade + s10->shade + s01->shade + s11->shade) / 4);
          row[x] = static_cast<float>(value);
          continue;
        }
        const Sample* q[4] = {s00, s10, s01, s11};
        bool same = true;
        float hmin = s00->height, hmax = s00->height;
        for (const Sample* s : q) {
          same = same && alike(*s, *s00);
          hmin = std::min(hmin, s->height);
          hmax = std::max(hmax, s->height);
        }
        if (!same || s00->surface < 0 || hmax - hmin > rp.depth_step_mm) {
          row[x] = static_cast<float>(shade_pixel_cast(off, c, x, y, pattern, rp.edge_supersample));
          ++n_cast[w];
          continue;
        }
        const double alb = (s00->albedo + s10->albedo + s01->albedo + s11->albedo) / 4;
        double value = alb * amb;
        if (s00->lit) {
          const double shade = (s00->shade + s10->shade + s01->shade + s11->shade) / 4;
          const double umin = std::min({s00->up, s10->up, s01->up, s11->up});
          const double umax = std::max({s00->up, s10->up, s01->up, s11->up});
          const double vmin = std::min({s00->vp, s10->vp, s01->vp, s11->vp});
          const double vmax = std::max({s00->vp, s10->vp, s01->vp, s11->vp});
          const int x0 = static_cast<int>(std::floor(umin + 0.5));
          const int x1 = static_cast<int>(std::floor(umax + 0.5));
          const int yy0 = static_cast<int>(std::floor(vmin + 0.5));
          const int yy1 = static_cast<int>(std::floor(vmax + 0.5));
          const int cx0 = std::max(x0, 0), cx1 = std::min(x1, pattern.cols - 1);
          const int cy0 = std::max(yy0, 0), cy1 = std::min(yy1, pattern.rows - 1);
          std::int64_t total = 0, total_sq = 0, area = 0;
          const int px = static_cast<int>(std::floor(s00->up + 0.5f));
          const int py = static_cast<int>(std::floor(s00->vp + 0.5f));
          int mx = -1;
          if (px >= 0 && py >= 0 && px < pattern.cols && py < pattern.rows && x0 >= px - R &&
              x1 <= px + R && yy0 >= py - R && yy1 <= py + R) {
            mx = pmax.ptr<std::uint8_t>(py)[px];
            if (mx != pmin.ptr<std::uint8_t>(py)[px]) mx = -1;
          }
          if (mx >= 0) {
            total = -1;
          } else if (cx0 <= cx1 && cy0 <= cy1) {
            area = static_cast<std::int64_t>(cx1 - cx0 + 1) * (cy1 - cy0 + 1);
            total = sum.at<int>(cy1 + 1, cx1 + 1) - sum.at<int>(cy0, cx1 + 1) -
                    sum.at<int>(cy1 + 1, cx0) + sum.at<int>(cy0, cx0);
            total_sq = static_cast<std::int64_t>(
                sq.at<double>(cy1 + 1, cx1 + 1) - sq.at<double>(cy0, cx1 + 1) -
                sq.at<double>(cy1 + 1, cx0) + sq.at<double>(cy0, cx0));
          }
          const bool full = cx0 == x0 && cx1 == x1 && cy0 == yy0 && cy1 == yy1;
          double p;
          if (total < 0) {
            p = mx;  // uniform over the window around the first corner
          } else if (total == 0) {
            p = 0;  // dark (or outside the pattern) over the whole footprint
          } else if (full && total_sq * area == total * total) {
            p = static_cast<double>(total) / area;  // uniform footprint
          } else {
            // A pattern edge crosses the pixel: sample its area, interpolating the projector
            // coordinates between the corners.
            // Truncation floors only non-negative values: shift coordinates by kOffset (any
            // coordinate below -kOffset is outside the pattern anyway).
            constexpr float kOffset = 1024.0f;
            const std::uint8_t* pdata = pattern.data;
            const size_t pstep = pattern.step;
            const unsigned pc = static_cast<unsigned>(pattern.cols);
            const unsigned pr = static_cast<unsigned>(pattern.rows);
            int acc = 0;
            for (int sy = 0; sy < n; ++sy) {
              const float fy = (sy + 0.5f) / n;
              const float ua = s00->up + fy * (s01->up - s00->up);
              const float ub = s10->up + fy * (s11->up - s10->up);
              const float va = s00->vp + fy * (s01->vp - s00->vp);
              const float vb = s10->vp + fy * (s11->vp - s10->vp);
              const float du = (ub - ua) / n, dv = (vb - va) / n;
              float u = ua + 0.5f * du + 0.5f + kOffset, v = va + 0.5f * dv + 0.5f + kOffset;
              for (int sx = 0; sx < n; ++sx, u += du, v += dv) {
                const unsigned xi =
                    static_cast<unsigned>(static_cast<int>(u) - static_cast<int>(kOffset));
                const unsigned yi =
                    static_cast<unsigned>(static_cast<int>(v) - static_cast<int>(kOffset));
                if (xi < pc && yi < pr) acc += pdata[yi * pstep + xi];
              }
            }
            p = static_cast<double>(acc) / (n * n);
            ++n_interp[w];
          }
          value += gain * p * shade;
        }
        row[x] = static_cast<float>(value);
      }
    }
  });
  stat_interp_ = stat_cast_ = 0;
  for (size_t w = 0; w < n_interp.size(); ++w) stat_interp_ += n_interp[w], stat_cast_ += n_cast[w];

  if (rp.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), rp.blur_sigma_px);
  out.create(H, W, CV_8UC1);
  std::uint64_t state = (static_cast<std::uint64_t>(rp.seed) << 32) ^ static_cast<std::uint32_t>(k);
  const std::uint32_t mask = (1u << kNoiseTableBits) - 1;
  const float sigma = static_cast<float>(rp.noise_sigma_dn);
  for (int y = 0; y < H; ++y) {
    const float* src = img.ptr<float>(y);
    std::uint8_t* dst = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < W; x += 4) {
      const std::uint64_t r = splitmix(state);
      for (int b = 0; b < 4 && x + b < W; ++b) {
        const float v = src[x + b] + sigma * noise_table_[(r >> (16 * b)) & mask];
        dst[x + b] = v <= 0 ? 0 : v >= kMaxDn ? 255 : static_cast<std::uint8_t>(v + 0.5f);
      }
    }
  }
}

cv::Mat Renderer::render_reference(int k, const cv::Mat& pattern, const cv::Rect& roi,
                                   int samples) const {
  const Pinhole& cam = module_.camera;
  if (pattern.type() != CV_8UC1 || pattern.cols != module_.projector.width ||
      pattern.rows != module_.projector.height)
    throw std::invalid_argument("projector image must be 8-bit, projector-sized");
  if (roi.width <= 0 || roi.height <= 0 || (roi & cv::Rect(0, 0, cam.width, cam.height)) != roi)
    throw std::invalid_argument("reference region must be a non-empty part of the image");
  if (samples < 1) throw std::invalid_argument("reference sub-samples per side must be >= 1");
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  cv::Mat out(roi.height, roi.width, CV_32F);
  parallel_rows(roi.height, scene_.render.threads, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y) {
      float* row = out.ptr<float>(y);
      for (int x = 0; x < roi.width; ++x)
        row[x] =
            static_cast<float>(shade_pixel_cast(off, c, roi.x + x, roi.y + y, pattern, samples));
    }
  });
  return out;
}

cv::Mat Renderer::height_map(int k, cv::Mat* axial_depth) const {
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  const Pinhole& cam = module_.camera;
  cv::Mat h(cam.height, cam.width, CV_32F);
  if (axial_depth) axial_depth->create(cam.height, cam.width, CV_32F);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Vec3 o = cam_centre_ + off, d = cam_inv_ * Vec3(x, y, 1.0);
      Hit hit;
      const bool ok = cast(o, d, c.cam, x, y, hit);
      const Vec3 p = o + hit.t * d;
      h.at<float>(y, x) = ok ? static_cast<float>(p.z()) : NAN;
      if (axial_depth)
        axial_depth->at<float>(y, x) =
            ok ? static_cast<float>((cam.R * (p - off) + cam.t).z()) : NAN;
    }
  return h;
}

double Renderer::height_at(int k, double u, double v) const {
  Culling c;
  prepare(k, c);
  const Vec3 o = cam_centre_ + offset(k), d = cam_inv_ * Vec3(u, v, 1.0);
  Hit hit;
  if (!cast(o, d, c.cam, u, v, hit)) return NAN;
  return (o + hit.t * d).z();
}

void Renderer::truth_maps(int k, cv::Mat& height, cv::Mat& lit, cv::Mat& projector) const {
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  const Pinhole& cam = module_.camera;
  height.create(cam.height, cam.width, CV_32F);
  lit.create(cam.height, cam.width, CV_8U);
  projector.create(cam.height, cam.width, CV_32FC2);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Sample s = trace(off, c, x, y);
      height.at<float>(y, x) = s.surface >= 0 ? s.height : NAN;
      lit.at<std::uint8_t>(y, x) = s.lit;
      projector.at<cv::Vec2f>(y, x) = s.lit ? cv::Vec2f(s.up, s.vp) : cv::Vec2f(NAN, NAN);
    }
}

bool Renderer::surface_point(int k, double u, double v, Vec3& point) const {
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  const Vec3 o = cam_centre_ + off, d = cam_inv_ * Vec3(u, v, 1.0);
  Hit hit;
  if (!cast(o, d, c.cam, u, v, hit)) return false;
  point = o + hit.t * d - off;
  return true;
}

std::vector<SpotTruth> Renderer::spot_truth(int k, const std::vector<SpotDef>& spots) const {
  Culling c;
  prepare(k, c);
  const Vec3 off = offset(k);
  const Pinhole& pr = module_.projector;
  const Pinhole& cam = module_.camera;
  const Mat3 proj_inv = (pr.K * pr.R).inverse();
  std::vector<SpotTruth> out;
  for (const SpotDef& sd : spots) {
    SpotTruth t;
    t.spot = sd;
    const Vec3 o = proj_centre_ + off, d = proj_inv * Vec3(sd.u, sd.v, 1.0);
    Hit hit;
    const bool in_pattern =
        sd.u >= -0.5 && sd.v >= -0.5 && sd.u <= pr.width - 0.5 && sd.v <= pr.height - 0.5;
    if (in_pattern && cast(o, d, c.proj, sd.u, sd.v, hit) && hit.normal.dot(d) < 0) {
      const Vec3 p = o + hit.t * d;
      t.lit = true;
      t.point = p - off;
      Vec2 uv;
      if (cam.project(t.point, uv) && uv.x() >= -0.5 && uv.y() >= -0.5 &&
          uv.x() <= cam.width - 0.5 && uv.y() <= cam.height - 0.5) {
        t.image = uv;
        // Visible when the camera ray through that image point ends at the same point.
        const Vec3 co = cam_centre_ + off, cd = cam_inv_ * Vec3(uv.x(), uv.y(), 1.0);
        Hit ch;
        t.visible = cast(co, cd, c.cam, uv.x(), uv.y(), ch) &&
                    ((co + ch.t * cd) - p).norm() < defaults::kShadowEpsMm;
      }
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace blinkspot::scene
