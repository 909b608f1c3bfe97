// blinkspot eval: renders a scene, runs the pipeline and the host (or a baseline) on every
// frame and scores the 3D points against the ground truth (docs/scene.md, seed section 4.3).
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#if defined(HAVE_BLINKSPOT_SCENE) && __has_include("blinkspot/host/reconstruct.hpp")
#define BLINKSPOT_EVAL 1
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "blinkspot/engine.hpp"
#include "blinkspot/host/args.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/scene/evaluate.hpp"
#include "blinkspot/scene/patterns.hpp"
#ifdef HAVE_BLINKSPOT_RTL_ENGINE
#include "blinkspot/cosim/rtl_engine.hpp"
#endif
#endif

namespace blinkspot::cli {
namespace {

const char* kUsage =
    "usage: blinkspot eval --scene FILE|NAME [--speeds LIST] [--methods bsp,msp,gs]\n"
    "                      [--engine fast|model|rtl] [--config FILE] [--json FILE] [options]\n\n"
    "Renders the scene, extracts region records with the engine, reconstructs 3D points\n"
    "(BSP: the host's tracker; MSP and GS: the baselines of seed 4.3.1) and scores them\n"
    "against the renderer's ground truth (docs/scene.md).\n\n"
    "  --scene FILE|NAME  scene file or built-in (blinkspot scenes)\n"
    "  --speeds LIST      comma-separated module speeds in m/s along X_c (centred pass);\n"
    "                     default: the scene's own motion\n"
    "  --methods LIST     any of bsp, msp, gs (default bsp,msp,gs)\n"
    "  --engine NAME      fast (default), model (cycle model) or rtl (Verilated RTL)\n"
    "  --config FILE      host configuration (docs/interfaces.md 4.5): the pipeline\n"
    "                     thresholds and the BSP tracker's tracking and output sections (the\n"
    "                     pattern is the scene's; default: the thesis's parameters)\n"
    "  --json FILE        write the results as a JSON array\n"
    "  --frames N         override the scene's frame count\n"
    "  --profile-png FILE centre-line profile (z against x) of the middle frame, per method,\n"
    "                     at the first speed\n"
    "  --speed-png FILE   inaccurate points (%) against speed, per method\n"
    "  --track-png FILE   z of BSP spot (7, 7) against time (seed Fig. 4.17)\n"
    "  --detail-csv FILE  every scored spot point and missed spot (diagnosis)\n"
    "  --quiet            no progress bars\n";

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

int run_eval(const std::vector<std::string>& args) {
  std::string scene_arg, json, engine = "fast", profile_png, speed_png, track_png, config_path;
  scene::EvalOptions opt;
  bool speeds_given = false;
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        std::printf("%s", kUsage);
        return kExitOk;
      } else if (a == "--scene") {
        scene_arg = value();
      } else if (a == "--speeds") {
        const std::string list = value();
        const std::vector<std::string> items = split(list);
        if (items.empty() || list.find(",,") != std::string::npos || list.front() == ',' ||
            list.back() == ',')
          throw std::invalid_argument("--speeds '" + list + "' is not a list of numbers");
        for (const auto& v : items)
          opt.speeds.push_back(host::parse_number("--speeds", v, -kMaxSpeedMps, kMaxSpeedMps));
        speeds_given = true;
      } else if (a == "--methods") {
        opt.methods = split(value());
        for (const auto& m : opt.methods)
          if (m != "bsp" && m != "msp" && m != "gs")
            throw std::invalid_argument("unknown method '" + m + "' (bsp, msp, gs)");
      } else if (a == "--engine") {
        engine = value();
      } else if (a == "--config") {
        config_path = value();
      } else if (a == "--json") {
        json = value();
      } else if (a == "--frames") {
        opt.frames = host::parse_int(a, value(), 1, kMaxFrames);
      } else if (a == "--profile-png") {
        profile_png = value();
      } else if (a == "--speed-png") {
        speed_png = value();
      } else if (a == "--track-png") {
        track_png = value();
      } else if (a == "--detail-csv") {
        opt.detail_csv = value();
      } else if (a == "--quiet") {
        opt.progress = false;
      } else {
        throw std::invalid_argument("unknown option " + a);
      }
    }
    if (scene_arg.empty()) throw std::invalid_argument("need --scene");
    if (opt.methods.empty()) throw std::invalid_argument("--methods is empty");
  } catch (const std::exception& e) {  // std::invalid_argument, host::UsageError
    std::fprintf(stderr, "blinkspot eval: %s\n\n%s", e.what(), kUsage);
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
  std::vector<double> speeds = opt.speeds;
  if (!speeds_given) speeds = {NAN};
  std::vector<scene::EvalResult> results;
  std::map<std::string, std::vector<scene::ProfilePoint>> profile_points;
  for (size_t si = 0; si < speeds.size(); ++si)
    for (const std::string& m : opt.methods) {
      std::vector<scene::ProfilePoint> prof;
      results.push_back(scene::evaluate_one(s, m, speeds[si], factory, opt,
                                            si == 0 && !profile_png.empty() ? &prof : nullptr));
      const scene::EvalResult& r = results.back();
      std::printf(
          "%-4s %4.1f m/s  frames %4d  points %7ld  inaccurate %6.2f %%  rms %6.3f mm  (inliers "
          "%5.3f)  "
          "identified %6.2f %%  wrong ids %5.2f %%  [%.1f s]\n",
          r.method.c_str(), r.speed_mps, r.scored_frames, r.points, r.inaccurate_pct, r.rms_mm,
          r.rms_inlier_mm, r.identified_pct, r.wrong_id_pct, r.seconds);
      std::fflush(stdout);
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
int run_eval(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  std::fprintf(stderr,
               "blinkspot eval: built without the scene simulator or the host reconstruction\n");
  return kExitFailure;
}
#endif

}  // namespace
}  // namespace blinkspot::cli

BLINKSPOT_COMMAND(eval, "render, reconstruct and score a scene against ground truth (sim/scene)",
                  blinkspot::cli::run_eval);
