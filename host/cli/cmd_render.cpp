// blinkspot render: renders what the HFR camera captures of a scene (docs/scene.md), with the
// ground truth and the module's exact calibration.
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#ifdef HAVE_BLINKSPOT_SCENE
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "blinkspot/host/args.hpp"
#include "blinkspot/host/config.hpp"
#include "blinkspot/host/output_file.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/progress.hpp"
#include "blinkspot/scene/renderer.hpp"
#endif

namespace blinkspot::cli {
namespace {

#ifdef HAVE_BLINKSPOT_SCENE

// Argument limits: far beyond any real use, they keep a typo from meaning hours of rendering.
constexpr int kMaxFrames = 1000000;
constexpr double kMaxSpeedMps = 100.0;  // module speed along X_c
constexpr int kMaxThreads = 256;

constexpr const char* kUsageLine = "blinkspot render --scene FILE|NAME --out DIR [options]";
constexpr const char* kDescription =
    "Renders the camera frames of a scene lit by its projector pattern sequence.\n\n"
    "Always written: calibration.yaml (docs/interfaces.md 4.4), spots.csv (per frame and spot:\n"
    "true image position, visibility and 3D point), poses.csv (module offset per frame).\n"
    "A DIR that already holds render outputs (frame_NNNNNN.png, frames.raw, spots.csv,\n"
    "poses.csv, calibration.yaml, truth/height_NNNNNN.png) is refused unless --overwrite is\n"
    "given, which first removes exactly those files (nothing else in DIR).\n"
    "Exit status: 0 ok, 1 bad scene or configuration file, an earlier render in DIR, I/O error;\n"
    "2 bad arguments.";

void declare(host::Args& a) {
  a.option("scene", "FILE|NAME",
           "scene file (JSON/YAML, docs/scene.md) or built-in (blinkspot scenes)");
  a.option("out", "DIR", "output directory (created)");
  a.option("pattern", "TYPE", "bsp, msp or gs (default: the scene's)");
  a.option("frames", "N", "override the scene's frame count");
  a.option("speed", "MPS", "module speed along X_c in m/s (linear motion, centred pass)");
  a.option("format", "png|raw",
           "frames as frame_NNNNNN.png (default) or one frames.raw (8-bit,\n"
           "                          row-major, frame after frame)");
  a.flag("truth", "also write truth/height_NNNNNN.png (16-bit, 0.01 mm units, 0 = none)");
  a.option("seed", "N", "noise seed");
  a.option("threads", "N", "render threads (default 1)");
  a.flag("quiet", "no progress bar");
  a.option("config", "FILE",
           "host configuration (docs/interfaces.md 4.5) the records will be\n"
           "                          reconstructed with: an error unless its pattern section\n"
           "                          describes the scene's spots and projector (the scene file\n"
           "                          defines them)");
  a.flag("overwrite",
         "replace an earlier render in DIR: remove its frame, truth, spots,\n"
         "                          poses and calibration files first");
}

bool is_numbered(const std::string& name, const std::string& prefix, const std::string& suffix) {
  if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  for (std::size_t i = prefix.size(); i < name.size() - suffix.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  return true;
}

// The files of an earlier render in `dir` (the ones render writes; nothing else).
std::vector<std::filesystem::path> render_outputs(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<fs::path> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const char* f : {"calibration.yaml", "spots.csv", "poses.csv", "frames.raw"})
    if (fs::exists(fs::path(dir) / f, ec)) found.push_back(fs::path(dir) / f);
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (is_numbered(e.path().filename().string(), "frame_", ".png")) found.push_back(e.path());
  const fs::path truth = fs::path(dir) / "truth";
  if (fs::is_directory(truth, ec))
    for (const auto& e : fs::directory_iterator(truth, ec))
      if (is_numbered(e.path().filename().string(), "height_", ".png")) found.push_back(e.path());
  std::sort(found.begin(), found.end());
  return found;
}

void make_dir(const std::string& d) {
  if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create directory " + d);
}

int run_render(const std::vector<std::string>& argv) {
  host::Args args(kUsageLine, kDescription);
  declare(args);
  std::string scene_arg, out, pattern, format = "png", config_path;
  int frames = -1, threads = 1;
  long seed = -1;
  double speed = NAN;
  bool truth = false, quiet = false, overwrite = false;
  try {
    args.parse(argv);
    if (args.help_requested()) {
      std::fputs(args.help().c_str(), stdout);
      return kExitOk;
    }
    scene_arg = args.require("scene");
    out = args.require("out");
    if (auto v = args.get("pattern")) {
      pattern = *v;
      if (pattern != "bsp" && pattern != "msp" && pattern != "gs")
        throw host::UsageError("--pattern '" + pattern + "' is not bsp, msp or gs");
    }
    if (auto v = args.get("frames")) frames = host::parse_int("--frames", *v, 1, kMaxFrames);
    if (auto v = args.get("speed"))
      speed = host::parse_number("--speed", *v, -kMaxSpeedMps, kMaxSpeedMps);
    if (auto v = args.get("format")) {
      format = *v;
      if (format != "png" && format != "raw")
        throw host::UsageError("--format '" + format + "' is not png or raw");
    }
    if (auto v = args.get("seed"))
      seed = host::parse_int("--seed", *v, 0, std::numeric_limits<int>::max());
    if (auto v = args.get("threads")) threads = host::parse_int("--threads", *v, 1, kMaxThreads);
    if (auto v = args.get("config")) {
      if (v->empty()) throw host::UsageError("--config needs a file name");
      config_path = *v;
    }
    truth = args.has("truth");
    quiet = args.has("quiet");
    overwrite = args.has("overwrite");
  } catch (const host::UsageError& e) {
    std::fprintf(stderr, "blinkspot render: %s\n(see 'blinkspot render --help')\n", e.what());
    return kExitUsage;
  }
  scene::Scene s = scene::resolve_scene(scene_arg);
  if (frames > 0) s.frames = frames;
  if (!std::isnan(speed)) s.set_speed(speed);
  if (seed >= 0) s.render.seed = static_cast<unsigned>(seed);
  if (!pattern.empty()) s.pattern.type = pattern;
  s.render.threads = threads;
  if (!config_path.empty() && s.pattern.type != "gs") {
    const host::HostConfig c = host::load_checked_config(config_path);  // throws: see main()
    const std::string m = scene::pattern_mismatch(s, c.pattern);
    if (!m.empty())
      throw std::runtime_error(config_path + ": " + m +
                               " (the scene file defines the rendered pattern)");
  }
  // An earlier render in DIR would leave its frames beside the new ones (a folder that mixes
  // two scenes for `blinkspot extract DIR`): refused, or with --overwrite removed first.
  const std::vector<std::filesystem::path> old = render_outputs(out);
  if (!old.empty() && !overwrite) {
    std::fprintf(stderr,
                 "blinkspot render: error: %s already holds render outputs (%zu files, e.g. %s): "
                 "give another --out, or --overwrite to remove them first\n",
                 out.c_str(), old.size(), old.front().filename().c_str());
    return kExitFailure;
  }
  for (const auto& p : old) {
    std::error_code ec;
    if (!std::filesystem::remove(p, ec) || ec)
      throw std::runtime_error(p.string() + ": cannot remove it: " + ec.message());
  }
  const std::vector<cv::Mat> seq = scene::pattern_sequence(s, s.pattern.type);
  scene::Renderer r(s);
  make_dir(out);
  if (truth) make_dir(out + "/truth");
  scene::write_calibration(r.module(), out + "/calibration.yaml");
  host::OutputFile spots(out + "/spots.csv"), poses(out + "/poses.csv");
  spots.write("frame,xi,eta,lit,visible,u,v,x,y,z\n");
  poses.write("frame,t,x,y,z\n");
  host::OutputFile raw;
  if (format == "raw") raw = host::OutputFile(out + "/frames.raw");
  const std::vector<scene::SpotDef> defs =
      s.pattern.type == "gs" ? std::vector<scene::SpotDef>() : scene::spot_defs(s);
  scene::Progress bar("render " + s.name, s.frames, !quiet);
  cv::Mat img;
  char name[64];
  double render_s = 0, render_cpu_s = 0;  // wall and CPU time of rendering alone
  for (int k = 0; k < s.frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    r.render(k, seq[k % seq.size()], img);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    render_cpu_s += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (format == "raw") {
      raw.write(img.data, img.total());
    } else {
      std::snprintf(name, sizeof name, "/frame_%06d.png", k);
      // Fast PNG compression: frames are written at the renderer's rate.
      host::write_image_file(out + name, img, {cv::IMWRITE_PNG_COMPRESSION, 1});
    }
    const scene::Vec3 off = r.offset(k);
    std::ostringstream pose_line, spot_lines;
    pose_line << k << ',' << k / s.fps << ',' << off.x() << ',' << off.y() << ',' << off.z()
              << '\n';
    for (const auto& t : r.spot_truth(k, defs))
      spot_lines << k << ',' << t.spot.xi << ',' << t.spot.eta << ',' << t.lit << ',' << t.visible
                 << ',' << t.image.x() << ',' << t.image.y() << ',' << t.point.x() << ','
                 << t.point.y() << ',' << t.point.z() << '\n';
    poses.write(pose_line.str());
    spots.write(spot_lines.str());
    if (truth) {
      constexpr double kUnitsPerMm = 100.0;  // 0.01 mm per count: 0 .. 655 mm
      cv::Mat h = r.height_map(k), h16;
      cv::patchNaNs(h, -1.0 / kUnitsPerMm);
      h.convertTo(h16, CV_16U, kUnitsPerMm, 1.0);  // +1 count so that 0 means "no surface"
      std::snprintf(name, sizeof name, "/truth/height_%06d.png", k);
      host::write_image_file(out + name, h16);
    }
    bar.update(k + 1);
  }
  // A full disk may show only when the buffered rest is written: each file checked at its close.
  spots.close();
  poses.close();
  if (raw.is_open()) raw.close();
  if (!quiet)
    std::fprintf(stderr,
                 "rendered %d frames of %dx%d at %.1f fps (rendering alone; %.1f fps of CPU "
                 "time); last frame: %d pixels area-sampled, %d ray cast per sub-sample\n",
                 s.frames, img.cols, img.rows, s.frames / render_s, s.frames / render_cpu_s,
                 r.last_interpolated(), r.last_cast());
  return kExitOk;
}
#else
int run_render(const std::vector<std::string>&) {
  std::fprintf(stderr, "blinkspot render: built without the scene simulator (blinkspot_scene)\n");
  return kExitFailure;
}
#endif

}  // namespace
}  // namespace blinkspot::cli

BLINKSPOT_COMMAND(render, "render simulated camera frames of a scene (sim/scene)",
                  blinkspot::cli::run_render);
