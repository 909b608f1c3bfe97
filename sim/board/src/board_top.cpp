// board_top.cpp: elaboration of the virtual board (board_top.hpp).
#include "blinkspot/board/board_top.hpp"

#include <algorithm>
#include <cmath>

#include "blinkspot/board/model_dut.hpp"
#include "blinkspot/board/rtl_dut.hpp"

namespace blinkspot::board {
namespace {

constexpr double kPsPerUs = 1e6;
constexpr int kBytesPerWord = 4;

std::int64_t period_ps(const FrameTiming& t) { return std::llround(t.clock_period_ps); }

}  // namespace

board_top::board_top(sc_core::sc_module_name name, const BoardConfig& cfg,
                     const FrameTiming& timing, const std::vector<host::Frame>& frames,
                     int frame_count, const std::vector<Record>& expected, const HostSetup& host,
                     Probe& probe)
    : sc_module(name),
      reset_clocks_(defaults::kResetClocks),
      // Rising edge n is at n clock periods; the camera's first beat is on edge start_clock.
      t0_ps_(period_ps(timing) * (defaults::kResetClocks + defaults::kCameraStartClocks)),
      stalls_(cfg.stall, period_ps(timing) * static_cast<std::int64_t>(timing.clocks_per_frame)),
      clk("clk", sc_core::sc_time(static_cast<double>(period_ps(timing)), sc_core::SC_PS), 0.5,
          sc_core::sc_time(static_cast<double>(period_ps(timing)), sc_core::SC_PS), true),
      camera("camera", frames, frame_count, timing,
             defaults::kResetClocks + defaults::kCameraStartClocks,
             std::llround(cfg.readout_delay_us * kPsPerUs), probe),
      // A FIFO shallower than a burst asks for the DMA when it is full.
      fifo("fifo", cfg.fifo_depth, std::min(cfg.fifo_depth, cfg.dma_burst_bytes / kBytesPerWord),
           cfg.keep_fifo_trace, *probe.result),
      dma("dma", fifo.request_event(),
          std::min(cfg.fifo_depth, cfg.dma_burst_bytes / kBytesPerWord), cfg.dma_mbps,
          cfg.dma_latency_us, defaults::kHostRingBytes, stalls_, t0_ps_,
          static_cast<double>(period_ps(timing)), *probe.result),
      memory("memory", defaults::kHostRingBytes, *probe.result),
      consumer("consumer", memory, stalls_, t0_ps_, cfg.host_ns_per_frame, cfg.host_ns_per_region,
               expected, host, cfg.keep_words, probe),
      axil("axil"),
      driver(
          "driver",
          DriverSetup{frames.front().width, frames.front().height, cfg.theta_b, cfg.theta_l,
                      defaults::kResetClocks, t0_ps_, defaults::kDrainPollUs, cfg.drain_timeout_ms},
          camera, consumer, probe) {
  if (cfg.dut == DutKind::kRtl) {
    dut = make_rtl_dut("dut", clk, pins);
  } else {
    auto m = std::make_unique<model_dut>("dut");
    bind_dut(*m, clk, pins);
    dut = std::move(m);
  }
  camera.clk(clk);
  camera.tdata(pins.s_axis_tdata);
  camera.tvalid(pins.s_axis_tvalid);
  camera.tuser(pins.s_axis_tuser);
  camera.tlast(pins.s_axis_tlast);

  fifo.clk(clk);
  fifo.tdata(pins.m_axis_tdata);
  fifo.tvalid(pins.m_axis_tvalid);
  fifo.tlast(pins.m_axis_tlast);
  fifo.tready(pins.m_axis_tready);

  dma.clk(clk);
  dma.fifo_socket.bind(fifo.dma_socket);
  dma.mem_socket.bind(memory.socket);

  axil.clk(clk);
  axil.awaddr(pins.s_axil_awaddr);
  axil.awvalid(pins.s_axil_awvalid);
  axil.awready(pins.s_axil_awready);
  axil.wdata(pins.s_axil_wdata);
  axil.wstrb(pins.s_axil_wstrb);
  axil.wvalid(pins.s_axil_wvalid);
  axil.wready(pins.s_axil_wready);
  axil.bresp(pins.s_axil_bresp);
  axil.bvalid(pins.s_axil_bvalid);
  axil.bready(pins.s_axil_bready);
  axil.araddr(pins.s_axil_araddr);
  axil.arvalid(pins.s_axil_arvalid);
  axil.arready(pins.s_axil_arready);
  axil.rdata(pins.s_axil_rdata);
  axil.rresp(pins.s_axil_rresp);
  axil.rvalid(pins.s_axil_rvalid);
  axil.rready(pins.s_axil_rready);

  driver.clk(clk);
  driver.socket.bind(axil.socket);

  SC_HAS_PROCESS(board_top);
  SC_METHOD(on_clock);
  sensitive << clk.posedge_event();
  dont_initialize();
}

void board_top::on_clock() {
  // Reset generator: rst_n low on the first reset_clocks rising edges.
  ++clock_;
  pins.rst_n.write(clock_ >= reset_clocks_);
  // Released: this process has nothing more to do.
  if (clock_ >= reset_clocks_) next_trigger(never_);
}

}  // namespace blinkspot::board
