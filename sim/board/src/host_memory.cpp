// host_memory.cpp: the host's DMA ring (host_memory.hpp). Every write has the same latency, so
// writes become visible in the order they were issued; an sc_event_queue keeps one wake-up per
// write in flight.
#include "blinkspot/board/host_memory.hpp"

namespace blinkspot::board {

host_memory::host_memory(sc_core::sc_module_name name, std::uint32_t ring_bytes,
                         BoardResult& result)
    : sc_module(name), ring_bytes_(ring_bytes), result_(result) {
  SC_HAS_PROCESS(host_memory);
  socket.register_b_transport(this, &host_memory::b_transport);
  SC_METHOD(on_arrival);
  sensitive << arrivals_;
  dont_initialize();
}

void host_memory::b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay) {
  const unsigned len = gp.get_data_length();
  // The ring wraps: a write may straddle its end.
  if (gp.get_command() != tlm::TLM_WRITE_COMMAND || gp.get_address() != expect_addr_) {
    gp.set_response_status(tlm::TLM_ADDRESS_ERROR_RESPONSE);
    return;
  }
  if (unread_bytes_ + len > ring_bytes_) {
    if (result_.error.empty())
      result_.error = "host memory ring overrun (the consumer fell behind)";
    gp.set_response_status(tlm::TLM_GENERIC_ERROR_RESPONSE);
    return;
  }
  MemoryChunk c;
  c.arrival_ps = static_cast<std::int64_t>((sc_core::sc_time_stamp() + delay).value());
  c.bytes.assign(gp.get_data_ptr(), gp.get_data_ptr() + len);
  in_flight_.push_back(std::move(c));
  arrivals_.notify(delay);
  delay = sc_core::SC_ZERO_TIME;
  unread_bytes_ += len;
  expect_addr_ = (expect_addr_ + len) % ring_bytes_;
  gp.set_response_status(tlm::TLM_OK_RESPONSE);
}

void host_memory::on_arrival() {
  const std::int64_t now = static_cast<std::int64_t>(sc_core::sc_time_stamp().value());
  bool any = false;
  while (!in_flight_.empty() && in_flight_.front().arrival_ps <= now) {
    visible_chunks_.push_back(std::move(in_flight_.front()));
    in_flight_.pop_front();
    any = true;
  }
  if (any) visible_.notify(sc_core::SC_ZERO_TIME);
}

void host_memory::take(std::deque<MemoryChunk>& out) {
  for (MemoryChunk& c : visible_chunks_) {
    unread_bytes_ -= c.bytes.size();
    out.push_back(std::move(c));
  }
  visible_chunks_.clear();
}

}  // namespace blinkspot::board
