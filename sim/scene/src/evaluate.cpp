#include "blinkspot/scene/evaluate.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/reconstruct.hpp"
#include "blinkspot/host/record_reader.hpp"
#include "blinkspot/host/triangulation.hpp"
#include "blinkspot/scene/defaults.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/progress.hpp"
#include "blinkspot/scene/renderer.hpp"

namespace blinkspot::scene {
namespace {

namespace d = defaults;

// A measured spot is matched to the nearest visible true spot within this distance (pixels):
// well under the ~24 x 26-pixel spot pitch, well over a split fragment's offset.
constexpr double kMatchRadiusPx = 8.0;

host::Calibration host_calibration(const Module& m) {
  host::Calibration c;
  auto m33 = [](const Mat3& e) {
    cv::Matx33d o;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) o(i, j) = e(i, j);
    return o;
  };
  c.camera_size = cv::Size(m.camera.width, m.camera.height);
  c.camera_matrix = m33(m.camera.K);
  c.camera_distortion = cv::Vec<double, 5>(0, 0, 0, 0, 0);
  c.camera_rotation = m33(m.camera.R);
  c.camera_translation = cv::Vec3d(m.camera.t.x(), m.camera.t.y(), m.camera.t.z());
  c.projector_size = cv::Size(m.projector.width, m.projector.height);
  c.projector_matrix = m33(m.projector.K);
  c.projector_rotation = m33(m.projector.R);
  c.projector_translation = cv::Vec3d(m.projector.t.x(), m.projector.t.y(), m.projector.t.z());
  return c;
}

// Where the projector ray through (u, v) meets the level plane, seen by the camera.
Vec2 on_plane_image(const Module& m, double u, double v) {
  const Vec3 c = m.projector.centre();
  const Vec3 dir = m.projector.R.transpose() * m.projector.K.inverse() * Vec3(u, v, 1);
  const Vec3 p = c + dir * (-c.z() / dir.z());
  Vec2 uv;
  m.camera.project(p, uv);
  return uv;
}

struct Scorer {
  EvalResult& r;
  double sum_sq = 0, sum_sq_in = 0, top_sum = 0;
  long top_n = 0;
  void point(double z, double z_true) {
    if (std::isnan(z_true)) return;
    const double e = z - z_true;
    ++r.points;
    sum_sq += e * e;
    r.max_abs_mm = std::max(r.max_abs_mm, std::abs(e));
    if (std::abs(e) >= d::kInaccurateMm) {
      r.inaccurate_pct += 1;  // a count until finish()
    } else {
      sum_sq_in += e * e;
    }
    if (z_true > d::kInaccurateMm) top_sum += z, ++top_n;
  }
  void finish() {
    const long inacc = static_cast<long>(r.inaccurate_pct);
    r.inaccurate_pct = r.points ? 100.0 * inacc / r.points : 0;
    r.rms_mm = r.points ? std::sqrt(sum_sq / r.points) : 0;
    r.rms_inlier_mm = r.points - inacc > 0 ? std::sqrt(sum_sq_in / (r.points - inacc)) : 0;
    r.mean_top_mm = top_n ? top_sum / top_n : 0;
    r.identified_pct = r.visible ? 100.0 * r.identified / r.visible : 0;
    r.wrong_id_pct = r.points ? 100.0 * r.wrong / r.points : 0;
  }
};

// A spot-based method's result for one frame: its identified points.
struct SpotPoint {
  double x_c, y_c;
  int xi, eta;
  Vec3 point;
  double size;  // region area (m00), for the diagnosis CSV
};

void score_spots(const Renderer& rend, int k, const std::vector<SpotTruth>& truth,
                 const std::vector<SpotPoint>& pts, Scorer& sc, std::vector<ProfilePoint>* prof,
                 double band, std::ostream* detail, const std::string& detail_tail,
                 double spot_reach) {
  for (const SpotPoint& p : pts) {
    Vec3 surf;
    const double z_true = rend.surface_point(k, p.x_c, p.y_c, surf) ? surf.z() : NAN;
    sc.point(p.point.z(), z_true);
    if (prof && std::abs(p.point.y()) <= band) prof->push_back({p.point.x(), p.point.z(), z_true});
    // The spot that really lit this region: the projector pixel seen at the centroid, nearest
    // spot centre (a fragment of a split spot still maps into its own spot's rectangle).
    const SpotTruth* best = nullptr;
    Vec2 uv;
    if (!std::isnan(z_true) && rend.module().projector.project(surf, uv)) {
      double best_d = 1e18;
      for (const SpotTruth& t : truth) {
        const double du = std::abs(t.spot.u - uv.x()), dv = std::abs(t.spot.v - uv.y());
        if (du <= spot_reach && dv <= spot_reach && du + dv < best_d) best_d = du + dv, best = &t;
      }
    }
    const bool wrong = !best || best->spot.xi != p.xi || best->spot.eta != p.eta;
    if (wrong) ++sc.r.wrong;
    if (detail)
      *detail << k << ',' << p.xi << ',' << p.eta << ',' << p.x_c << ',' << p.y_c << ','
              << p.point.z() << ',' << z_true << ','
              << (wrong                                                ? "wrong_id"
                  : std::abs(p.point.z() - z_true) >= d::kInaccurateMm ? "inaccurate"
                                                                       : "ok")
              << ',' << p.size << detail_tail;
  }
  for (const SpotTruth& t : truth) {
    if (!t.visible) continue;
    ++sc.r.visible;
    bool found = false;
    for (const SpotPoint& p : pts)
      if (p.xi == t.spot.xi && p.eta == t.spot.eta &&
          std::hypot(t.image.x() - p.x_c, t.image.y() - p.y_c) < kMatchRadiusPx) {
        ++sc.r.identified;
        found = true;
        break;
      }
    if (!found && detail)
      *detail << k << ',' << t.spot.xi << ',' << t.spot.eta << ',' << t.image.x() << ','
              << t.image.y() << ",," << t.point.z() << ",missed," << detail_tail;
  }
}

}  // namespace

