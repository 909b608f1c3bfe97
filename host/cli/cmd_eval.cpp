// blinkspot eval: renders a scene, runs the pipeline and the host (or a baseline) on every
// frame and scores the 3D points against the ground truth (docs/scene.md, seed section 4.3).
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#if defined(HAVE_BLINKSPOT_SCENE) && __has_include("blinkspot/host/reconstruct.hpp")
#define BLINKSPOT_EVAL 1
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/engine.hpp"
#include "blinkspot/host/args.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/host/patterns.hpp"
#include "blinkspot/scene/evaluate.hpp"
#include "blinkspot/scene/patterns.hpp"
#ifdef HAVE_BLINKSPOT_RTL_ENGINE
#include "blinkspot/cosim/rtl_engine.hpp"
#endif
#endif

namespace blinkspot::cli {
namespace {

#ifdef BLINKSPOT_EVAL
// Argument limits: far beyond any real use, they keep a typo from meaning hours of rendering.
constexpr int kMaxFrames = 1000000;
constexpr double kMaxSpeedMps = 100.0;  // module speed along X_c

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

scene::EngineFactory engine_factory(const std::string& name) {
  if (name == "fast") return [] { return make_fast_engine(); };
  if (name == "model") {
    // The largest build: any frame size the simulator renders fits.
    return [] { return make_model_engine(2048, 2048, 2048); };
  }
  if (name == "rtl") {
#ifdef HAVE_BLINKSPOT_RTL_ENGINE
    return [] { return cosim::make_rtl_engine(); };
#else
    throw std::runtime_error(
        "--engine rtl: this build has no rtl engine (configure with BLINKSPOT_WITH_RTL=ON)");
#endif
  }
  throw std::invalid_argument("unknown engine '" + name + "' (fast, model, rtl)");
}

cv::Scalar method_colour(const std::string& m) {
  if (m == "bsp") return cv::Scalar(200, 60, 20);  // BGR
  if (m == "msp") return cv::Scalar(30, 150, 30);
  return cv::Scalar(20, 20, 210);
}

constexpr const char* kUsageLine =
    "blinkspot eval --scene FILE|NAME [--speeds LIST] [--methods bsp,msp,gs]\n"
    "                      [--engine fast|model|rtl] [--config FILE] [--json FILE] [options]";
constexpr const char* kDescription =
    "Renders the scene, extracts region records with the engine, reconstructs 3D points\n"
    "(BSP: the host's tracker; MSP and GS: the baselines of seed 4.3.1) and scores them\n"
    "against the renderer's ground truth (docs/scene.md). BSP scores frames from 2Q on (the\n"
    "first full ID cycle): fewer frames are a usage error.\n"
    "Exit status: 0 ok, 1 bad scene or configuration file, I/O error; 2 bad arguments.";

void declare(host::Args& a) {
  constexpr const char* kMore = "\n                          ";
  a.option("scene", "FILE|NAME", "scene file or built-in (blinkspot scenes)");
  a.option("speeds", "LIST",
           std::string("comma-separated module speeds in m/s along X_c (centred") + kMore +
               "pass); default: the scene's own motion");
  a.option("methods", "LIST", "any of bsp, msp, gs (default bsp,msp,gs)");
  a.option("engine", "NAME", "fast (default), model (cycle model) or rtl (Verilated RTL)");
  a.option("config", "FILE",
           std::string("host configuration (docs/interfaces.md 4.5): the pipeline") + kMore +
               "thresholds and the BSP tracker's tracking and output sections" + kMore +
               "(the pattern is the scene's; default: the thesis's parameters)");
  a.option("json", "FILE", "write the results as a JSON array");
  a.option("frames", "N", "override the scene's frame count");
  a.option("profile-png", "FILE",
           std::string("centre-line profile (z against x) of the middle frame, per") + kMore +
               "method, at the first speed");
  a.option("speed-png", "FILE", "inaccurate points (%) against speed, per method");
  a.option("track-png", "FILE",
           std::string("z of BSP spot (7, 7) against time (seed Fig. 4.17); needs") + kMore +
               "bsp in --methods");
  a.option("detail-csv", "FILE",
           std::string("one CSV for the whole run: every scored spot point, BSP region") + kMore +
               "without a point and missed spot of every BSP/MSP run, with" + kMore +
               "method and speed columns (GS scores pixels: no rows; docs/scene.md)");
  a.flag("quiet", "no progress bars");
}

// A plot goes through cv::imencode, which picks the format from the extension: checked before
// the run rather than after it.
void check_image_name(const std::string& flag, const std::string& path) {
  if (path.empty()) throw host::UsageError(flag + " needs a file name");
  const std::size_t dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) ||
      dot + 1 == path.size())
    throw host::UsageError(flag + " '" + path +
                           "' has no file extension to choose an image format (e.g. .png)");
  if (!cv::haveImageWriter(path))
    throw host::UsageError(flag + " '" + path + "': no image format for the extension '" +
                           path.substr(dot) + "' (e.g. .png)");
}

