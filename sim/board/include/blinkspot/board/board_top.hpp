// board_top.hpp: the virtual board, wired (docs/board.md has the block diagram):
//
//   camera_head --s_axis pins--> DUT (rtl_dut | model_dut) --m_axis pins--> board_fifo
//   board_fifo <--TLM-- dma_engine --TLM--> host_memory --> host_consumer (host library)
//   host_driver --TLM--> axil_transactor --s_axil pins--> DUT
//
// One pixel clock (sc_clock) drives every pin-level module; the reset generator holds rst_n low
// for the first few rising edges. The clock's first rising edge is one period after time 0, so
// that every module's initial evaluation comes before it.
#pragma once

#include <memory>
#include <systemc>
#include <vector>

#include "blinkspot/board/axil_transactor.hpp"
#include "blinkspot/board/board.hpp"
#include "blinkspot/board/board_fifo.hpp"
#include "blinkspot/board/camera_head.hpp"
#include "blinkspot/board/dma_engine.hpp"
#include "blinkspot/board/dut_pins.hpp"
#include "blinkspot/board/frame_timing.hpp"
#include "blinkspot/board/host_consumer.hpp"
#include "blinkspot/board/host_driver.hpp"
#include "blinkspot/board/host_memory.hpp"
#include "blinkspot/board/probe.hpp"
#include "blinkspot/board/stall_model.hpp"

namespace blinkspot::board {

class board_top : public sc_core::sc_module {
 public:
  board_top(sc_core::sc_module_name name, const BoardConfig& cfg, const FrameTiming& timing,
            const std::vector<host::Frame>& frames, int frame_count,
            const std::vector<Record>& expected, const HostSetup& host, Probe& probe);

  std::int64_t t0_ps() const { return t0_ps_; }

 private:
  void on_clock();

  const std::uint64_t reset_clocks_;
  std::uint64_t clock_ = 0;
  const std::int64_t t0_ps_;
  StallModel stalls_;
  sc_core::sc_event never_;

 public:
  sc_core::sc_clock clk;
  DutPins pins;
  camera_head camera;
  std::unique_ptr<sc_core::sc_module> dut;
  board_fifo fifo;
  dma_engine dma;
  host_memory memory;
  host_consumer consumer;
  axil_transactor axil;
  host_driver driver;
};

}  // namespace blinkspot::board
