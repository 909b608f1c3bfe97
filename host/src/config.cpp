#include "blinkspot/host/config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "blinkspot/host/file_storage.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/params.hpp"

namespace blinkspot::host {
namespace {

// A section of the file: key -> how to read it into the struct.
using Reader = std::function<void(const cv::FileNode&, const std::string& where)>;

double read_number(const cv::FileNode& n, const std::string& where) {
  if (!n.isInt() && !n.isReal()) throw std::runtime_error(where + " must be a number");
  const double v = n.real();
  if (!std::isfinite(v)) throw std::runtime_error(where + " must be finite");
  return v;
}

int read_int(const cv::FileNode& n, const std::string& where) {
  const double v = read_number(n, where);
  if (v != std::floor(v) || std::fabs(v) > 1e9)
    throw std::runtime_error(where + " must be an integer");
  return static_cast<int>(v);
}

bool read_bool(const cv::FileNode& n, const std::string& where) {
  if (n.isInt()) {
    const int v = static_cast<int>(n);
    if (v == 0 || v == 1) return v == 1;  // (2 is more likely a typo than a "yes")
  }
  if (n.isString()) {
    const std::string s = n.string();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  throw std::runtime_error(where + " must be true/false (or 1/0)");
}

std::string read_string(const cv::FileNode& n, const std::string& where) {
  if (!n.isString()) throw std::runtime_error(where + " must be a string");
  return n.string();
}

// "FILE: section.key": the file's name ends in ':' (the root), keys are joined by '.'.
std::string child_name(const std::string& where, const std::string& key) {
  return where + (!where.empty() && where.back() == ':' ? " " : ".") + key;
}

void read_section(const cv::FileNode& node, const std::string& where,
                  const std::map<std::string, Reader>& keys) {
  if (node.empty() || node.isNone()) return;
  if (!node.isMap()) throw std::runtime_error(where + " must be a mapping");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const cv::FileNode child = *it;
    const std::string key = child.name();
    const auto k = keys.find(key);
    if (k == keys.end()) {
      std::string known;
      for (const auto& kv : keys) known += (known.empty() ? "" : ", ") + kv.first;
      throw std::runtime_error(child_name(where, key) + " is not a known key (known: " + known +
                               ")");
    }
    k->second(child, child_name(where, key));
  }
}

}  // namespace

HostConfig load_config(const std::string& path) {
  cv::FileStorage fs = open_file_storage(path, "YAML/JSON file");
  HostConfig c;
  auto num = [](double& v) {
    return [&v](const cv::FileNode& n, const std::string& w) { v = read_number(n, w); };
  };
  auto integer = [](int& v) {
    return [&v](const cv::FileNode& n, const std::string& w) { v = read_int(n, w); };
  };
  auto opt_int = [](std::optional<int>& v) {
    return [&v](const cv::FileNode& n, const std::string& w) { v = read_int(n, w); };
  };
  auto boolean = [](bool& v) {
    return [&v](const cv::FileNode& n, const std::string& w) { v = read_bool(n, w); };
  };
  PatternParams& p = c.pattern;
  TrackingParams& t = c.tracking;
  OutputParams& o = c.output;
  try {
    const cv::FileNode root = fs.root();
    read_section(
        root, path + ":",
        {{"pattern",
          [&](const cv::FileNode& n, const std::string& w) {
            read_section(n, w,
                         {{"spots_x", integer(p.spots_x)},
                          {"spots_y", integer(p.spots_y)},
                          {"w_small", integer(p.w_small)},
                          {"w_large", integer(p.w_large)},
                          {"interval_x", integer(p.interval_x)},
                          {"interval_y", integer(p.interval_y)},
                          {"first_x", opt_int(p.first_x)},
                          {"first_y", opt_int(p.first_y)},
                          {"projector_width", integer(p.projector_width)},
                          {"projector_height", integer(p.projector_height)}});
          }},
         {"tracking",
          [&](const cv::FileNode& n, const std::string& w) {
            read_section(n, w,
                         {{"theta_d", num(t.theta_d)},
                          {"theta_g", num(t.theta_g)},
                          {"theta_j", num(t.theta_j)},
                          {"theta_s", num(t.theta_s)},
                          {"theta_i", num(t.theta_i)},
                          {"k_p", integer(t.k_p)},
                          {"k_f", integer(t.k_f)},
                          {"column_x0", num(t.column_x0)},
                          {"column_pitch", num(t.column_pitch)},
                          {"row_order", integer(t.row_order)},
                          {"max_track_gap", integer(t.max_track_gap)},
                          {"check_blink_state", integer(t.check_blink_state)},
                          {"check_cycle", boolean(t.check_cycle)},
                          {"min_size_ratio", num(t.min_size_ratio)},
                          {"max_size_ratio", num(t.max_size_ratio)},
                          {"shift_gate", num(t.shift_gate)},
                          {"max_cell_rows", integer(t.max_cell_rows)},
                          {"interpolate_from_modes", boolean(t.interpolate_from_modes)},
                          {"max_id_residual", num(t.max_id_residual)},
                          {"predict_motion", boolean(t.predict_motion)},
                          {"velocity_gain", num(t.velocity_gain)},
                          {"undistort_tolerance", num(t.undistort_tolerance)},
                          {"undistort_iterations", integer(t.undistort_iterations)},
                          {"undistort_grid", integer(t.undistort_grid)}});
          }},
         {"output",
          [&](const cv::FileNode& n, const std::string& w) {
            read_section(n, w,
                         {{"csv", boolean(o.csv)},
                          {"ply", [&](const cv::FileNode& m,
                                      const std::string& ww) { o.ply = read_string(m, ww); }},
                          {"overlay", boolean(o.overlay)},
                          {"max_residual", num(o.max_residual)}});
          }},
         {"pipeline", [&](const cv::FileNode& n, const std::string& w) {
            read_section(n, w, {{"theta_b", integer(c.theta_b)}, {"theta_l", integer(c.theta_l)}});
          }}});
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": " + e.msg);
  }
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return c;
}

