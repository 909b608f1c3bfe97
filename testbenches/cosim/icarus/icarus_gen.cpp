// icarus_gen STIM EXPECTED [MAX_WIDTH MAX_HEIGHT]: runs a few frames (records, malformed, raw
// image, with bubbles and backpressure) through the C++ model of blinkspot_top and writes every
// clock's input pins (STIM) and the model's output pins after that clock (EXPECTED), for
// tb_blinkspot.v under Icarus Verilog. With MAX_WIDTH / MAX_HEIGHT, a build of that size (frames
// of the full size and of the smallest width) instead of the default build (32 x 16 frames).
#include <cstdio>
#include <cstdlib>
#include <random>

#include "../cosim_helpers.hpp"
#include "blinkspot/model/top_driver.hpp"

using namespace blinkspot;
using namespace blinkspot::cosim::test;

namespace {

// Records the pins of every clock of the wrapped target.
class Recorder : public model::PinTarget {
 public:
  Recorder(model::PinTarget& t, std::FILE* stim, std::FILE* exp) : t_(t), stim_(stim), exp_(exp) {}
  model::TopOutputs outputs() override { return t_.outputs(); }
  void step(const model::TopInputs& in) override {
    std::fprintf(stim_, "%x %x %x %x %08x %x %02x %x %08x %x %x %x %02x %x %x\n", in.rst_n,
                 in.s_axis_tvalid, in.s_axis_tuser, in.s_axis_tlast, in.s_axis_tdata,
                 in.m_axis_tready, in.s_axil_awaddr & 0xFFu, in.s_axil_awvalid, in.s_axil_wdata,
                 in.s_axil_wstrb & 0xFu, in.s_axil_wvalid, in.s_axil_bready,
                 in.s_axil_araddr & 0xFFu, in.s_axil_arvalid, in.s_axil_rready);
    t_.step(in);
    const model::TopOutputs o = t_.outputs();
    std::fprintf(exp_, "%x %08x %x %x %x %x %x %x %x %x %08x %x\n", o.m_axis_tvalid,
                 o.m_axis_tvalid ? o.m_axis_tdata : 0u, o.m_axis_tvalid && o.m_axis_tlast,
                 o.m_axis_tvalid && o.m_axis_tuser, o.s_axil_awready, o.s_axil_wready,
                 o.s_axil_bvalid, o.s_axil_bresp, o.s_axil_arready, o.s_axil_rvalid,
                 o.s_axil_rvalid ? o.s_axil_rdata : 0u, o.s_axil_rresp);
  }

 private:
  model::PinTarget& t_;
  std::FILE* stim_;
  std::FILE* exp_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 5) {
    std::fprintf(stderr, "usage: icarus_gen STIM EXPECTED [MAX_WIDTH MAX_HEIGHT]\n");
    return 2;
  }
  model::TopParams p;
  Config c;
  c.width = 32;
  c.height = 16;
  if (argc == 5) {
    p.max_width = std::atoi(argv[3]);
    p.max_height = std::atoi(argv[4]);
    c.width = p.max_width;
    c.height = p.max_height;
  }
  std::FILE* stim = std::fopen(argv[1], "w");
  std::FILE* exp = std::fopen(argv[2], "w");
  if (!stim || !exp) return 1;
  model::ModelPinTarget m{p};
  Recorder rec(m, stim, exp);
  model::TopDriver d(rec, 5);
  d.reset();
  program(d, c);
  std::mt19937_64 rng(21);
  d.timing.in_valid_prob = 0.7;
  d.timing.out_ready_prob = 0.6;
  for (int i = 0; i < 3; ++i) {
    const Frame f = random_spots(rng, c.width, c.height, 6);
    d.queue_beats(model::frame_beats(f.px.data(), c.width, c.height));
  }
  if (argc == 5 && c.width > kMinWidth) {
    // the smallest width in the same build, then back to the full size
    Config narrow = c;
    narrow.width = kMinWidth;
    drain(d, 500);
    program(d, narrow);
    const Frame f = random_spots(rng, narrow.width, narrow.height, 3);
    d.queue_beats(model::frame_beats(f.px.data(), narrow.width, narrow.height));
    drain(d, 500);
    program(d, c);
  }
  auto bad = model::frame_beats(cell_checkerboard(c.width, c.height).px.data(), c.width, c.height);
  bad[20].last = true;  // a short line
  d.queue_beats(bad);
  drain(d, 500);
  c.mode = kModeBinary;
  program(d, c);
  const Frame img = random_noise(rng, c.width, c.height, 0.4);
  d.queue_beats(model::frame_beats(img.px.data(), c.width, c.height));
  drain(d, 200);
  (void)cosim::read_all_registers(d);
  std::fclose(stim);
  std::fclose(exp);
  std::printf("icarus_gen: %llu clocks, %zu output words\n",
              static_cast<unsigned long long>(d.cycle()), d.received.size());
  return 0;
}
