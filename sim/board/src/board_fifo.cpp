// board_fifo.cpp: the board FIFO and its AXI4-Stream-to-TLM transactor (board_fifo.hpp).
#include "blinkspot/board/board_fifo.hpp"

#include <algorithm>
#include <cstring>

namespace blinkspot::board {

board_fifo::board_fifo(sc_core::sc_module_name name, int depth_words, int burst_words,
                       bool keep_trace, BoardResult& result)
    : sc_module(name),
      depth_(static_cast<std::uint32_t>(depth_words)),
      burst_words_(static_cast<std::uint32_t>(burst_words)),
      keep_trace_(keep_trace),
      result_(result),
      data_(static_cast<std::size_t>(depth_words)),
      last_(static_cast<std::size_t>(depth_words)) {
  SC_HAS_PROCESS(board_fifo);
  SC_METHOD(on_clock);
  sensitive << clk.pos();
  dma_socket.register_b_transport(this, &board_fifo::b_transport);
}

void board_fifo::on_clock() {
  if (first_) {
    // Initialization: empty, ready.
    first_ = false;
    ready_q_ = true;
    tready.write(true);
    return;
  }
  ++clock_;
  if (tvalid.read() && ready_q_) {
    const std::uint32_t tail = (head_ + count_) % depth_;
    data_[tail] = tdata.read();
    const bool last = tlast.read();
    last_[tail] = last;
    ++count_;
    ends_ += last;
  }
  if (count_ != traced_occupancy_) {
    traced_occupancy_ = count_;
    fnv_mix(result_.fifo_trace_hash, clock_);
    fnv_mix(result_.fifo_trace_hash, count_);
    ++result_.fifo_trace_changes;
    if (keep_trace_) result_.fifo_trace.push_back(clock_ << 32 | count_);
  }
  result_.fifo_high_water = std::max(result_.fifo_high_water, count_);
  const bool ready = count_ < depth_;
  if (ready != ready_q_) {
    ready_q_ = ready;
    tready.write(ready);
  }
  if (!ready) ++result_.tready_low_clocks;
  if (count_ >= burst_words_ || ends_ > 0) request_.notify(sc_core::SC_ZERO_TIME);
}

void board_fifo::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time&) {
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
  if (gp.get_command() != tlm::TLM_READ_COMMAND) {
    gp.set_response_status(tlm::TLM_COMMAND_ERROR_RESPONSE);
    return;
  }
  unsigned char* p = gp.get_data_ptr();
  const unsigned len = gp.get_data_length();
  if (gp.get_address() == kFifoStatusAddr && len == kFifoStatusBytes) {
    const std::uint32_t status[2] = {count_, ends_};
    std::memcpy(p, status, sizeof status);
    return;
  }
  if (gp.get_address() != kFifoDataAddr || len % sizeof(std::uint32_t) != 0 ||
      len / sizeof(std::uint32_t) > count_) {
    gp.set_response_status(tlm::TLM_BURST_ERROR_RESPONSE);
    return;
  }
  const std::uint32_t n = len / sizeof(std::uint32_t);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::memcpy(p + i * sizeof(std::uint32_t), &data_[head_], sizeof(std::uint32_t));
    ends_ -= last_[head_];
    head_ = (head_ + 1) % depth_;
  }
  count_ -= n;
}

}  // namespace blinkspot::board