void save_config(const std::string& path, const HostConfig& c) {
  const PatternParams& p = c.pattern;
  const TrackingParams& t = c.tracking;
  write_file_storage(path, [&](cv::FileStorage& fs) {
    fs << "pattern"
       << "{";
    fs << "spots_x" << p.spots_x << "spots_y" << p.spots_y << "w_small" << p.w_small << "w_large"
       << p.w_large << "interval_x" << p.interval_x << "interval_y" << p.interval_y;
    if (p.first_x) fs << "first_x" << *p.first_x;
    if (p.first_y) fs << "first_y" << *p.first_y;
    fs << "projector_width" << p.projector_width << "projector_height" << p.projector_height;
    fs << "}";
    fs << "tracking"
       << "{";
    fs << "theta_d" << t.theta_d << "theta_g" << t.theta_g << "theta_j" << t.theta_j << "theta_s"
       << t.theta_s << "theta_i" << t.theta_i << "k_p" << t.k_p << "k_f" << t.k_f << "column_x0"
       << t.column_x0 << "column_pitch" << t.column_pitch << "row_order" << t.row_order
       << "max_track_gap" << t.max_track_gap << "check_blink_state" << t.check_blink_state
       << "check_cycle" << static_cast<int>(t.check_cycle) << "min_size_ratio" << t.min_size_ratio
       << "max_size_ratio" << t.max_size_ratio << "shift_gate" << t.shift_gate << "max_cell_rows"
       << t.max_cell_rows << "interpolate_from_modes" << static_cast<int>(t.interpolate_from_modes)
       << "max_id_residual" << t.max_id_residual << "predict_motion"
       << static_cast<int>(t.predict_motion) << "velocity_gain" << t.velocity_gain
       << "undistort_tolerance" << t.undistort_tolerance << "undistort_iterations"
       << t.undistort_iterations << "undistort_grid" << t.undistort_grid;
    fs << "}";
    fs << "output"
       << "{";
    fs << "csv" << static_cast<int>(c.output.csv) << "ply" << c.output.ply << "overlay"
       << static_cast<int>(c.output.overlay) << "max_residual" << c.output.max_residual;
    fs << "}";
    fs << "pipeline"
       << "{"
       << "theta_b" << c.theta_b << "theta_l" << c.theta_l << "}";
  });
}

