// frame_input.hpp: what the camera head streams. INPUT is a folder of PGM/PNG images (or one
// image), a raw recording (with --raw WxH), a scene (a built-in name or a JSON/YAML scene
// file, rendered in process by the scene simulator, which also gives the exact calibration so
// that the host computes 3D points), or a synthetic spot grid "grid:LXxLY" (LX x LY square spots
// on a dark background, one region each: the sizing study's 256 / 1024 / 4096 spots).
#pragma once

#include <string>

#include "blinkspot/board/board.hpp"

namespace blinkspot::board {

struct InputSpec {
  std::string input;
  bool raw = false;
  int raw_width = 0;
  int raw_height = 0;
  int grid_width = defaults::kGridWidth;  // grid:... frame size
  int grid_height = defaults::kGridHeight;
  int frames = 0;  // scenes: frames to render (0: the scene's own count)
  // Work directory for the scene's calibration file; must exist.
  std::string work_dir = "/tmp";
};

// True when `input` names a synthetic grid.
bool is_grid_input(const std::string& input);
// The grid's frame. Throws std::invalid_argument if the spots do not fit one region each
// (at least two cells of pitch per spot).
host::Frame grid_frame(int spots_x, int spots_y, int width, int height);

// Loads or renders the frames; for a scene also sets up `host` for reconstruction with the
// scene's pattern and calibration (K_f = 0: results as soon as a frame is in, unless
// host.config_from_file: then host.config's tracking.k_f). Throws
// std::runtime_error / host::FrameSourceError with a message naming the input.
FrameSet load_frames(const InputSpec& spec, HostSetup& host);

}  // namespace blinkspot::board
