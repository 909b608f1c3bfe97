// top_driver: pin-level stimulus for blinkspot_top, shared by the C++ model and the Verilated
// RTL (sim/cosim) so that both see identical pins clock by clock. An AXI4-Lite master (one
// transaction per channel at a time, posted or blocking), an AXI4-Stream video source (with
// optional random tvalid bubbles) and an AXI4-Stream sink (with optional random tready and
// long stalls), all stepped together by tick().
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <random>
#include <vector>

#include "blinkspot/model/blinkspot_top.hpp"

namespace blinkspot::model {

// Something with blinkspot_top's pins: the C++ model, the Verilated RTL, or both in lockstep.
class PinTarget {
 public:
  virtual ~PinTarget() = default;
  // The output pins now (registers: they do not depend on the inputs of this clock).
  virtual TopOutputs outputs() = 0;
  // Applies the input pins and advances one rising clock edge.
  virtual void step(const TopInputs& in) = 0;
};

// The C++ model as a PinTarget.
class ModelPinTarget : public PinTarget {
 public:
  explicit ModelPinTarget(const TopParams& p) : top_(p) {}
  TopOutputs outputs() override { return top_.outputs(); }
  void step(const TopInputs& in) override { top_.step(in); }
  const blinkspot_top& top() const { return top_; }

 private:
  blinkspot_top top_;
};

struct StreamBeat {
  std::uint32_t data = 0;
  bool user = false;  // start of frame
  bool last = false;  // end of line
};

struct OutWord {
  std::uint32_t data = 0;
  bool last = false;
  bool user = false;
  std::uint64_t cycle = 0;  // clock of the handshake
};

struct AxilResult {
  bool is_read = false;
  std::uint32_t addr = 0;
  std::uint32_t data = 0;  // read data
  std::uint32_t resp = 0;
  std::uint64_t cycle = 0;
};

// Random timing of the driver's pins. Defaults: no bubbles, sink always ready.
struct DriverTiming {
  double in_valid_prob = 1.0;     // s_axis_tvalid high when a beat is pending
  double out_ready_prob = 1.0;    // m_axis_tready high (outside stalls)
  double stall_start_prob = 0.0;  // per clock: start a long m_axis_tready-low stall
  std::uint32_t stall_min = 0;    // stall length range in clocks
  std::uint32_t stall_max = 0;
  double axil_ready_prob = 1.0;  // bready / rready high
};

// The beats of one well-formed frame (row-major 8-bit pixels, width a multiple of 4).
std::vector<StreamBeat> frame_beats(const std::uint8_t* pixels, int width, int height);

class TopDriver {
 public:
  explicit TopDriver(PinTarget& target, std::uint64_t seed = 1);

  DriverTiming timing;

  // rst_n low for `cycles` clocks, then high; clears the driver's queues.
  void reset(int cycles = 4);
  // One clock of every channel.
  void tick();
  void run(std::uint64_t cycles);
  // Runs until pred() is true (checked before each clock); false on timeout.
  bool run_until(const std::function<bool()>& pred, std::uint64_t max_cycles);

  // AXI4-Lite: posted transactions run one after another, concurrently with the streams.
  void post_write(std::uint32_t addr, std::uint32_t data, std::uint32_t strb = 0xFu);
  void post_read(std::uint32_t addr);
  // Blocking: run until this transaction's response (streams keep going). Returns the response.
  std::uint32_t write(std::uint32_t addr, std::uint32_t data, std::uint32_t strb = 0xFu);
  std::uint32_t read(std::uint32_t addr, std::uint32_t* resp = nullptr);
  bool axil_idle() const { return axil_queue_.empty() && !cur_active_; }
  std::deque<AxilResult> axil_results;

  // Video source.
  void queue_beats(const std::vector<StreamBeat>& beats);
  std::size_t beats_pending() const { return beats_.size(); }
  // Sink: every word taken from m_axis, in order.
  std::vector<OutWord> received;

  // Ends a long m_axis_tready stall now (timing changes apply only to stalls started later).
  void end_stall() { stall_left_ = 0; }
  std::uint64_t cycle() const { return cycle_; }
  PinTarget& target() { return target_; }

 private:
  struct AxilOp {
    bool is_read = false;
    std::uint32_t addr = 0;
    std::uint32_t data = 0;
    std::uint32_t strb = 0;
  };
  bool chance(double p);

  PinTarget& target_;
  std::mt19937_64 rng_;
  std::uint64_t cycle_ = 0;
  std::deque<StreamBeat> beats_;
  std::deque<AxilOp> axil_queue_;
  bool cur_active_ = false;
  AxilOp cur_;
  bool aw_done_ = false;
  bool w_done_ = false;
  bool ar_done_ = false;
  std::uint64_t stall_left_ = 0;
};

// Runs one frame through a driver in records mode and returns the words received up to and
// including the next word with tlast (the frame's record). Throws std::runtime_error when no
// record arrives within a generous number of clocks.
std::vector<std::uint32_t> run_record_frame(TopDriver& d, const std::uint8_t* pixels, int width,
                                            int height);

}  // namespace blinkspot::model
