// dma_engine.hpp: the board's DMA engine. A TLM-2.0 initiator on two sockets: it reads record
// words from the board FIFO (board_fifo.hpp) and writes them in bursts into the host's memory
// ring (host_memory.hpp) with posted writes. A burst starts when the FIFO holds a burst's
// worth or the end of a record (so that a short record is not held back waiting for a full
// burst) and the host is servicing the DMA (stall_model.hpp). A burst of n words occupies the
// engine for n*4 bytes at the configured bandwidth, rounded up to whole clocks; its words leave
// the FIFO at the end of that time and are visible in host memory `latency` later.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>
#include <vector>

#include "blinkspot/board/probe.hpp"
#include "blinkspot/board/stall_model.hpp"

namespace blinkspot::board {

class dma_engine : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  tlm_utils::simple_initiator_socket<dma_engine> fifo_socket{"fifo_socket"};
  tlm_utils::simple_initiator_socket<dma_engine> mem_socket{"mem_socket"};

  // t0_ps: the time origin of the stall model (the camera's first beat); request: the board
  // FIFO's DMA request event.
  dma_engine(sc_core::sc_module_name name, const sc_core::sc_event& request, int burst_words,
             double mbps, double latency_us, std::uint32_t ring_bytes, const StallModel& stalls,
             std::int64_t t0_ps, double clock_period_ps, BoardResult& result);

 private:
  void run();
  // Reads the FIFO's fill level and record-end count.
  void fifo_status(std::uint32_t& count, std::uint32_t& ends);
  std::int64_t now_ps() const;

  const sc_core::sc_event& request_;
  const std::uint32_t burst_words_;
  const double bytes_per_ps_;
  const sc_core::sc_time latency_;
  const std::uint32_t ring_bytes_;
  const StallModel& stalls_;
  const std::int64_t t0_ps_;
  const sc_core::sc_time clock_;
  BoardResult& result_;
  std::uint64_t write_addr_ = 0;
  std::vector<std::uint8_t> buf_;
};

}  // namespace blinkspot::board
