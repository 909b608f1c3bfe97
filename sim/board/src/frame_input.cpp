// frame_input.cpp: the camera head's frames from files, scenes or a synthetic grid
// (frame_input.hpp).
#include "blinkspot/board/frame_input.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "blinkspot/host/calibration.hpp"
#include "blinkspot/params.hpp"
#include "blinkspot/scene/geometry.hpp"
#include "blinkspot/scene/patterns.hpp"
#include "blinkspot/scene/renderer.hpp"
#include "blinkspot/scene/scene.hpp"

namespace blinkspot::board {
namespace {

constexpr const char* kGridPrefix = "grid:";
// A spot and its dark gap: two cells of pitch keep every spot its own 4-connected region.
constexpr int kMinPitchCells = 2;

bool is_dir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool has_image_extension(const std::string& p) {
  const std::size_t dot = p.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = p.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  const auto& exts = host::image_extensions();
  return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

FrameSet render_scene(const InputSpec& spec, HostSetup& host) {
  scene::Scene s = scene::resolve_scene(spec.input);
  if (spec.frames > 0) s.frames = spec.frames;
  const std::vector<cv::Mat> seq = scene::pattern_sequence(s, s.pattern.type);
  scene::Renderer r(s);
  FrameSet set;
  set.description = "scene " + s.name + " (" + std::to_string(s.frames) + " frames rendered)";
  cv::Mat img;
  for (int k = 0; k < s.frames; ++k) {
    r.render(k, seq[static_cast<std::size_t>(k) % seq.size()], img);
    host::Frame f;
    f.width = img.cols;
    f.height = img.rows;
    f.pixels.assign(img.data, img.data + img.total());
    f.origin = s.name + " frame " + std::to_string(k);
    set.frames.push_back(std::move(f));
  }
  if (s.pattern.type == "bsp") {
    host.reconstruct = true;
    // The pattern is the scene's. K_f = 0 unless a configuration file says otherwise: the board
    // measures the latency to 3D points, and a real-time host filters causally (K_f future
    // frames would add K_f frame periods to it; docs/board.md "Host").
    host.config.pattern = scene::host_pattern_params(s);
    if (!host.config_from_file) host.config.tracking.k_f = 0;
    host.calibration_path =
        spec.work_dir + "/blinkspot_board_calibration_" + std::to_string(::getpid()) + ".yaml";
    scene::write_calibration(r.module(), host.calibration_path);
    host.have_calibration = true;
  }
  return set;
}

}  // namespace

bool is_grid_input(const std::string& input) { return input.rfind(kGridPrefix, 0) == 0; }

host::Frame grid_frame(int spots_x, int spots_y, int width, int height) {
  const std::string size_problem = frame_size_problem(width, height);
  if (!size_problem.empty()) throw std::invalid_argument("grid:... input: " + size_problem);
  const int cells_x = width / kCellSize, cells_y = height / kCellSize;
  if (cells_x < kMinPitchCells || cells_y < kMinPitchCells)
    throw std::invalid_argument("a " + std::to_string(width) + "x" + std::to_string(height) +
                                " frame is too small for a grid:... input: each spot needs " +
                                std::to_string(kMinPitchCells) + "x" +
                                std::to_string(kMinPitchCells) + " cells (" +
                                std::to_string(kMinPitchCells * kCellSize) + "x" +
                                std::to_string(kMinPitchCells * kCellSize) +
                                " pixels), so the frame must be at least that large");
  if (spots_x < 1 || spots_y < 1 || cells_x / spots_x < kMinPitchCells ||
      cells_y / spots_y < kMinPitchCells)
    throw std::invalid_argument(
        "grid:" + std::to_string(spots_x) + "x" + std::to_string(spots_y) + " does not fit a " +
        std::to_string(width) + "x" + std::to_string(height) +
        " frame with one region per spot (at most " + std::to_string(cells_x / kMinPitchCells) +
        "x" + std::to_string(cells_y / kMinPitchCells) + " spots)");
  host::Frame f;
  f.width = width;
  f.height = height;
  f.pixels.assign(static_cast<std::size_t>(width) * height, defaults::kGridBackground);
  const int pitch_x = cells_x / spots_x, pitch_y = cells_y / spots_y;
  for (int j = 0; j < spots_y; ++j)
    for (int i = 0; i < spots_x; ++i) {
      // The spot sits inside the middle cell of its pitch.
      const int x0 = (i * pitch_x + pitch_x / 2) * kCellSize + 1;
      const int y0 = (j * pitch_y + pitch_y / 2) * kCellSize + 1;
      for (int y = y0; y < y0 + defaults::kGridSpotPixels; ++y)
        for (int x = x0; x < x0 + defaults::kGridSpotPixels; ++x)
          f.pixels[static_cast<std::size_t>(y) * width + x] = defaults::kGridSpotLevel;
    }
  f.origin = "grid:" + std::to_string(spots_x) + "x" + std::to_string(spots_y);
  return f;
}

FrameSet load_frames(const InputSpec& spec, HostSetup& host) {
  FrameSet set;
  if (is_grid_input(spec.input)) {
    int lx = 0, ly = 0;
    try {
      host::parse_size(spec.input.substr(std::string(kGridPrefix).size()), lx, ly);
    } catch (const host::FrameSourceError&) {
      throw std::runtime_error("'" + spec.input + "': expected grid:LXxLY, e.g. grid:64x64");
    }
    set.frames.push_back(grid_frame(lx, ly, spec.grid_width, spec.grid_height));
    set.description = spec.input + " (" + std::to_string(lx * ly) + " spots, " +
                      std::to_string(spec.grid_width) + "x" + std::to_string(spec.grid_height) +
                      ")";
    return set;
  }
  std::unique_ptr<host::FrameSource> src;
  if (spec.raw) {
    src = host::open_raw({spec.input}, spec.raw_width, spec.raw_height);
    set.description = "raw recording " + spec.input;
  } else if (is_dir(spec.input) || has_image_extension(spec.input)) {
    src = host::open_images({spec.input});
    set.description = "images " + spec.input;
  } else {
    if (::access(spec.input.c_str(), F_OK) != 0) {
      bool builtin = false;
      for (const auto& [name, desc] : scene::builtin_scenes()) builtin |= name == spec.input;
      if (!builtin)
        throw std::runtime_error("'" + spec.input +
                                 "' is neither a file, a folder, a built-in scene (blinkspot "
                                 "scenes) nor grid:LXxLY");
    }
    return render_scene(spec, host);
  }
  host::Frame f;
  while (src->next(f)) set.frames.push_back(f);
  if (set.frames.empty()) throw std::runtime_error(spec.input + ": no frames");
  set.description += " (" + std::to_string(set.frames.size()) + " frames)";
  return set;
}

}  // namespace blinkspot::board