int run_eval(const std::vector<std::string>& argv) {
  host::Args args(kUsageLine, kDescription);
  declare(args);
  std::string scene_arg, json, engine = "fast", profile_png, speed_png, track_png, config_path,
                               detail_csv;
  scene::EvalOptions opt;
  bool speeds_given = false;
  try {
    args.parse(argv);
    if (args.help_requested()) {
      std::fputs(args.help().c_str(), stdout);
      return kExitOk;
    }
    scene_arg = args.require("scene");
    if (auto v = args.get("speeds")) {
      const std::string list = *v;
      const std::vector<std::string> items = split(list);
      if (items.empty() || list.find(",,") != std::string::npos || list.front() == ',' ||
          list.back() == ',')
        throw host::UsageError("--speeds '" + list + "' is not a list of numbers");
      for (const auto& item : items)
        opt.speeds.push_back(host::parse_number("--speeds", item, -kMaxSpeedMps, kMaxSpeedMps));
      speeds_given = true;
    }
    if (auto v = args.get("methods")) {
      opt.methods = split(*v);
      for (const auto& m : opt.methods)
        if (m != "bsp" && m != "msp" && m != "gs")
          throw host::UsageError("unknown method '" + m + "' (bsp, msp, gs)");
      if (opt.methods.empty()) throw host::UsageError("--methods is empty");
    }
    if (auto v = args.get("engine")) {
      engine = *v;
      if (engine != "fast" && engine != "model" && engine != "rtl")
        throw host::UsageError("--engine '" + engine + "' is not fast, model or rtl");
    }
    if (auto v = args.get("config")) {
      if (v->empty()) throw host::UsageError("--config needs a file name");
      config_path = *v;
    }
    if (auto v = args.get("json")) {
      if (v->empty()) throw host::UsageError("--json needs a file name");
      json = *v;
    }
    if (auto v = args.get("frames")) opt.frames = host::parse_int("--frames", *v, 1, kMaxFrames);
    if (auto v = args.get("profile-png")) check_image_name("--profile-png", profile_png = *v);
    if (auto v = args.get("speed-png")) check_image_name("--speed-png", speed_png = *v);
    if (auto v = args.get("track-png")) check_image_name("--track-png", track_png = *v);
    if (auto v = args.get("detail-csv")) {
      if (v->empty()) throw host::UsageError("--detail-csv needs a file name");
      detail_csv = *v;
    }
    if (args.has("quiet")) opt.progress = false;
    const bool bsp = std::find(opt.methods.begin(), opt.methods.end(), "bsp") != opt.methods.end();
    if (!track_png.empty() && !bsp)
      throw host::UsageError("--track-png plots a BSP spot: it needs bsp in --methods");
  } catch (const host::UsageError& e) {
    std::fprintf(stderr, "blinkspot eval: %s\n(see 'blinkspot eval --help')\n", e.what());
    return kExitUsage;
  }
  host::HostConfig config;
  if (!config_path.empty()) {
    config = host::load_checked_config(config_path);  // throws: main() names the command
    opt.config = &config;
  }
  const scene::EngineFactory factory = engine_factory(engine);
  std::vector<scene::ProfilePoint> track;
  if (!track_png.empty()) opt.track = &track;
  const scene::Scene s = scene::resolve_scene(scene_arg);
  if (opt.config) {
    const std::string m = scene::pattern_mismatch(s, opt.config->pattern);
    if (!m.empty()) {
      std::fprintf(stderr, "blinkspot eval: error: %s: %s (the scene file defines the pattern)\n",
                   config_path.c_str(), m.c_str());
      return kExitFailure;
    }
  }
  // BSP scores frames from 2Q on (the first full ID cycle), GS whole Gray-code cycles: a
  // shorter run scores nothing.
  const int frames = opt.frames > 0 ? opt.frames : s.frames;
  const int first_scored = 2 * host::pattern_count(scene::host_pattern_params(s));
  auto wants = [&](const char* m) {
    return std::find(opt.methods.begin(), opt.methods.end(), m) != opt.methods.end();
  };
  std::string too_short;
  if (wants("bsp") && frames <= first_scored)
    too_short = "bsp scores frames from 2Q = " + std::to_string(first_scored) +
                " on (the first full ID cycle): it needs --frames " +
                std::to_string(first_scored + 1) + " or more";
  else if (wants("gs") && frames < s.pattern.gray_bits)
    too_short = "gs scores whole Gray-code cycles of " + std::to_string(s.pattern.gray_bits) +
                " frames: it needs --frames " + std::to_string(s.pattern.gray_bits) + " or more";
  if (!too_short.empty()) {
    std::fprintf(stderr,
                 "blinkspot eval: %s; this run has %d frames\n(see 'blinkspot eval --help')\n",
                 too_short.c_str(), frames);
    return kExitUsage;
  }
  // One diagnosis file for the whole run, opened before it (a bad path fails at once).
  host::OutputFile detail;
  if (!detail_csv.empty()) {
    detail = host::OutputFile(detail_csv);
    detail.write(scene::detail_csv_header());
  }
  std::vector<double> speeds = opt.speeds;
  if (!speeds_given) speeds = {NAN};
  std::vector<scene::EvalResult> results;
  std::map<std::string, std::vector<scene::ProfilePoint>> profile_points;
  for (size_t si = 0; si < speeds.size(); ++si)
    for (const std::string& m : opt.methods) {
      std::vector<scene::ProfilePoint> prof;
      std::ostringstream rows;
      opt.detail = detail.is_open() ? &rows : nullptr;
      results.push_back(scene::evaluate_one(s, m, speeds[si], factory, opt,
                                            si == 0 && !profile_png.empty() ? &prof : nullptr));
      if (detail.is_open()) detail.write(rows.str());
      const scene::EvalResult& r = results.back();
      std::printf(
          "%-4s %4.1f m/s  frames %4d  points %7ld  inaccurate %6.2f %%  rms %6.3f mm  (inliers "
          "%5.3f)  "
          "identified %6.2f %%  wrong ids %5.2f %%  [%.1f s]\n",
          r.method.c_str(), r.speed_mps, r.scored_frames, r.points, r.inaccurate_pct, r.rms_mm,
          r.rms_inlier_mm, r.identified_pct, r.wrong_id_pct, r.seconds);
      std::fflush(stdout);
      if (r.scored_frames == 0)
        std::fprintf(stderr,
                     "blinkspot eval: warning: %s at %.1f m/s scored no frame (none within the "
                     "scored window of docs/scene.md 5): its figures are empty\n",
                     r.method.c_str(), r.speed_mps);
      if (!prof.empty()) {
        std::sort(prof.begin(), prof.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
        profile_points[m] = prof;
      }
    }
  // Dense GS line at the back, then the truth (densest available), MSP, BSP markers on top.
  std::vector<scene::PlotSeries> profiles;
  const char* order[] = {"gs", "msp", "bsp"};
  std::string truth_from;
  for (const char* m : order)
    if (truth_from.empty() && profile_points.count(m)) truth_from = m;
  for (const char* m : order) {
    if (!profile_points.count(m)) continue;
    const bool gs = std::string(m) == "gs";
    scene::PlotSeries ps{m, method_colour(m), {}, gs, !gs, false};
    ps.marker = std::string(m) == "bsp" ? 5 : 3;
    for (const auto& p : profile_points[m]) ps.points.emplace_back(p.x, p.z);
    profiles.push_back(ps);
    if (truth_from == m) {
      scene::PlotSeries truth{"truth", cv::Scalar(110, 110, 110), {}, true, false, true};
      for (const auto& p : profile_points[m]) truth.points.emplace_back(p.x, p.z_true);
      profiles.push_back(truth);
    }
  }
  if (detail.is_open()) detail.close();
  if (!json.empty()) host::write_file(json, scene::results_json(results));
  if (!profile_png.empty())
    scene::write_plot(profile_png, "centre-line profile: " + s.name, "x (mm, module frame)",
                      "z (mm)", profiles);
  if (!track_png.empty()) {
    scene::PlotSeries meas{"bsp (7, 7)", method_colour("bsp"), {}, false, true, false};
    scene::PlotSeries truth{"truth", cv::Scalar(110, 110, 110), {}, false, true, false};
    truth.marker = 1;
    meas.marker = 2;
    for (const auto& p : track) {
      meas.points.emplace_back(p.x, p.z);
      truth.points.emplace_back(p.x, p.z_true);
    }
    scene::write_plot(track_png, "spot (7, 7) over time: " + s.name, "t (s)", "z (mm)",
                      {meas, truth});
  }
  if (!speed_png.empty()) {
    std::vector<scene::PlotSeries> series;
    for (const std::string& m : opt.methods) {
      scene::PlotSeries ps{m + " (sim)", method_colour(m), {}, true, true, false};
      for (const auto& r : results)
        if (r.method == m) ps.points.emplace_back(r.speed_mps, r.inaccurate_pct);
      series.push_back(ps);
    }
    // The seed's Fig. 4.14 values (section 4.3.3) for comparison.
    scene::PlotSeries gs{"gs (thesis)", method_colour("gs"), {}, true, true, true};
    const double gs_pct[] = {0.0, 2.6, 4.7, 5.2, 6.1, 6.5};
    for (int i = 0; i < 6; ++i) gs.points.emplace_back(0.2 * i, gs_pct[i]);
    scene::PlotSeries bsp{"bsp (thesis)", method_colour("bsp"), {}, true, true, true};
    for (int i = 0; i < 6; ++i) bsp.points.emplace_back(0.2 * i, 0.0);
    series.push_back(gs);
    series.push_back(bsp);
    scene::write_plot(speed_png, "inaccurate points (|z - z_true| >= 1 mm) vs speed: " + s.name,
                      "module speed (m/s)", "inaccurate (%)", series);
  }
  return kExitOk;
}
#else
int run_eval(const std::vector<std::string>&) {
  std::fprintf(stderr,
               "blinkspot eval: built without the scene simulator or the host reconstruction\n");
  return kExitFailure;
}
#endif

}  // namespace
}  // namespace blinkspot::cli

BLINKSPOT_COMMAND(eval, "render, reconstruct and score a scene against ground truth (sim/scene)",
                  blinkspot::cli::run_eval);
