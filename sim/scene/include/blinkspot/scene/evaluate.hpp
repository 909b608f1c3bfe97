// evaluate.hpp: the end-to-end evaluation (seed section 4.3): render a scene, run the pipeline
// on every frame, reconstruct 3D points with BSP (the host), MSP or GS (baselines here), and
// score them against the renderer's ground truth.
//
// Scoring (docs/scene.md): a point is inaccurate when |z - z_true| >= 1.0 mm (seed Fig. 4.14),
// z_true being the height of the surface the camera sees along the point's own image ray
// (for BSP/MSP the measured centroid, for GS the pixel centre). An identified spot has the
// wrong ID when the visible true spot nearest to its centroid has another (xi, eta); for GS a
// pixel's code is wrong when it differs from the true projector row by more than one row.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "blinkspot/engine.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/scene/scene.hpp"

namespace blinkspot::scene {

struct EvalResult {
  std::string method;
  double speed_mps = 0;
  std::string engine;
  int frames = 0;
  int scored_frames = 0;  // frames (GS: cycles) that were scored
  long points = 0;        // scored 3D points
  double inaccurate_pct = 0;
  double rms_mm = 0;         // over all scored points
  double rms_inlier_mm = 0;  // over the accurate ones
  double max_abs_mm = 0;
  double mean_top_mm = 0;  // mean z of points whose true height is above 1 mm (object tops)
  long visible = 0;        // visible spots (GS: lit and seen pixels), summed over scored frames
  long identified = 0;     // of those, identified with a point
  double identified_pct = 0;
  long wrong = 0;           // identified points with a wrong ID (GS: wrong code)
  double wrong_id_pct = 0;  // of the identified points
  double seconds = 0;       // wall time of the run
};

// A measured point for the profile plots: module-frame x, measured z and true z.
struct ProfilePoint {
  double x, z, z_true;
};

struct EvalOptions {
  std::vector<std::string> methods = {"bsp", "msp", "gs"};
  std::vector<double> speeds;  // empty: the scene's own motion
  int frames = -1;             // override the scene's frame count
  bool progress = true;
  // Points of the frame (GS: cycle) nearest the sequence's middle within this distance of the
  // module-frame line y = 0 go to the profile (mm; BSP/MSP rows are ~5 mm apart).
  double profile_band_mm = 2.6;
  // Linear passes: only frames with the module within this distance of the pass centre are
  // scored (mm; 0: every frame), so that every speed is scored over the same stretch of scene
  // (the cuboid in view) instead of being diluted by empty level plane at high speeds.
  double window_mm = 30.0;
  // If set, a CSV row (detail_csv_header(): frame, xi, eta, x_c, y_c, z, z_true, status, size,
  // method, speed) is appended here for every scored BSP/MSP point, every BSP region without a
  // point and every missed visible spot, for diagnosis. GS scores pixels, not spots: no rows.
  std::ostream* detail = nullptr;
  // If non-null: time (s), measured z and true z of spot (track_xi, track_eta) in every scored
  // frame it was identified in (seed Fig. 4.17 follows the (7, 7)-th spot).
  std::vector<ProfilePoint>* track = nullptr;
  int track_xi = 7, track_eta = 7;
  // If non-null (`blinkspot eval --config`): the pipeline thresholds and the BSP tracker's
  // tracking and output parameters; the pattern is always the scene's.
  const host::HostConfig* config = nullptr;
};

using EngineFactory = std::function<std::unique_ptr<Engine>()>;

// Runs one method at one speed (NaN: the scene's own motion).
EvalResult evaluate_one(const Scene& scene, const std::string& method, double speed,
                        const EngineFactory& engine, const EvalOptions& opt,
                        std::vector<ProfilePoint>* profile = nullptr);

// The header line of the diagnosis CSV (EvalOptions::detail), with its newline.
const char* detail_csv_header();

// JSON array of results (the `blinkspot eval --json` format).
std::string results_json(const std::vector<EvalResult>& r);

// A line/marker plot as PNG (OpenCV drawing).
struct PlotSeries {
  std::string name;
  cv::Scalar colour;
  std::vector<cv::Point2d> points;
  bool line = true;     // connect the points
  bool markers = true;  // draw a marker at each point
  bool dashed = false;
  int marker = 3;  // radius in pixels
};
void write_plot(const std::string& path, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<PlotSeries>& series);

}  // namespace blinkspot::scene
