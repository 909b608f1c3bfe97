// board_fifo.hpp: the board's FIFO between the pipeline's m_axis and the DMA engine, and the
// transactor between the two: an AXI4-Stream sink at pin level on one side (m_axis_tready is
// low while the FIFO is full, registered: the pipeline then backs up into its own output FIFO
// and drops by its documented policy), a TLM-2.0 target on the other, which the DMA engine reads
// words and the fill level from. A DMA request event (notified on every rising edge on which a
// burst's worth, or a record's end, is waiting) lets the DMA engine sleep instead of polling.
//
// Timing: words enter on rising edges; the DMA engine acts between edges (at falling edges), so
// no rising-edge process ever races with it and the occupancy trace is the same whatever order
// the simulator runs processes in. The occupancy is sampled after each rising edge.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <systemc>
#include <tlm>
#include <vector>

#include "blinkspot/board/probe.hpp"

namespace blinkspot::board {

// The FIFO's TLM address map (byte addresses).
inline constexpr std::uint64_t kFifoStatusAddr = 0x0;  // read 8 bytes: fill level, record ends
inline constexpr std::uint64_t kFifoDataAddr = 0x100;  // read N bytes: pops N/4 words
inline constexpr unsigned kFifoStatusBytes = 8;

class board_fifo : public sc_core::sc_module {
 public:
  sc_core::sc_in<bool> clk{"clk"};
  sc_core::sc_in<std::uint32_t> tdata{"tdata"};
  sc_core::sc_in<bool> tvalid{"tvalid"};
  sc_core::sc_in<bool> tlast{"tlast"};
  sc_core::sc_out<bool> tready{"tready"};
  tlm_utils::simple_target_socket<board_fifo> dma_socket{"dma_socket"};

  board_fifo(sc_core::sc_module_name name, int depth_words, int burst_words, bool keep_trace,
             BoardResult& result);

  const sc_core::sc_event& request_event() const { return request_; }

 private:
  void on_clock();
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);

  const std::uint32_t depth_;
  const std::uint32_t burst_words_;
  const bool keep_trace_;
  BoardResult& result_;
  std::vector<std::uint32_t> data_;
  std::vector<std::uint8_t> last_;
  std::uint32_t head_ = 0;   // next word to pop
  std::uint32_t count_ = 0;  // words held
  std::uint32_t ends_ = 0;   // words with tlast held
  bool ready_q_ = false;     // m_axis_tready as the pipeline sees it this clock
  sc_core::sc_event request_;
  bool first_ = true;
  std::uint64_t clock_ = 0;
  std::uint32_t traced_occupancy_ = 0;
};

}  // namespace blinkspot::board
