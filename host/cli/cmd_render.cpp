// blinkspot render: renders what the HFR camera captures of a scene (docs/scene.md), with the
// ground truth and the module's exact calibration.
#include <cstdio>
#include <string>
#include <vector>

#include "command.hpp"

#ifdef HAVE_BLINKSPOT_SCENE
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <ctime>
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

// Argument limits: far beyond any real use, they keep a typo from meaning hours of rendering.
constexpr int kMaxFrames = 1000000;
constexpr double kMaxSpeedMps = 100.0;  // module speed along X_c
constexpr int kMaxThreads = 256;

const char* kUsage =
    "usage: blinkspot render --scene FILE|NAME --out DIR [options]\n\n"
    "Renders the camera frames of a scene lit by its projector pattern sequence.\n\n"
    "  --scene FILE|NAME  scene file (JSON/YAML, docs/scene.md) or built-in (blinkspot scenes)\n"
    "  --out DIR          output directory (created)\n"
    "  --pattern TYPE     bsp, msp or gs (default: the scene's)\n"
    "  --frames N         override the scene's frame count\n"
    "  --speed MPS        module speed along X_c in m/s (linear motion, centred pass)\n"
    "  --format png|raw   frames as frame_NNNNNN.png (default) or one frames.raw (8-bit,\n"
    "                     row-major, frame after frame)\n"
    "  --truth            also write truth/height_NNNNNN.png (16-bit, 0.01 mm units, 0 = none)\n"
    "  --seed N           noise seed\n"
    "  --threads N        render threads (default 1)\n"
    "  --quiet            no progress bar\n"
    "  --config FILE      host configuration (docs/interfaces.md 4.5) the records will be\n"
    "                     reconstructed with: an error unless its pattern section describes\n"
    "                     the scene's spots and projector (the scene file defines them)\n\n"
    "Always written: calibration.yaml (docs/interfaces.md 4.4), spots.csv (per frame and spot:\n"
    "true image position, visibility and 3D point), poses.csv (module offset per frame).\n";

#ifdef HAVE_BLINKSPOT_SCENE
void make_dir(const std::string& d) {
  if (::mkdir(d.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create directory " + d);
}

int run_render(const std::vector<std::string>& args) {
  std::string scene_arg, out, pattern, format = "png", config_path;
  int frames = -1, threads = 1;
  long seed = -1;
  double speed = NAN;
  bool truth = false, quiet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(a + " needs a value");
      return args[++i];
    };
    try {
      if (a == "--help" || a == "-h") {
        std::printf("%s", kUsage);
        return kExitOk;
      } else if (a == "--scene") {
        scene_arg = value();
      } else if (a == "--out") {
        out = value();
      } else if (a == "--pattern") {
        pattern = value();
      } else if (a == "--frames") {
        frames = host::parse_int(a, value(), 1, kMaxFrames);
      } else if (a == "--speed") {
        speed = host::parse_number(a, value(), -kMaxSpeedMps, kMaxSpeedMps);
      } else if (a == "--format") {
        format = value();
        if (format != "png" && format != "raw")
          throw std::invalid_argument("--format '" + format + "' is not png or raw");
      } else if (a == "--seed") {
        seed = host::parse_int(a, value(), 0, std::numeric_limits<int>::max());
      } else if (a == "--threads") {
        threads = host::parse_int(a, value(), 1, kMaxThreads);
      } else if (a == "--truth") {
        truth = true;
      } else if (a == "--quiet") {
        quiet = true;
      } else if (a == "--config") {
        config_path = value();
      } else {
        throw std::invalid_argument("unknown option " + a);
      }
    } catch (const std::exception& e) {  // std::invalid_argument, host::UsageError
      std::fprintf(stderr, "blinkspot render: %s\n\n%s", e.what(), kUsage);
      return kExitUsage;
    }
  }
  if (scene_arg.empty() || out.empty()) {
    std::fprintf(stderr, "blinkspot render: need %s\n\n%s", scene_arg.empty() ? "--scene" : "--out",
                 kUsage);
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
