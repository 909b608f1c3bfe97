// dma_engine.cpp: the DMA engine's one thread (dma_engine.hpp). It acts on falling clock edges
// only: the board FIFO takes words on rising edges, so a read never races with a write.
#include "blinkspot/board/dma_engine.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "blinkspot/board/board_fifo.hpp"
#include "blinkspot/board/tlm_access.hpp"

namespace blinkspot::board {
namespace {

constexpr double kBytesPerMB = 1e6;
constexpr double kPsPerSecond = 1e12;
constexpr double kPsPerUs = 1e6;

}  // namespace

dma_engine::dma_engine(sc_core::sc_module_name name, const sc_core::sc_event& request,
                       int burst_words, double mbps, double latency_us, std::uint32_t ring_bytes,
                       const StallModel& stalls, std::int64_t t0_ps, double clock_period_ps,
                       BoardResult& result)
    : sc_module(name),
      request_(request),
      burst_words_(static_cast<std::uint32_t>(burst_words)),
      bytes_per_ps_(mbps * kBytesPerMB / kPsPerSecond),
      latency_(std::llround(latency_us * kPsPerUs), sc_core::SC_PS),
      ring_bytes_(ring_bytes),
      stalls_(stalls),
      t0_ps_(t0_ps),
      clock_(std::llround(clock_period_ps), sc_core::SC_PS),
      result_(result),
      buf_(static_cast<std::size_t>(burst_words) * sizeof(std::uint32_t)) {
  SC_HAS_PROCESS(dma_engine);
  SC_THREAD(run);
}

std::int64_t dma_engine::now_ps() const {
  return static_cast<std::int64_t>(sc_core::sc_time_stamp().value());
}

void dma_engine::fifo_status(std::uint32_t& count, std::uint32_t& ends) {
  std::uint32_t status[2] = {0, 0};
  sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
  if (!blocking_access(fifo_socket, tlm::TLM_READ_COMMAND, kFifoStatusAddr,
                       reinterpret_cast<unsigned char*>(status), kFifoStatusBytes, delay))
    throw std::runtime_error("dma: board FIFO status read failed");
  count = status[0];
  ends = status[1];
}

void dma_engine::run() {
  wait(clk.negedge_event());
  while (true) {
    std::uint32_t count = 0, ends = 0;
    fifo_status(count, ends);
    if (count < burst_words_ && ends == 0) {
      wait(request_);
      wait(clk.negedge_event());
      continue;
    }
    // The host must have set up the descriptors: no burst starts during a stall.
    const std::int64_t now = now_ps();
    const std::int64_t run_at = stalls_.run_time(now - t0_ps_) + t0_ps_;
    if (run_at > now) {
      wait(sc_core::sc_time(static_cast<double>(run_at - now), sc_core::SC_PS));
      wait(clk.negedge_event());
      continue;
    }
    const std::uint32_t n = std::min(count, burst_words_);
    const unsigned bytes = n * static_cast<unsigned>(sizeof(std::uint32_t));
    const double clocks = std::ceil(bytes / bytes_per_ps_ / clock_.to_seconds() / kPsPerSecond);
    wait(clock_ * std::max(1.0, clocks));

    sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
    if (!blocking_access(fifo_socket, tlm::TLM_READ_COMMAND, kFifoDataAddr, buf_.data(), bytes,
                         delay))
      throw std::runtime_error("dma: board FIFO data read failed");
    delay = latency_;
    if (!blocking_access(mem_socket, tlm::TLM_WRITE_COMMAND, write_addr_, buf_.data(), bytes,
                         delay))
      throw std::runtime_error("dma: host memory write failed");
    write_addr_ = (write_addr_ + bytes) % ring_bytes_;
    ++result_.dma_bursts;
    result_.dma_bytes += bytes;
  }
}

}  // namespace blinkspot::board
