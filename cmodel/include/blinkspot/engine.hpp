// engine.hpp: one way to run the pipeline on whole frames, whatever computes it: the fast path,
// the C++ cycle model, or the Verilated RTL. `blinkspot extract --engine` and the end-to-end
// evaluation use this interface; all three engines give byte-identical output for the same
// frames and configuration.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace blinkspot {

struct EngineConfig {
  int width = 512;   // pixels, a multiple of 4 in kMinWidth .. the engine's maximum
  int height = 512;  // pixels, a multiple of 4 in kMinHeight .. the engine's maximum
  int theta_b = 50;  // binarization threshold, 0..255
  int theta_l = 1;   // cell activity threshold, 1..16
};

class Engine {
 public:
  virtual ~Engine() = default;
  // Applies to the frames that follow. Throws std::invalid_argument naming the bad value.
  virtual void configure(const EngineConfig& cfg) = 0;
  // Runs one frame (row-major 8-bit pixels, width*height bytes, no padding) and appends the
  // output words it produced (its frame record, in records mode) to `out`.
  virtual void process_frame(const std::uint8_t* pixels, std::vector<std::uint32_t>& out) = 0;
  // "fast", "model" or "rtl".
  virtual std::string name() const = 0;
  // Largest frame this engine takes.
  virtual int max_width() const = 0;
  virtual int max_height() const = 0;
};

// Throws std::invalid_argument naming the first value of `c` that an engine whose largest frame
// is max_width x max_height does not take (the checks every engine's configure() makes).
void check_engine_config(const EngineConfig& c, int max_width, int max_height);

// The frame-level fast path (cmodel/src/fast_path.cpp).
std::unique_ptr<Engine> make_fast_engine();
// The cycle-accurate C++ model of blinkspot_top, driven through its AXI ports
// (cmodel/src/model_engine.cpp), built with the given parameters.
std::unique_ptr<Engine> make_model_engine(int max_width, int max_height, int max_labels);

}  // namespace blinkspot
