// config.hpp: every host parameter in one place, with the thesis's defaults (seed, section
// 4.3.1), loaded from one YAML or JSON file (OpenCV FileStorage; docs/interfaces.md section 4.5).
// Every `blinkspot` command accepts the same file through --config.
#pragma once

#include <string>

#include "blinkspot/host/patterns.hpp"

namespace blinkspot::host {

// Section 4.2.1 (3): tracking and ID decoding.
struct TrackingParams {
  double theta_d = 15.0;  // θ_D: largest |X - X_c^xi| for a region to join column xi (px)
  double theta_g = 15.0;  // θ_G: largest |Y - predicted Y| for a frame-to-frame match (px)
  // θ_J: a spot further than this from an established track's predicted Y (but within θ_G) has
  // jumped (a depth edge) and starts a new track instead of continuing that one; well below half
  // the camera row pitch, a jumped spot can then not continue the neighbouring row's track
  // (docs/host.md T12). 0: θ_G alone.
  double theta_j = 8.0;
  double theta_s = 0.7;   // θ_S: total-area ratio below which a frame is a start-bit frame
  double theta_i = 12.0;  // θ_I: largest size difference to a reference size (pixels of area)
  int k_p = 18;           // K_p: past frames of the temporal mode filter (Eq. 4.23)
  int k_f = 18;           // K_f: future frames (0: causal, no added latency)
  // Column positions X_c^xi = column_x0 + column_pitch * xi in camera pixels (Eq. 4.13, D_c and
  // X_c^0). column_pitch = 0 derives every column from the calibration instead (the epipolar
  // line of the column's middle spot), which also allows slightly tilted columns.
  double column_x0 = 0.0;
  double column_pitch = 0.0;
  // +1: row IDs grow with Y_c; -1: they fall; 0: derived from the calibration.
  int row_order = 0;
  // A track survives this many frames without a region (0: Q - 1, the reach of Eq. 4.15).
  int max_track_gap = 0;
  // Withdraw a region's ID when its size contradicts the blink state that ID has in the
  // region's frame (Eq. 4.18 against the track's reference sizes; docs/host.md T13): 0 never,
  // 1 when the size is the other state, 2 also when it is neither state within θ_I.
  int check_blink_state = 1;
  // With check_blink_state >= 1, also withdraw the ID when the region's track, in another frame
  // of the same projector cycle (those already seen), had the other blink state than the ID has
  // there: the start- and end-bit frames, where every spot has the same size, and frames whose
  // own bit happens to agree can then still catch a neighbouring row's spot (docs/host.md T17).
  bool check_cycle = true;
  // Withdraw a region's ID when its size is below this fraction of the frame's median size of
  // the spots in the blink state its ID expects (medians of the latest start- and end-bit
  // frames): a fragment of a spot cut by a depth edge, whose centroid is displaced (docs/host.md
  // T14). 0: off.
  double min_size_ratio = 0.5;
  // Withdraw a region's ID when its size is above this multiple of the same median: two
  // neighbouring spots merged into one region (a spot cut by a depth edge touching the next
  // one), whose centroid lies between them (docs/host.md T16). 0: off.
  double max_size_ratio = 1.3;
  // Withdraw a region's ID when it lies more than this from its established track's predicted
  // Y (px) and its size is neither blink state within θ_I: a spot that a depth edge is passing
  // through, partly hidden, its centroid displaced (docs/host.md T19). 0: off.
  double shift_gate = 1.5;
  // Withdraw a region's ID when its cell bounding box spans more than this many cell rows
  // (4 pixels each) along Y: one spot is at most 3 cells tall (a large spot is about 7 px), so a
  // taller region holds the parts of a spot that a depth edge cut onto two surfaces, or two
  // spots, and its centroid lies between them; such a region also continues no track
  // (docs/host.md T20). Needs the regions' bounding boxes (records); 0: off.
  int max_cell_rows = 4;
  // Eq. 4.22 for spots it leaves unknown also from the neighbours' mode-filtered IDs where
  // their own frame decoded none (a column below a depth edge, all on new tracks; docs/host.md
  // T21).
  bool interpolate_from_modes = true;
  // Withdraw a region's ID when its triangulation residual (RMS reprojection error over the
  // camera and projector coordinates, px) exceeds this: the centroid lies off the epipolar line
  // of the spot its ID names, so the ID names another spot (the neighbouring row's) or the
  // centroid is not the spot's (docs/host.md T22). Needs a calibration; 0: off.
  double max_id_residual = 1.2;
  // Predict the next Y from the track's velocity along the column (motion along the columns).
  bool predict_motion = true;
  // Weight of the newest frame-to-frame step in the track's velocity estimate (0..1).
  double velocity_gain = 0.5;
  // Lens undistortion: the fixed-point iteration of cv::undistortPoints, which stops when a step
  // moves the point by less than undistort_tolerance (normalized image units) or after
  // undistort_iterations steps, solves a table of nodes undistort_grid camera pixels apart once;
  // spots are then undistorted by bilinear interpolation in it (error below 1e-3 px for
  // ordinary lenses, tested). undistort_grid = 0 iterates for every spot instead.
  double undistort_tolerance = 1e-12;
  int undistort_iterations = 50;
  int undistort_grid = 4;
};

// What `blinkspot reconstruct` writes.
struct OutputParams {
  bool csv = true;             // points.csv (docs/interfaces.md section 4.3)
  std::string ply = "merged";  // "merged" (points.ply), "per-frame" (ply/frame_N.ply), "none"
  bool overlay = false;        // overlay/frame_N.png with each spot's ID
  double max_residual = 0.0;   // drop points whose residual exceeds this (px); 0 keeps all
};

struct HostConfig {
  PatternParams pattern;
  TrackingParams tracking;
  OutputParams output;
  // The pipeline's thresholds (seed, section 4.3.1: θ_B = 50, θ_L = 1); `blinkspot extract`
  // programs them, `blinkspot reconstruct` warns when the records say otherwise.
  int theta_b = 50;
  int theta_l = 1;
};

// Reads a YAML (.yaml/.yml) or JSON (.json) file; absent keys keep their defaults. Throws
// std::runtime_error naming the file and the bad key; unknown keys are errors too (typos), and
// so is a key or section written twice.
HostConfig load_config(const std::string& path);
void save_config(const std::string& path, const HostConfig& c);
// Throws std::invalid_argument naming the first out-of-range parameter.
void validate(const HostConfig& c);
// load_config, then validate: what a command's --config FILE takes (a bad key, value or file
// throws, naming the file).
HostConfig load_checked_config(const std::string& path);

}  // namespace blinkspot::host
