// host_memory.hpp: the host's DMA ring buffer, a TLM-2.0 target. A posted write annotated with
// delay d becomes visible to the host d after it was issued (the PCIe latency); the host
// consumer takes visible data in arrival order, each chunk with its arrival time. Writes must
// come in ring order and must not overrun data the consumer has not taken yet.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <cstdint>
#include <deque>
#include <systemc>
#include <tlm>
#include <vector>

#include "blinkspot/board/probe.hpp"

namespace blinkspot::board {

struct MemoryChunk {
  std::int64_t arrival_ps = 0;
  std::vector<std::uint8_t> bytes;
};

class host_memory : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<host_memory> socket{"socket"};

  host_memory(sc_core::sc_module_name name, std::uint32_t ring_bytes, BoardResult& result);

  // Notified whenever data becomes visible.
  const sc_core::sc_event& visible_event() const { return visible_; }
  // Moves the visible chunks to `out` (appended).
  void take(std::deque<MemoryChunk>& out);
  bool has_visible() const { return !visible_chunks_.empty(); }

 private:
  void b_transport(tlm::tlm_generic_payload& gp, sc_core::sc_time& delay);
  void on_arrival();

  const std::uint32_t ring_bytes_;
  BoardResult& result_;
  std::uint64_t expect_addr_ = 0;
  std::uint64_t unread_bytes_ = 0;  // written, not yet taken by the consumer
  std::deque<MemoryChunk> in_flight_;
  std::deque<MemoryChunk> visible_chunks_;
  sc_core::sc_event_queue arrivals_{"arrivals"};
  sc_core::sc_event visible_;
};

}  // namespace blinkspot::board
