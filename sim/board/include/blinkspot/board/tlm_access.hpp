// tlm_access.hpp: one blocking TLM-2.0 transaction of a plain memory-mapped access. Every
// initiator of the board (host driver, DMA engine) sets the generic payload up the same way:
// one command, one address, one contiguous buffer, no byte enables, streaming width = length.
#pragma once

#include <cstdint>
#include <systemc>
#include <tlm>

namespace blinkspot::board {

// Issues `command` on `socket` for `length` bytes at `data` and returns whether the target
// answered TLM_OK_RESPONSE. `delay` is the annotated time, updated by the target.
template <class Socket>
bool blocking_access(Socket& socket, tlm::tlm_command command, std::uint64_t address,
                     unsigned char* data, unsigned length, sc_core::sc_time& delay) {
  tlm::tlm_generic_payload gp;
  gp.set_command(command);
  gp.set_address(address);
  gp.set_data_ptr(data);
  gp.set_data_length(length);
  gp.set_streaming_width(length);
  socket->b_transport(gp, delay);
  return gp.is_response_ok();
}

}  // namespace blinkspot::board