void validate(const HostConfig& c) {
  validate(c.pattern);
  const TrackingParams& t = c.tracking;
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (t.theta_d <= 0) fail("tracking.theta_d (θ_D) must be positive");
  if (t.theta_g <= 0) fail("tracking.theta_g (θ_G) must be positive");
  if (t.theta_j < 0) fail("tracking.theta_j (θ_J) must be >= 0 (0: off)");
  if (t.check_blink_state < 0 || t.check_blink_state > 2)
    fail("tracking.check_blink_state must be 0, 1 or 2");
  if (t.min_size_ratio < 0 || t.min_size_ratio >= 1)
    fail("tracking.min_size_ratio must be in [0, 1) (0: off)");
  if (t.max_size_ratio != 0 && !(t.max_size_ratio > 1))
    fail("tracking.max_size_ratio must be 0 (off) or above 1");
  if (t.shift_gate < 0) fail("tracking.shift_gate must be >= 0 (0: off)");
  if (t.max_cell_rows < 0) fail("tracking.max_cell_rows must be >= 0 (0: off)");
  if (!(t.max_id_residual >= 0)) fail("tracking.max_id_residual must be >= 0 (0: off)");
  if (t.theta_s <= 0 || t.theta_s >= 1) fail("tracking.theta_s (θ_S) must be in (0, 1)");
  if (t.theta_i <= 0) fail("tracking.theta_i (θ_I) must be positive");
  if (t.k_p < 0) fail("tracking.k_p (K_p) must be >= 0");
  if (t.k_f < 0) fail("tracking.k_f (K_f) must be >= 0");
  if (t.column_pitch < 0) fail("tracking.column_pitch must be >= 0 (0: from the calibration)");
  if (t.row_order < -1 || t.row_order > 1) fail("tracking.row_order must be -1, 0 or 1");
  if (t.max_track_gap < 0) fail("tracking.max_track_gap must be >= 0");
  if (t.velocity_gain < 0 || t.velocity_gain > 1) fail("tracking.velocity_gain must be in 0..1");
  if (t.undistort_tolerance < 0) fail("tracking.undistort_tolerance must be >= 0");
  if (t.undistort_iterations < 1) fail("tracking.undistort_iterations must be >= 1");
  if (t.undistort_grid < 0) fail("tracking.undistort_grid must be >= 0 (0: no table)");
  // The mode filter's window counts votes in 8 bits.
  if (t.k_p + t.k_f + 1 > std::numeric_limits<std::uint8_t>::max())
    fail("tracking.k_p + tracking.k_f must be below 255");
  if (c.output.ply != "merged" && c.output.ply != "per-frame" && c.output.ply != "none")
    fail("output.ply must be merged, per-frame or none (is '" + c.output.ply + "')");
  if (c.output.max_residual < 0) fail("output.max_residual must be >= 0");
  if (c.theta_b < 0 || c.theta_b > std::numeric_limits<std::uint8_t>::max())
    fail("pipeline.theta_b (θ_B) must be in 0..255");
  if (c.theta_l < 1 || c.theta_l > kMaxThetaL) fail("pipeline.theta_l (θ_L) must be in 1..16");
}

HostConfig load_checked_config(const std::string& path) {
  HostConfig c = load_config(path);
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return c;
}

}  // namespace blinkspot::host