EvalResult evaluate_one(const Scene& scene, const std::string& method, double speed,
                        const EngineFactory& engine_factory, const EvalOptions& opt,
                        std::vector<ProfilePoint>* profile) {
  const auto t_start = std::chrono::steady_clock::now();
  Scene s = scene;
  if (!std::isnan(speed)) s.set_speed(speed);
  if (opt.frames > 0) s.frames = opt.frames;
  Renderer rend(s);
  const Module& mod = rend.module();
  const std::vector<cv::Mat> seq = pattern_sequence(s, method);
  std::unique_ptr<Engine> eng = engine_factory();
  EngineConfig ec;
  ec.width = mod.camera.width;
  ec.height = mod.camera.height;
  ec.theta_b = opt.config ? opt.config->theta_b : d::kThetaB;
  if (opt.config) ec.theta_l = opt.config->theta_l;
  eng->configure(ec);
  const host::Calibration cal = host_calibration(mod);
  const host::Triangulator tri(cal);
  const std::vector<SpotDef> defs = method == "gs" ? std::vector<SpotDef>() : spot_defs(s);

  EvalResult res;
  res.method = method;
  res.speed_mps = s.motion.type == Motion::Type::Linear ? s.motion.velocity_mps.norm() : 0;
  res.engine = eng->name();
  res.frames = s.frames;
  Scorer sc{res};
  const int k_mid = s.frames / 2;
  Progress bar(method + " @ " + std::to_string(res.speed_mps).substr(0, 3) + " m/s", s.frames,
               opt.progress);

  host::HostConfig cfg = opt.config ? *opt.config : host::HostConfig{};
  cfg.pattern = host_pattern_params(s);
  std::unique_ptr<host::Reconstructor> rec;
  if (method == "bsp") rec = std::make_unique<host::Reconstructor>(cfg, cal);
  const int q = host::pattern_count(cfg.pattern);
  // BSP frames before the second start bit carry no decodable ID yet (one full cycle to
  // detect the frame order, one to collect the bits): not scored.
  const int warmup = method == "bsp" ? 2 * q : 0;
  std::vector<std::vector<SpotTruth>> truths(s.frames);
  // Half the edge of a large spot plus a pixel for the centroid's binarisation error
  // (projector pixels).
  const double reach = cfg.pattern.w_large + 1.0;
  std::vector<host::FrameResult> done;

  // MSP: columns on the level plane and the direction in which row IDs grow along Y_c.
  std::vector<double> col_x;
  int row_dir = 1;
  if (method == "msp") {
    const host::PatternParams& pp = cfg.pattern;
    for (int xi = 0; xi < pp.spots_x; ++xi) {
      const cv::Point2d c = host::spot_center(pp, xi, pp.spots_y / 2);
      col_x.push_back(on_plane_image(mod, c.x, c.y).x());
    }
    const cv::Point2d a = host::spot_center(pp, 0, 0), b = host::spot_center(pp, 0, 1);
    row_dir = on_plane_image(mod, b.x, b.y).y() > on_plane_image(mod, a.x, a.y).y() ? 1 : -1;
  }
  // GS: one cycle of binarised frames.
  const int bits = s.pattern.gray_bits;
  const double gs_thr =
      d::kGrayThresholdDn > 0
          ? d::kGrayThresholdDn
          : s.plane_albedo * (s.render.ambient_dn + s.render.projector_gain_dn / 2);
  cv::Mat code;
  const Vec3 cam_c = mod.camera.centre();
  const Mat3 cam_inv = (mod.camera.K * mod.camera.R).inverse();
  Eigen::Matrix<double, 3, 4> pp_mat;
  pp_mat.leftCols<3>() = mod.projector.K * mod.projector.R;
  pp_mat.col(3) = mod.projector.K * mod.projector.t;

  std::ostream* const detail = opt.detail;
  // The columns every diagnosis row ends with (method, speed; detail_csv_header()).
  std::string detail_tail;
  if (detail) {
    std::ostringstream t;
    t << ',' << method << ',' << res.speed_mps << '\n';
    detail_tail = t.str();
  }
  // Frames that count (see EvalOptions::window_mm).
  auto scored = [&](int k) {
    if (s.motion.type != Motion::Type::Linear || opt.window_mm <= 0) return true;
    const Vec3 o = rend.offset(k);
    return std::hypot(o.x() - s.motion.start_mm.x(), o.y() - s.motion.start_mm.y()) <=
           opt.window_mm;
  };
  host::RecordParser parser;
  std::vector<std::uint32_t> words;
  cv::Mat img;
  for (int k = 0; k < s.frames; ++k) {
    rend.render(k, seq[k % seq.size()], img);
    if (method == "gs") {
      // Gray-code bits straight from the frames (no motion compensation, seed 4.3.1); the
      // pipeline is not involved: GS needs every pixel, not region moments.
      const int bit = k % bits;
      if (bit == 0) code = cv::Mat::zeros(img.size(), CV_32S);
      for (int y = 0; y < img.rows; ++y) {
        const std::uint8_t* src = img.ptr<std::uint8_t>(y);
        int* dst = code.ptr<int>(y);
        for (int x = 0; x < img.cols; ++x)
          if (src[x] > gs_thr) dst[x] |= 1 << (bits - 1 - bit);
      }
      if (bit == bits - 1) {
        const int k_ref = k - bits / 2;  // truth at the middle of the cycle
        if (!scored(k_ref)) {
          bar.update(k + 1);
          continue;
        }
        ++res.scored_frames;
        cv::Mat h, lit, pv;
        rend.truth_maps(k_ref, h, lit, pv);
        const bool prof_cycle = profile && k_mid >= k - bits + 1 && k_mid <= k;
        for (int y = 0; y < img.rows; ++y)
          for (int x = 0; x < img.cols; ++x) {
            const bool lit_px = lit.at<std::uint8_t>(y, x) != 0;
            if (lit_px) ++res.visible;
            const int v = static_cast<int>(host::gray_decode(code.at<int>(y, x)));
            if (v <= 0 || v >= mod.projector.height) continue;  // all dark: shadow or no code
            // Intersect the camera ray with the projector row plane (P_p row y - v row z).
            const Eigen::Matrix<double, 1, 4> plane = pp_mat.row(1) - v * pp_mat.row(2);
            const Vec3 dir = cam_inv * Vec3(x, y, 1);
            const double den = plane.head<3>().dot(dir);
            if (std::abs(den) < 1e-12) continue;
            const double t = -(plane.head<3>().dot(cam_c) + plane(3)) / den;
            const Vec3 p = cam_c + t * dir;
            const double z_true = h.at<float>(y, x);
            sc.point(p.z(), z_true);
            if (!std::isnan(z_true)) {
              if (lit_px) ++res.identified;
              const float tv = pv.at<cv::Vec2f>(y, x)[1];
              if (!lit_px || std::abs(v - tv) > 1.0) ++res.wrong;
            }
            if (prof_cycle && y == img.rows / 2) profile->push_back({p.x(), p.z(), z_true});
          }
      }
      bar.update(k + 1);
      continue;
    }
    words.clear();
    eng->process_frame(img.data, words);
    parser.feed_words(words);
    truths[k] = rend.spot_truth(k, defs);
    Record record;
    while (parser.pop(record)) {
      if (method == "bsp") {
        rec->push(record, done);
      } else {
        // MSP: each region joins the nearest column; its ID is its order along the column.
        std::vector<std::vector<host::Spot>> cols(col_x.size());
        for (const Region& g : record.regions) {
          const host::Spot sp = host::spot_from_region(g);
          int best = -1;
          double bd = d::kColumnTolerancePx;
          for (size_t xi = 0; xi < col_x.size(); ++xi)
            if (std::abs(sp.x - col_x[xi]) <= bd)
              bd = std::abs(sp.x - col_x[xi]), best = static_cast<int>(xi);
          if (best >= 0) cols[best].push_back(sp);
        }
        const int kk = static_cast<int>(record.frame_index);
        if (!scored(kk)) continue;
        ++res.scored_frames;
        std::vector<SpotPoint> pts;
        for (size_t xi = 0; xi < cols.size(); ++xi) {
          auto& c = cols[xi];
          std::sort(c.begin(), c.end(), [&](const host::Spot& a, const host::Spot& b) {
            return row_dir > 0 ? a.y < b.y : a.y > b.y;
          });
          for (size_t j = 0; j < c.size() && static_cast<int>(j) < cfg.pattern.spots_y; ++j) {
            const cv::Point2d pc =
                host::spot_center(cfg.pattern, static_cast<int>(xi), static_cast<int>(j));
            cv::Vec3d X;
            double resid;
            if (!tri.triangulate(cv::Point2d(c[j].x, c[j].y), pc, X, resid)) continue;
            pts.push_back({c[j].x, c[j].y, static_cast<int>(xi), static_cast<int>(j),
                           Vec3(X[0], X[1], X[2]), c[j].size});
          }
        }
        score_spots(rend, kk, truths[kk], pts, sc, kk == k_mid ? profile : nullptr,
                    opt.profile_band_mm, detail, detail_tail, reach);
      }
    }
    bar.update(k + 1);
  }
  if (method == "bsp") {
    rec->flush(done);
    for (const host::FrameResult& fr : done) {
      const int k = static_cast<int>(fr.frame_index);
      if (k < warmup || k >= s.frames || !scored(k)) continue;
      ++res.scored_frames;
      std::vector<SpotPoint> pts;
      for (const host::SpotResult& sr : fr.spots)
        if (sr.identified() && sr.has_point)
          pts.push_back({sr.x_c, sr.y_c, sr.xi, sr.eta, Vec3(sr.point[0], sr.point[1], sr.point[2]),
                         sr.size});
      if (opt.track)
        for (const SpotPoint& p : pts)
          if (p.xi == opt.track_xi && p.eta == opt.track_eta) {
            Vec3 surf;
            opt.track->push_back({k / s.fps, p.point.z(),
                                  rend.surface_point(k, p.x_c, p.y_c, surf) ? surf.z() : NAN});
          }
      score_spots(rend, k, truths[k], pts, sc, k == k_mid ? profile : nullptr, opt.profile_band_mm,
                  detail, detail_tail, reach);
      // Regions without a point (no column, no ID, or the ID withdrawn), for the diagnosis.
      if (detail)
        for (const host::SpotResult& sr : fr.spots)
          if (!(sr.identified() && sr.has_point))
            *detail << k << ',' << sr.xi << ',' << sr.eta << ',' << sr.x_c << ',' << sr.y_c
                    << ",,,no_id," << sr.size << detail_tail;
    }
  }
  sc.finish();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

const char* detail_csv_header() {
  return "frame,xi,eta,x_c,y_c,z,z_true,status,size,method,speed\n";
}

std::string results_json(const std::vector<EvalResult>& rs) {
  std::ostringstream o;
  o.precision(6);
  o << "[\n";
  for (size_t i = 0; i < rs.size(); ++i) {
    const EvalResult& r = rs[i];
    o << "  {\"method\": \"" << r.method << "\", \"speed_mps\": " << r.speed_mps
      << ", \"engine\": \"" << r.engine << "\", \"frames\": " << r.frames
      << ", \"scored_frames\": " << r.scored_frames << ", \"points\": " << r.points
      << ", \"inaccurate_pct\": " << r.inaccurate_pct << ", \"rms_mm\": " << r.rms_mm
      << ", \"rms_inlier_mm\": " << r.rms_inlier_mm << ", \"max_abs_mm\": " << r.max_abs_mm
      << ", \"mean_top_mm\": " << r.mean_top_mm << ", \"visible\": " << r.visible
      << ", \"identified\": " << r.identified << ", \"identified_pct\": " << r.identified_pct
      << ", \"wrong_ids\": " << r.wrong << ", \"wrong_id_pct\": " << r.wrong_id_pct
      << ", \"seconds\": " << r.seconds << "}" << (i + 1 < rs.size() ? "," : "") << "\n";
  }
  o << "]\n";
  return o.str();
}

}  // namespace blinkspot::scene
